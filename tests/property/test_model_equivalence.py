"""Trust issue #14 campaign, "same model, every way".

Hypothesis (deterministic profile) draws random lumped models — point masses, rotational
inertias, a rigid body with heave/pitch/roll and attachment points, springs and dampers
between dofs, points, ground and base inputs, elements given by coefficients, and Rayleigh,
modal or only element damping; 1–30 dofs — and builds each one four ways:

1. the Python builder (:class:`vibrolab.model.builder.Model`);
2. a TOML model file, written here by a small independent emitter (values as SI numbers or
   as strings in other units: kN/m, g, kN*s/m, mm) and read by ``vibrolab.load_model``;
3. ``System.from_matrices`` of matrices assembled *here* by hand from the drawn parts
   (Lagrange: K = Σ k g gᵀ, K_b = −Σ k g hᵀ, Rao §6.4–6.5; Rayleigh C = αM + βK and modal
   C = M Φ diag(2ζω) Φᵀ M with ``scipy.linalg.eigh``, Chopra §11.4; their base share
   C_s K⁻¹K_b, Chopra §9.4) — the independent oracle;
4. ``save_model`` (what ``vibrolab models export`` writes) → reload.

Library models are drawn too, with random ``--set`` overrides, through the CLI's
``models export NAME --set …`` → reload against ``load_model(NAME, **overrides)``.

M, C, K, K_b and C_b must agree to rounding (relative 1e-12 of the matrix's largest entry;
1e-9 where modal damping's eigensolution enters) in all four.  ``VIBROLAB_LONG_TESTS=1``
draws 10× more models.
"""

from __future__ import annotations

import os
import tomllib
import warnings

import numpy as np
import pytest
import scipy.linalg
from hypothesis import HealthCheck, Phase, given, reject, settings
from hypothesis import strategies as st

import vibrolab
from vibrolab import library
from vibrolab.exceptions import ModelError
from vibrolab.io.model_file import save_model
from vibrolab.model.builder import Model
from vibrolab.model.system import System

ATTRS = ("mass_matrix", "stiffness_matrix", "damping_matrix", "base_stiffness", "base_damping")
LONG = os.environ.get("VIBROLAB_LONG_TESTS") == "1"
N_MODELS = 1000 if LONG else 100
DRAWN: list[int] = []  # sizes of the drawn models (reported by the last test)
KINDS: dict[str, int] = {}  # what the draws contained


# ------------------------------------------------------------------------------ drawing
def _physical(v: float) -> float:
    """Zero for a magnitude below 1e-3 (subnormal draws only test rounding of denormals, and the
    file edge refuses sizes below 1e-30)."""
    return 0.0 if abs(v) < 1e-3 else v


def _tiny_beta(v: float) -> float:
    return 0.0 if abs(v) < 1e-9 else v


