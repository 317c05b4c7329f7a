"""Model files (TOML, ``schema_version = 1``) ⇄ specs ⇄ :class:`~vibrolab.model.system.System`.

A *spec* is the parsed file: a plain dict with the same structure as the TOML (tables
``dofs``, ``bodies``, ``springs``, ``dampers``, ``bases``, ``damping``, ``matrices``,
``metadata``).  Values may be numbers (SI) or strings with units (``"16 kN/m"``).  Every
library model is such a spec with SI numbers, so exporting a library model is
``save_model(spec, path)`` and a file, a library name and a spec all load the same way::

    load_model("examples/quarter_car.toml")
    load_model("quarter-car-2dof", **{"body.mass": "300 kg", "suspension.stiffness": 20e3})
    load_model({"schema_version": 1, "dofs": {"m": {"mass": 1.0}}, ...})

Overrides are keyed by :attr:`System.parameters` names (``<dof>.mass``, ``<dof>.inertia``,
``<element>.stiffness``, ``<element>.damping``, ``<body>.pitch_inertia``,
``<body>.<point>.x``, ``rayleigh.alpha``) and, for library models, by the factory's own
parameters (``n`` of the chain, ``length`` of a beam).  They are applied to the spec before
it is built, so the overridden model is exactly the model that file would describe.

Errors name the file, the table and the field, on one line, e.g.
``model.toml: springs[2] 'k_susp' (body–wheel): stiffness must be non-negative, got -2000 N/m``
(tables of an array are counted from 1, as they appear in the file).

The full format is documented in ``docs/model_files.md``.  This module reads and writes
files and resolves names; building a System from a spec is ``vibrolab.model.spec``, damping
``vibrolab.model.damping``, the rigid-body check ``vibrolab.model.checks``, and the vehicle
road-input bookkeeping ``vibrolab.library.road_inputs``.
"""

from __future__ import annotations

import copy
import os
from pathlib import Path
from typing import Mapping

from ..exceptions import ModelError
# Re-exported so existing imports keep working (the definitions moved to the model layer).
from ..model.spec import build_spec as _build  # noqa: F401  (used by model_writer)
from ..model.spec import build_system, parameter_paths  # noqa: F401
from ..model.spec_values import (BASE_FIELDS, BODY_FIELDS, DAMPING_FIELDS, DOF_FIELDS,  # noqa: F401
                                 ELEMENT_FIELDS, GROUND, MATRIX_FIELDS, POINT_FIELDS, SCHEMA_VERSION,
                                 SI_UNITS, TOP_LEVEL, quantity)
from ..model.spec_values import inverse_time as _inverse_time  # noqa: F401
from .model_writer import format_value  # noqa: F401


# ---------------------------------------------------------------------------------- reading
def read_spec(path) -> dict:
    """Parse a TOML model file into a spec (no validation beyond TOML syntax)."""
    path = Path(path)
    where = str(path)
    from ..validation import parse_toml, read_user_bytes

    raw = read_user_bytes(path, where=where, what="model file", error=ModelError)  # never /dev/zero or a FIFO

    return parse_toml(raw, where, error=ModelError)  # binary, syntax and nesting errors


def _is_file_like(ref) -> bool:
    if isinstance(ref, Path):
        return True
    s = str(ref)
    return s.endswith(".toml") or os.sep in s or "/" in s or os.path.exists(s)


def resolve_spec(ref, **overrides) -> tuple[dict, str, dict]:
    """(spec with factory parameters applied, where, remaining overrides) for a path, a
    library name or a spec dict."""
    if isinstance(ref, Mapping):
        return copy.deepcopy(dict(ref)), str(ref.get("name") or "spec"), dict(overrides)
    if not isinstance(ref, (str, Path)):
        raise ModelError(f"load_model: expected a file path, a library model name or a spec dict, got {ref!r}")
    from .. import library

    name = str(ref)
    if not isinstance(ref, Path) and name in library.names():
        factory_params = library.parameters(name)
        fp = {k: v for k, v in overrides.items() if k in factory_params}
        rest = {k: v for k, v in overrides.items() if k not in factory_params}
        return library.get_spec(name, **fp), f"library model {name!r}", rest
    if _is_file_like(ref):
        if not Path(ref).exists():
            raise ModelError(f"{name}: no such model file")
        return read_spec(ref), str(ref), dict(overrides)
    from difflib import get_close_matches

    close = get_close_matches(name, library.names(), n=3)
    hint = f"; did you mean {', '.join(close)}?" if close else ""
    raise ModelError(f"{name!r} is neither a model file nor a library model{hint} "
                     f"(see `vibrolab models list`)")


def load_model(path_or_library_name, **overrides):
    """Load a System from a TOML model file, a library model name, or a spec dict.

    ``overrides`` change named parameters before the model is built (values are SI numbers
    or strings with units): ``load_model("quarter-car-2dof", **{"body.mass": "300 kg"})``.
    An unknown key is an error listing the valid ones.
    """
    spec, where, rest = resolve_spec(path_or_library_name, **overrides)
    if rest:
        spec = apply_overrides(spec, rest, where=where)
    return build_system(spec, where=where)


def check_system(system, where: str) -> None:
    """Warn (VibrolabWarning) when K has rigid-body modes (``vibrolab.model.checks``)."""
    from ..model.checks import warn_rigid_body_modes

    warn_rigid_body_modes(system, where)


# ---------------------------------------------------------------------------------- overrides
def apply_overrides(spec: Mapping, overrides: Mapping, *, where: str = "model") -> dict:
    """A copy of ``spec`` with parameters changed (values SI numbers or unit strings); a
    vehicle's road inputs follow its moved body points (``library.road_inputs``)."""
    from .. import library
    from ..library.road_inputs import sync_road_inputs
    from ..model.spec import apply_overrides as _apply

    hint = ""
    if overrides and isinstance(where, str) and where.startswith("library model "):
        lib = where.removeprefix("library model ").strip("'")
        keys = sorted(library.parameters(lib)) if lib in library.names() else []
        hint = f"; model parameters: {keys}" if keys else ""
    spec = _apply(spec, overrides, where=where, label="--set {}", valid_hint=hint)
    if overrides:
        sync_road_inputs(spec)
    return spec


# ---------------------------------------------------------------------------------- writing
# (implemented in model_writer.py; these wrappers keep the public names here)
def save_model(system_or_spec, path=None) -> str:
    """Write a System or a spec as a TOML model file (atomically); returns the text.

    With ``path=None`` only the text is returned.  Numbers are written in SI with their unit
    (``mass = "250 kg"``) so the file reads back to exactly the same model.
    """
    from .model_writer import save_model as _save

    return _save(system_or_spec, path)


def spec_from_system(system) -> dict:
    """A spec describing ``system`` (element form when possible, else [matrices])."""
    from .model_writer import spec_from_system as _f

    return _f(system)


def spec_to_toml(spec: Mapping, *, units: bool = True) -> str:
    """TOML text for a spec; SI numbers get their unit written."""
    from .model_writer import spec_to_toml as _f

    return _f(spec, units=units)
