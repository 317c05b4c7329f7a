"""Rotor model files (TOML with units; the format is in :mod:`vibrolab.rotor.spec`)."""

from __future__ import annotations

from pathlib import Path

from ..exceptions import ModelError


def load_rotor(path_or_name):
    """A Rotor from a rotor TOML file or a library rotor name (``jeffcott``, ``overhung-fan``, ``compressor``)."""
    from ..rotor.library import library_rotor, rotor_names
    from ..rotor.spec import rotor_from_spec

    if isinstance(path_or_name, str) and path_or_name in rotor_names():
        return library_rotor(path_or_name)
    path = Path(path_or_name)
    if not path.is_file():
        raise ModelError(f"no such rotor file or library rotor: {str(path_or_name)[:200]!r} "
                         f"(library: {', '.join(rotor_names())})")
    from .model_file import read_spec

    spec = read_spec(path)
    return rotor_from_spec(spec, where=path.name)


def is_rotor_ref(ref) -> bool:
    """True for a library rotor name or a TOML file that describes a rotor (``[[shaft]]`` sections)."""
    from ..rotor.library import rotor_names

    if isinstance(ref, str) and ref in rotor_names():
        return True
    path = Path(str(ref))
    if path.suffix.lower() != ".toml" or not path.is_file():
        return False
    from .model_file import read_spec

    try:
        spec = read_spec(path)
    except ModelError:
        return False  # not readable TOML: the model loader gives the error
    return isinstance(spec.get("shaft"), list)