@st.composite
def lumped_models(draw):
    n_mass = draw(st.integers(0, 23) | st.integers(18, 23))
    n_inertia = draw(st.integers(0, 4))
    body = draw(st.none() | st.fixed_dictionaries({
        "mass": st.floats(50, 2000), "pitch": st.booleans(), "roll": st.booleans()}))
    if n_mass + n_inertia == 0 and body is None:
        n_mass = 1
    masses = [(f"m{i}", draw(st.floats(0.1, 500.0))) for i in range(n_mass)]
    inertias = [(f"j{i}", draw(st.floats(0.01, 50.0))) for i in range(n_inertia)]
    points = {}
    if body is not None:
        body["pitch_inertia"] = draw(st.floats(10, 3000)) if body["pitch"] else None
        body["roll_inertia"] = draw(st.floats(10, 1000)) if body["roll"] else None
        for i in range(draw(st.integers(0, 4))):
            # zero or a physical lever arm (a 1e-121 m arm is refused at the file edge, 1e-30…1e30)
            x = draw(st.floats(-2, 2).map(_physical)) if body["pitch"] else 0.0
            y = draw(st.floats(-1, 1).map(_physical)) if body["roll"] else 0.0
            points[f"p{i}"] = (x, y)
    bases = [f"u{i}" for i in range(draw(st.integers(0, 2)))]
    trans = [m for m, _ in masses] + (["car"] + [f"car.{p}" for p in points] if body else [])
    rots = [j for j, _ in inertias]
    ends_t = trans + bases + ["ground"]
    ends_r = rots + bases + ["ground"]

    def element(kind):
        rot = bool(rots) and draw(st.booleans()) if rots else False
        pool = ends_r if rot else ends_t
        if len(pool) < 2:
            return None
        a, b = draw(st.lists(st.sampled_from(pool), min_size=2, max_size=2, unique=True))
        if a in bases + ["ground"] and b in bases + ["ground"]:
            b = (rots if rot else trans)[0] if (rots if rot else trans) else a
        if a == b:
            return None
        # zero, or a physical size: subnormal draws (1e-300) only test rounding of denormals
        value = draw(st.floats(10.0, 5e5)) if kind == "spring" else draw(st.floats(0.0, 5e3).map(_physical))
        return {"ends": (a, b), "value": value, "torsional": rot}

    springs = [e for e in (element("spring") for _ in range(draw(st.integers(0, 30)))) if e]
    dampers = [e for e in (element("damper") for _ in range(draw(st.integers(0, 12)))) if e]
    dofs = [m for m, _ in masses] + [j for j, _ in inertias]
    if body:
        dofs += ["car.heave"] + (["car.pitch"] if body["pitch"] else []) + (["car.roll"] if body["roll"] else [])
    if draw(st.sampled_from([True, True, False])):  # anchor every dof (K regular) to ground or a base
        for dof in dofs:
            rot = dof in rots or dof in ("car.pitch", "car.roll")
            springs.append({"ends": (draw(st.sampled_from(bases + ["ground"])), dof),
                            "value": draw(st.floats(10.0, 5e5)), "torsional": rot})
    coef = []
    if len(dofs) >= 2 and draw(st.booleans()):
        picked = draw(st.lists(st.sampled_from(dofs), min_size=2, max_size=3, unique=True))
        coef.append({"dofs": {d: draw(st.floats(-2, 2).filter(lambda c: abs(c) > 0.05)) for d in picked},
                     "value": draw(st.floats(100.0, 1e4))})
    damping = draw(st.sampled_from(["rayleigh", "modal", "none"]))
    params = {"alpha": draw(st.floats(0.0, 2.0).map(_physical)), "beta": draw(st.floats(0.0, 5e-3).map(_tiny_beta)),
              "zeta": draw(st.floats(0.0, 0.2).map(_physical))}
    return dict(masses=masses, inertias=inertias, body=body, points=points, bases=bases, springs=springs,
                dampers=dampers, coef=coef, damping=damping, params=params)


# ------------------------------------------------------------------------------ way 1: builder
def build_with_builder(d):
    m = Model("drawn")
    for name, v in d["masses"]:
        m.add_mass(name, v)
    for name, v in d["inertias"]:
        m.add_inertia(name, v)
    if d["body"]:
        b = d["body"]
        m.add_rigid_body("car", b["mass"], pitch_inertia=b["pitch_inertia"], roll_inertia=b["roll_inertia"],
                         points={p: {"x": x, "y": y} for p, (x, y) in d["points"].items()})
    for u in d["bases"]:
        m.add_base(u)
    for i, e in enumerate(d["springs"]):
        m.add_spring(f"k{i}", e["ends"], e["value"], torsional=e["torsional"])
    for i, e in enumerate(d["dampers"]):
        m.add_damper(f"c{i}", e["ends"], e["value"], torsional=e["torsional"])
    for i, e in enumerate(d["coef"]):
        m.add_coefficient_element(f"bar{i}", "spring", e["value"], e["dofs"])
    if d["damping"] == "rayleigh":
        m.set_rayleigh_damping(d["params"]["alpha"], d["params"]["beta"])
    elif d["damping"] == "modal":
        m.set_modal_damping(d["params"]["zeta"])
    return m.build()


# ------------------------------------------------------------------------------ way 2: TOML file
def _toml_value(v):
    if isinstance(v, str):
        return '"' + v + '"'
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f'"{k}" = {_toml_value(x)}' for k, x in v.items()) + "}"
    return repr(float(v))


