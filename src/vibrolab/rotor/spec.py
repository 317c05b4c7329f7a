"""A rotor from a *spec*: a dict shaped like the rotor model file, numbers SI or unit strings.

    name = "overhung fan"
    [material]                     # default for every shaft element
    E = "211 GPa"; G = "81.2 GPa"; rho = "7810 kg/m^3"
    [[shaft]]                      # sections end to end; `elements` splits one into equal elements
    length = "0.5 m"; outer_diameter = "40 mm"; inner_diameter = "0 mm"; elements = 5
    internal_damping = "2e-5 s"    # optional: rotating viscous damping η (C_r = η K_e in the shaft's frame)
    [[disks]]                      # by inertia, or by geometry (width, outer/inner diameter, rho)
    node = 7; mass = "15 kg"; polar_inertia = "0.45 kg*m^2"; diametral_inertia = "0.23 kg*m^2"
    [[bearings]]                   # constant, or tables over `speeds`
    node = 0; kxx = "50 MN/m"; kyy = "40 MN/m"; cxx = "2 kN*s/m"
    [bearings.pedestal]            # optional: a support mass between this bearing and ground
    mass = "50 kg"; kxx = "200 MN/m"; kyy = "150 MN/m"; cxx = "5 kN*s/m"
    speeds = ["1000 rpm", "5000 rpm"]   # with kxx = ["40 MN/m", "60 MN/m"] etc.
    [operating]                    # optional: minimum and maximum continuous speed (API 684 margins)
    minimum = "9000 rpm"; maximum = "12000 rpm"

Errors name the table and field (``rotor.toml: bearings[2]: kxx …``), counted from 1.
"""

from __future__ import annotations

from ..exceptions import ModelError
from ..units import parse_quantity
from ..validation import require_positive
from .elements import disk_from_geometry
from .model import Bearing, Disk, Pedestal, Rotor, ShaftElement

_MATERIAL = {"E": ("pressure", 211e9), "G": ("pressure", 81.2e9), "rho": ("density", 7810.0)}
_SHAFT = {"length", "outer_diameter", "inner_diameter", "elements", "E", "G", "rho", "alpha", "beta", "shear",
          "rotary_inertia", "gyroscopic", "name", "internal_damping"}
_DISK = {"node", "mass", "polar_inertia", "diametral_inertia", "width", "outer_diameter", "inner_diameter", "rho", "name"}
_COEFF_DIM = {"kxx": "stiffness", "kxy": "stiffness", "kyx": "stiffness", "kyy": "stiffness",
              "cxx": "damping", "cxy": "damping", "cyx": "damping", "cyy": "damping"}
_BEARING = set(_COEFF_DIM) | {"node", "speeds", "name", "kind", "pedestal"}
_PEDESTAL = {"mass": "mass", "kxx": "stiffness", "kyy": "stiffness", "cxx": "damping", "cyy": "damping"}


def _check(table, allowed, where):
    if not isinstance(table, dict):
        raise ModelError(f"{where}: expected a table, got {type(table).__name__}")
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ModelError(f"{where}: unknown field {unknown[0]!r} (allowed: {', '.join(sorted(allowed))})")


def _q(table, key, dim, where, default=None):
    if key not in table:
        if default is None:
            raise ModelError(f"{where}: missing {key!r}")
        return default
    return parse_quantity(table[key], dim, name=key, where=where)


def _node(table, where, n_nodes):
    node = table.get("node")
    if isinstance(node, bool) or not isinstance(node, int):
        raise ModelError(f"{where}: node must be an integer node number, got {node!r}")
    if not 0 <= node < n_nodes:
        raise ModelError(f"{where}: node {node} does not exist (nodes are 0…{n_nodes - 1})")
    return node


