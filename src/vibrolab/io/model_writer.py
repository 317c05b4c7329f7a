"""Writing model files: a spec or a System → TOML text with units (``save_model``).

Split from ``model_file.py`` (reading); specs are built by ``vibrolab.model.spec``.  A System built from parts is
written in element form when rebuilding that form reproduces its matrices exactly, else in
``[matrices]`` form; SI numbers get their unit (``"16000 N/m"``) so files read back bit for
bit.
"""

from __future__ import annotations

import copy
from typing import Mapping

from ..exceptions import ModelError
from ..model.spec_export import _toml_safe, spec_from_system  # noqa: F401  (moved to model/; re-exported)
from ..model.spec_values import POINT_FIELDS, SCHEMA_VERSION, SI_UNITS


def format_value(v: float, dimension: str) -> str | float:
    """SI value as it is written to a file: ``"16000 N/m"`` (a plain number if dimensionless)."""
    from .toml_writer import number

    unit = SI_UNITS.get(dimension, "")
    s = number(v)
    if s.endswith(".0"):
        s = s[:-2]
    return f"{s} {unit}" if unit else float(v)


def spec_to_toml(spec: Mapping, *, units: bool = True) -> str:
    """TOML text for a spec; SI numbers get their unit written (``"16000 N/m"``)."""
    from .toml_writer import dumps_table

    s = copy.deepcopy(dict(spec))
    s.setdefault("schema_version", SCHEMA_VERSION)
    if units:
        _add_units(s)
    order = [k for k in ("schema_version", "name", "description") if k in s]
    head = {k: s[k] for k in order}
    body = {k: v for k, v in s.items() if k not in order}
    # metadata last so that the physical model reads first
    if "metadata" in body:
        body["metadata"] = body.pop("metadata")
    text = dumps_table(head)
    rest = dumps_table(body)
    return (text + "\n\n" + rest).strip() + "\n"


def _add_units(s: dict) -> None:
    def conv(v, dim):
        return format_value(v, dim) if isinstance(v, (int, float)) and not isinstance(v, bool) else v

    for dname, d in (s.get("dofs") or {}).items():
        if "mass" in d:
            d["mass"] = conv(d["mass"], "mass")
        if "inertia" in d:
            d["inertia"] = conv(d["inertia"], "inertia")
    for bname, b in (s.get("bodies") or {}).items():
        b["mass"] = conv(b["mass"], "mass")
        for f in ("pitch_inertia", "roll_inertia"):
            if f in b:
                b[f] = conv(b[f], "inertia")
        for p in (b.get("points") or {}).values():
            for f in POINT_FIELDS:
                if f in p:
                    p[f] = conv(p[f], "length")
    for section, field in (("springs", "stiffness"), ("dampers", "damping")):
        for e in s.get(section) or []:
            dim = ("torsional_" if e.get("torsional") else "") + field
            if field in e:
                e[field] = conv(e[field], dim)
    r = (s.get("damping") or {}).get("rayleigh")
    if r and "beta" in r:
        r["beta"] = conv(r["beta"], "time")


def save_model(system_or_spec, path=None) -> str:
    """Write a System or a spec as a TOML model file (atomically); returns the text.

    With ``path=None`` only the text is returned.  Numbers are written in SI with their unit
    (``mass = "250 kg"``) so the file reads back to exactly the same model.
    """
    from .atomic import write_text_atomic

    if isinstance(system_or_spec, Mapping):
        spec = dict(system_or_spec)
    elif hasattr(system_or_spec, "mass_matrix"):
        spec = spec_from_system(system_or_spec)
    else:
        raise ModelError(f"save_model: expected a System or a spec dict, got {type(system_or_spec).__name__}")
    spec = _toml_safe(spec)
    text = spec_to_toml(spec)
    if path is not None:
        write_text_atomic(path, text)
    return text