def _with_unit(v, si_unit, alt_unit, factor, use_alt):
    """Either the SI number, or a string in another unit (``alt = v / factor``)."""
    return f"{v / factor!r} {alt_unit}" if use_alt else v


def toml_text(d, alt):
    lines = ["schema_version = 1", 'name = "drawn"', ""]
    for name, v in d["masses"]:
        lines += [f'[dofs."{name}"]', f"mass = {_toml_value(_with_unit(v, 'kg', 'g', 1e-3, alt))}", ""]
    for name, v in d["inertias"]:
        lines += [f'[dofs."{name}"]', f"inertia = {_toml_value(v)}", ""]
    if d["body"]:
        b = d["body"]
        lines += ["[bodies.car]", f"mass = {_toml_value(b['mass'])}"]
        for f in ("pitch_inertia", "roll_inertia"):
            if b[f] is not None:
                lines.append(f"{f} = {_toml_value(b[f])}")
        lines.append("")
        for p, (x, y) in d["points"].items():
            lines += [f"[bodies.car.points.{p}]", f"x = {_toml_value(_with_unit(x, 'm', 'mm', 1e-3, alt))}",
                      f"y = {_toml_value(y)}", ""]
    for u in d["bases"]:
        lines += [f"[bases.{u}]", ""]
    for i, e in enumerate(d["springs"]):
        k = e["value"] if e["torsional"] else _with_unit(e["value"], "N/m", "kN/m", 1e3, alt)
        lines += ["[[springs]]", f'name = "k{i}"', f"between = {_toml_value(list(e['ends']))}",
                  f"stiffness = {_toml_value(k)}"] + (["torsional = true"] if e["torsional"] else []) + [""]
    for i, e in enumerate(d["coef"]):
        lines += ["[[springs]]", f'name = "bar{i}"', f"coefficients = {_toml_value(e['dofs'])}",
                  f"stiffness = {_toml_value(e['value'])}", ""]
    for i, e in enumerate(d["dampers"]):
        c = e["value"] if e["torsional"] else _with_unit(e["value"], "N*s/m", "kN*s/m", 1e3, alt)
        lines += ["[[dampers]]", f'name = "c{i}"', f"between = {_toml_value(list(e['ends']))}",
                  f"damping = {_toml_value(c)}"] + (["torsional = true"] if e["torsional"] else []) + [""]
    p = d["params"]
    if d["damping"] == "rayleigh":
        lines += ["[damping]", f"rayleigh = {{alpha = {p['alpha']!r}, beta = {p['beta']!r}}}", ""]
    elif d["damping"] == "modal":
        lines += ["[damping]", f"modal_ratios = {p['zeta']!r}", ""]
    return "\n".join(lines)