def rotor_from_spec(spec: dict, *, where: str = "rotor") -> Rotor:
    """Build a :class:`Rotor` from a spec (see the module docstring)."""
    _check(spec, {"name", "description", "material", "shaft", "disks", "bearings", "schema_version", "source",
                  "operating"}, where)
    mat = spec.get("material", {})
    _check(mat, set(_MATERIAL), f"{where}: material")
    defaults = {k: _q(mat, k, dim, f"{where}: material", dflt) for k, (dim, dflt) in _MATERIAL.items()}
    sections = spec.get("shaft")
    if not isinstance(sections, list) or not sections:
        raise ModelError(f"{where}: needs at least one [[shaft]] section")
    shaft = []
    for i, sec in enumerate(sections, 1):
        w = f"{where}: shaft[{i}]"
        _check(sec, _SHAFT, w)
        n = sec.get("elements", 1)
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 10_000:
            raise ModelError(f"{w}: elements must be an integer from 1 to 10000, got {n!r}")
        props = {k: _q(sec, k, _MATERIAL[k][0], w, defaults[k]) for k in _MATERIAL}
        length = _q(sec, "length", "length", w)
        do = _q(sec, "outer_diameter", "length", w)
        di = _q(sec, "inner_diameter", "length", w, 0.0)
        extra = {k: bool(sec[k]) for k in ("shear", "rotary_inertia", "gyroscopic") if k in sec}
        alpha = _q(sec, "alpha", "dimensionless", w, 0.0)
        beta = _q(sec, "beta", "time", w, 0.0)
        eta = _q(sec, "internal_damping", "time", w, 0.0)
        shaft += [ShaftElement(length / n, do, di, alpha=alpha, beta=beta, internal_damping=eta, **props, **extra)
                  for _ in range(n)]
    n_nodes = len(shaft) + 1
    disks = []
    for i, d in enumerate(spec.get("disks", []), 1):
        w = f"{where}: disks[{i}]"
        _check(d, _DISK, w)
        node = _node(d, w, n_nodes)
        if "mass" in d:
            m = _q(d, "mass", "mass", w)
            ip, idd = _q(d, "polar_inertia", "inertia", w, 0.0), _q(d, "diametral_inertia", "inertia", w, 0.0)
        else:
            m, ip, idd = disk_from_geometry(_q(d, "width", "length", w), _q(d, "outer_diameter", "length", w),
                                            _q(d, "inner_diameter", "length", w, 0.0), _q(d, "rho", "density", w, defaults["rho"]))
        disks.append(Disk(node, m, ip, idd, name=str(d.get("name", ""))))
    bearings = []
    for i, b in enumerate(spec.get("bearings", []), 1):
        w = f"{where}: bearings[{i}]"
        _check(b, _BEARING, w)
        node = _node(b, w, n_nodes)
        speeds = None
        if "speeds" in b:
            if not isinstance(b["speeds"], list) or len(b["speeds"]) < 2:
                raise ModelError(f"{w}: speeds must be a list of at least two speeds")
            speeds = [parse_quantity(s, "angular_frequency", name="speeds", where=w) for s in b["speeds"]]
        coeffs = {}
        for c, dim in _COEFF_DIM.items():
            if c not in b:
                continue
            v = b[c]
            coeffs[c] = ([parse_quantity(x, dim, name=c, where=w) for x in v] if isinstance(v, list)
                         else parse_quantity(v, dim, name=c, where=w))
        if "kxx" not in coeffs:
            raise ModelError(f"{w}: missing 'kxx'")
        pedestal = _pedestal(b["pedestal"], f"{w}: pedestal") if "pedestal" in b else None
        bearings.append(Bearing(node, speeds=speeds, name=str(b.get("name", f"bearing {i}")), pedestal=pedestal, **coeffs))
    return Rotor(shaft, disks, bearings, name=str(spec.get("name", "rotor")), operating_speeds=_operating(spec, where))


def _operating(spec, where):
    """(minimum, maximum continuous speed) rad/s from the optional ``[operating]`` table."""
    if "operating" not in spec:
        return None
    w = f"{where}: operating"
    table = spec["operating"]
    _check(table, {"minimum", "maximum"}, w)
    return (_q(table, "minimum", "angular_frequency", w), _q(table, "maximum", "angular_frequency", w))


def _pedestal(table, where) -> Pedestal:
    """A bearing's ``[bearings.pedestal]`` sub-table: mass, kxx (kyy), cxx (cyy) to ground."""
    _check(table, set(_PEDESTAL), where)
    values = {k: _q(table, k, dim, where) for k, dim in _PEDESTAL.items() if k in table or k in ("mass", "kxx")}
    require_positive(values["mass"], "mass", "kg", where=where, error=ModelError)
    for k, v in values.items():
        require_positive(v, k, "kg" if k == "mass" else ("N/m" if k[0] == "k" else "N*s/m"), allow_zero=True, where=where,
                         error=ModelError)
    return Pedestal(**values)
