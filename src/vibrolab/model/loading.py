"""A System from a model file, a library model name or a spec dict, with overrides (``load_model``).

Moved from ``io/model_file.py`` so that physics that rebuilds a varied model
(``vehicle/sweep.py``) needs no io/; reading a TOML model file is one parse
(``validation.parse_toml``).  ``vibrolab.io.model_file`` re-exports every name here.
"""

from __future__ import annotations

import copy
import os
from pathlib import Path
from typing import Mapping

from ..exceptions import ModelError
from .spec import build_system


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

    Parameters
    ----------
    path_or_library_name : str, os.PathLike or dict
        A model file (``schema_version = 1``, see ``docs/model_files.md``), the name of a
        library model (``vibrolab models list``), or a spec dict of the same structure.
    **overrides : float or str
        Named parameters changed before the model is built, keyed by
        :attr:`System.parameters` names (``"body.mass"``, ``"tyre.stiffness"``) or, for
        library models, the factory's own parameters; values are SI numbers or strings with
        units (``"300 kg"``).

    Returns
    -------
    System
        The model, with the overrides applied; ``System.parameters`` names what may be
        overridden next time.

    Raises
    ------
    ModelError
        A file or name that is neither, an inconsistent model, or an unknown override key
        (the message lists the valid ones).
    UnitError
        A value with a wrong unit.

    Examples
    --------
    >>> import vibrolab as vl
    >>> s = vl.load_model("quarter-car-2dof")
    >>> s.dofs, s.bases, s.parameters["tyre.stiffness"]
    (('body', 'wheel'), ('road',), 160000.0)
    >>> heavy = vl.load_model("quarter-car-2dof", **{"body.mass": "300 kg"})
    >>> heavy.mass_matrix.diagonal().tolist()
    [300.0, 40.0]
    """
    spec, where, rest = resolve_spec(path_or_library_name, **overrides)
    if rest:
        spec = apply_overrides(spec, rest, where=where)
    return build_system(spec, where=where)


# ---------------------------------------------------------------------------------- overrides
def apply_overrides(spec: Mapping, overrides: Mapping, *, where: str = "model") -> dict:
    """A copy of ``spec`` with parameters changed (values SI numbers or unit strings); a
    vehicle's road inputs follow its moved body points (``library.road_inputs``)."""
    from .. import library
    from ..library.road_inputs import sync_road_inputs
    from .spec import apply_overrides as _apply

    hint = ""
    if overrides and isinstance(where, str) and where.startswith("library model "):
        lib = where.removeprefix("library model ").strip("'")
        keys = sorted(library.parameters(lib)) if lib in library.names() else []
        hint = f"; model parameters: {keys}" if keys else ""
    spec = _apply(spec, overrides, where=where, label="--set {}", valid_hint=hint)
    if overrides:
        sync_road_inputs(spec)
    return spec