# ------------------------------------------------------------------------------ way 3: by hand
def hand_matrices(d):
    """Independent assembly from the drawn parts (see module docstring)."""
    dofs = [m for m, _ in d["masses"]] + [j for j, _ in d["inertias"]]
    inertia = [v for _, v in d["masses"]] + [v for _, v in d["inertias"]]
    kinds = ["translation"] * len(d["masses"]) + ["rotation"] * len(d["inertias"])
    b = d["body"]
    if b:
        dofs.append("car.heave"), inertia.append(b["mass"]), kinds.append("translation")
        for c in ("pitch", "roll"):
            if b[f"{c}_inertia"] is not None:
                dofs.append(f"car.{c}"), inertia.append(b[f"{c}_inertia"]), kinds.append("rotation")
    n, bases = len(dofs), d["bases"]
    nb = len(bases)

    def motion(end):  # (g over dofs, h over bases) of an attachment's displacement
        g, h = np.zeros(n), np.zeros(nb)
        if end in bases:
            h[bases.index(end)] = 1.0
        elif end in dofs:
            g[dofs.index(end)] = 1.0
        elif end == "car":
            g[dofs.index("car.heave")] = 1.0
        elif end.startswith("car."):
            x, y = d["points"][end[4:]]
            g[dofs.index("car.heave")] = 1.0
            if x:
                g[dofs.index("car.pitch")] += x  # point at x moves z + x θ
            if y:
                g[dofs.index("car.roll")] += y
        return g, h

    M = np.diag(inertia)
    K, C, Kb, Cb = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, nb)), np.zeros((n, nb))
    for elements, A, Ab in ((d["springs"], K, Kb), (d["dampers"], C, Cb)):
        for e in elements:
            ga, ha = motion(e["ends"][0])
            gb, hb = motion(e["ends"][1])
            g, h = gb - ga, hb - ha  # δ = end b − end a
            A += e["value"] * np.outer(g, g)
            Ab -= e["value"] * np.outer(g, h)
    for e in d["coef"]:
        g = np.zeros(n)
        for dof, c in e["dofs"].items():
            g[dofs.index(dof)] += c
        K += e["value"] * np.outer(g, g)
    p = d["params"]
    Cs = np.zeros((n, n))
    if d["damping"] == "rayleigh":
        Cs = p["alpha"] * M + p["beta"] * K
    elif d["damping"] == "modal":
        w2, phi = scipy.linalg.eigh(K, M)
        # a rigid-body mode has ω = 0 exactly (its ω² is rounding noise; Chopra §11.4 damps the
        # elastic modes only), the same rule as modal analysis: ω² ≤ 1e-13 · the largest
        w2 = np.where(w2 <= 1e-13 * max(float(np.max(np.abs(w2))), 1e-300), 0.0, w2)
        Cs = M @ phi @ np.diag(2 * p["zeta"] * np.sqrt(w2)) @ phi.T @ M
    C = C + Cs
    if nb and d["damping"] != "none" and np.any(Kb):
        Cb = Cb + Cs @ np.linalg.solve(K, Kb)
    return dict(dofs=dofs, kinds=kinds, M=M, K=K, C=C, Kb=Kb, Cb=Cb)


def singular_with_base(d):
    """Rayleigh/modal damping with a base acting through stiffness needs K regular."""
    if d["damping"] == "none" or not d["bases"]:
        return False
    h = hand_matrices({**d, "damping": "none"})
    if not np.any(h["Kb"]):
        return False
    Li = np.linalg.inv(np.linalg.cholesky(h["M"]))
    w2 = np.linalg.eigvalsh(Li @ h["K"] @ Li.T)
    ratio = w2.min() / max(w2.max(), 1e-300)
    # A float eigenvalue cannot tell a rigid-body mode from a very soft one: a draw with a
    # stiffness contrast near 1e10 (a 10 N/m spring beside 1e8 N·m/rad ones) is regular, yet
    # its ratio lies near any fixed threshold.  Decide only where the ratio is unambiguous
    # (rigid modes give ~1e-16, regular draws > 1e-8) and reject the draws in between.
    if 1e-13 < ratio < 1e-8:
        reject()
    return bool(ratio <= 1e-13)


def assert_same(a, b, what, rtol):
    assert a.dofs == b.dofs and a.bases == b.bases, what
    for attr in ATTRS:
        x, y = a.dense(attr), b.dense(attr)
        scale = max(np.abs(x).max(initial=0.0), np.abs(y).max(initial=0.0), 1e-300)
        np.testing.assert_allclose(x, y, rtol=0, atol=rtol * scale, err_msg=f"{what}: {attr}")


