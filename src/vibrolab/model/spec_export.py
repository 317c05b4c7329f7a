"""A System → a spec (the plain dict of a model file), element form when possible.

Moved from ``io/model_writer.py`` so physics (``vehicle/sweep.py`` rebuilding a varied model)
needs no io/: a System built from parts is described in element form when rebuilding that form
reproduces its matrices exactly, else in ``[matrices]`` form.  ``vibrolab.io.model_file`` and
``vibrolab.io.model_writer`` re-export :func:`spec_from_system`.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from ..exceptions import VibrolabError
from .spec import build_spec as _build
from .spec_values import SCHEMA_VERSION


def spec_from_system(system) -> dict:
    """A spec describing ``system``: element form when the System came from physical parts
    (and rebuilding it reproduces its matrices), else the [matrices] form."""
    frame = system.metadata.get("frame_spec") if isinstance(system.metadata, dict) else None
    if frame:  # beam models keep the spec they were read from (model/frame_spec.py)
        import copy

        try:
            if _same(system, _build(copy.deepcopy(frame), "export")[0]):
                return copy.deepcopy(frame)
        except (VibrolabError, KeyError, ValueError, IndexError):
            pass
    try:
        spec = _element_spec(system)
        rebuilt, _ = _build(spec, "export")
        if _same(system, rebuilt):
            return spec
    except (VibrolabError, KeyError, ValueError, IndexError):
        pass
    return _matrices_spec(system)


def _same(a, b) -> bool:
    if a.dofs != b.dofs or a.bases != b.bases:
        return False
    for attr in ("mass_matrix", "stiffness_matrix", "damping_matrix", "base_stiffness", "base_damping"):
        x, y = np.asarray(a.dense(attr)), np.asarray(b.dense(attr))
        if x.shape != y.shape:
            return False
        if x.size and not np.allclose(x, y, rtol=1e-12, atol=1e-12 * (np.abs(x).max() + 1e-300)):
            return False
    return True


def _element_spec(system) -> dict:
    p = system.parameters
    bodies_meta = dict(system.metadata.get("bodies", {}))
    coord_of = {label: (b, c) for b, coords in bodies_meta.items() for c, label in coords.items()}
    spec: dict = {"schema_version": SCHEMA_VERSION}
    if system.name:
        spec["name"] = system.name
    md = {k: v for k, v in system.metadata.items() if k != "bodies"}
    if "description" in md:
        spec["description"] = md.pop("description")
    dofs, bodies = {}, {}
    for label, kind in zip(system.dofs, system.dof_kinds):
        if label in coord_of:
            b, c = coord_of[label]
            if c == "heave":
                body = {"mass": p[f"{b}.mass"]}
                for f in ("pitch_inertia", "roll_inertia"):
                    if f"{b}.{f}" in p:
                        body[f] = p[f"{b}.{f}"]
                pts = {}
                for pname in system.points:
                    bb, pp = pname.split(".", 1)
                    if bb == b:
                        pts[pp] = {"x": p.get(f"{pname}.x", 0.0), "y": p.get(f"{pname}.y", 0.0)}
                if pts:
                    body["points"] = pts
                bodies[b] = body
            continue
        dofs[label] = {"mass": p[f"{label}.mass"]} if kind == "translation" else {"inertia": p[f"{label}.inertia"]}
    first_is_body = bool(system.dofs) and system.dofs[0] in coord_of
    for section, table in ((("bodies", bodies), ("dofs", dofs)) if first_is_body else (("dofs", dofs), ("bodies", bodies))):
        if table:
            spec[section] = table
    springs, dampers = [], []
    for e in system.elements:
        rec = {"name": e.name}
        if e.ends and all(e.ends):
            rec["between"] = list(e.ends)
        else:
            rec["coefficients"] = {system.dofs[i]: float(c) for i, c in zip(e.dof_indices, e.dof_coefficients) if c}
        rec["stiffness" if e.kind == "spring" else "damping"] = e.value
        if e.torsional:
            rec["torsional"] = True
        (springs if e.kind == "spring" else dampers).append(rec)
    if springs:
        spec["springs"] = springs
    if dampers:
        spec["dampers"] = dampers
    if system.bases:
        spec["bases"] = {b: {} for b in system.bases}
    damping = {}
    if "rayleigh.alpha" in p or "rayleigh.beta" in p:
        damping["rayleigh"] = {"alpha": p.get("rayleigh.alpha", 0.0), "beta": p.get("rayleigh.beta", 0.0)}
    if system.modal_damping_ratios is not None:
        r = [float(x) for x in system.modal_damping_ratios]
        damping["modal_ratios"] = r[0] if len(set(r)) == 1 and "modal_ratio" in p else r
    if damping:
        spec["damping"] = damping
    if md:
        spec["metadata"] = md
    return spec


def _matrices_spec(system) -> dict:
    spec: dict = {"schema_version": SCHEMA_VERSION}
    if system.name:
        spec["name"] = system.name
    mat = {
        "dofs": list(system.dofs),
        "mass": system.dense("mass_matrix").tolist(),
        "stiffness": system.dense("stiffness_matrix").tolist(),
    }
    C = system.dense("damping_matrix")
    if np.any(C):
        mat["damping"] = C.tolist()
    if any(k != "translation" for k in system.dof_kinds):
        mat["dof_kinds"] = list(system.dof_kinds)
    if system.bases:
        mat["bases"] = list(system.bases)
        mat["base_stiffness"] = np.asarray(system.base_stiffness).tolist()
        if np.any(system.base_damping):
            mat["base_damping"] = np.asarray(system.base_damping).tolist()
    spec["matrices"] = mat
    md = {k: v for k, v in system.metadata.items() if k != "bodies"}
    if "description" in md:
        spec["description"] = md.pop("description")
    if md:
        spec["metadata"] = _toml_safe(md)
    return spec


def _toml_safe(obj):
    if isinstance(obj, Mapping):
        return {str(k): _toml_safe(v) for k, v in obj.items() if v is not None}
    if isinstance(obj, (list, tuple)):
        return [_toml_safe(v) for v in obj if v is not None]
    if hasattr(obj, "tolist"):
        return _toml_safe(obj.tolist())
    return obj
