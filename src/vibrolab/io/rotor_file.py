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
    try:
        found = path.is_file()
    except OSError:  # a name too long for the file system is no rotor either
        found = False
    if not found:
        raise ModelError(f"no such rotor file or library rotor: {str(path_or_name)[:200]!r} "
                         f"(library: {', '.join(rotor_names())})")
    from .model_file import read_spec

    spec = read_spec(path)
    return rotor_from_spec(spec, where=path.name)