# ------------------------------------------------------------------------------ the tests
@settings(max_examples=N_MODELS, deadline=None, derandomize=True, phases=[Phase.explicit, Phase.generate],
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(d=lumped_models(), alt_units=st.booleans())
def test_same_model_four_ways(d, alt_units, tmp_path_factory):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # rigid-body-mode warnings are expected for some draws
        if singular_with_base(d):  # refused: K singular under base damping (or, first, an element joining nothing)
            with pytest.raises(ModelError, match="singular|does not connect to any dof"):
                build_with_builder(d)
            KINDS["singular K with base damping (refused)"] = KINDS.get("singular K with base damping (refused)", 0) + 1
            return
        path = tmp_path_factory.mktemp("eq") / "drawn.toml"
        path.write_text(toml_text(d, alt_units))
        try:
            built = build_with_builder(d)
        except ModelError as exc:  # e.g. a spring between two points at one place: δ ≡ 0
            assert "does not connect to any dof" in str(exc)
            with pytest.raises(ModelError, match="does not connect to any dof"):
                vibrolab.load_model(path)
            KINDS["refused alike (element joins nothing)"] = KINDS.get("refused alike (element joins nothing)", 0) + 1
            return
        from_file = vibrolab.load_model(path)
        h = hand_matrices(d)
        by_hand = System.from_matrices(h["M"], h["K"], h["C"], h["dofs"], dof_kinds=h["kinds"],
                                       bases=d["bases"],
                                       base_stiffness=h["Kb"], base_damping=h["Cb"])
        exported = vibrolab.load_model(tomllib.loads(save_model(built)))
    DRAWN.append(built.n_dof)
    for key, hit in (("rayleigh", d["damping"] == "rayleigh"), ("modal", d["damping"] == "modal"),
                     ("bases", bool(d["bases"])), ("rigid body", bool(d["body"])), ("coefficients", bool(d["coef"])),
                     ("rotations", bool(d["inertias"])), ("units", alt_units)):
        KINDS[key] = KINDS.get(key, 0) + hit
    assert 1 <= built.n_dof <= 30
    tol = 1e-9 if d["damping"] == "modal" else 1e-12
    assert_same(built, by_hand, "builder vs hand-built from_matrices", tol)
    assert_same(built, from_file, "builder vs TOML file", 1e-12)
    assert_same(built, exported, "builder vs export → reload", 1e-12)


LIBRARY_OVERRIDES = {  # parameter → (low, high) SI, drawn per library model where present
    "mass": (1.0, 1e3), "stiffness": (1e3, 1e6), "damping": (0.0, 5e3),
}


@st.composite
def library_draws(draw):
    name = draw(st.sampled_from(sorted(library.names())))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        params = sorted(vibrolab.load_model(name).parameters)
    chosen = draw(st.lists(st.sampled_from(params), max_size=3, unique=True)) if params else []
    overrides = {}
    for p in chosen:
        field = p.rsplit(".", 1)[-1]
        lo, hi = LIBRARY_OVERRIDES.get(field, (None, None))
        if lo is None:  # lengths, inertias, ratios: scale the current value
            base = vibrolab.load_model(name).parameters[p]
            overrides[p] = base * draw(st.floats(0.5, 2.0))
        else:
            overrides[p] = draw(st.floats(lo, hi))
    return name, overrides


@settings(max_examples=15 if not LONG else 100, deadline=None, derandomize=True,
          phases=[Phase.explicit, Phase.generate],
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(draw=library_draws())
def test_library_model_export_with_set_equals_direct_load(draw, run_cli, tmp_path_factory):
    name, overrides = draw
    out = tmp_path_factory.mktemp("lib") / "model.toml"
    args = ["models", "export", name, "-o", str(out)]
    for k, v in overrides.items():
        args += ["--set", f"{k}={v!r}"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            direct = vibrolab.load_model(name, **overrides)
        except ModelError as exc:  # e.g. an override leaving K singular under base damping
            code, _, err = run_cli(*args)
            assert code == 2 and err.startswith("error: ") and str(exc).split(": ")[-1] in err
            return
        code, _, err = run_cli(*args)
        assert code == 0, err
        reloaded = vibrolab.load_model(out)
        via_library = library.load(name, **overrides)
    DRAWN.append(direct.n_dof)
    KINDS["library"] = KINDS.get("library", 0) + 1
    assert_same(direct, reloaded, f"{name} {overrides}: load vs export --set → reload", 1e-12)
    assert_same(direct, via_library, f"{name} {overrides}: load_model vs library.load", 0.0)


def test_campaign_drew_models_of_1_to_30_dofs():
    """Runs after the two property tests (file order): the sizes drawn cover the range."""
    if not DRAWN:
        pytest.skip("run with the property tests above")
    sizes = np.array(DRAWN)
    print(f"\nmodel-equivalence campaign: {sizes.size} models, dofs min {sizes.min()} "
          f"median {int(np.median(sizes))} max {sizes.max()}; {KINDS}")
    assert sizes.min() <= 3 and sizes.max() >= 15
