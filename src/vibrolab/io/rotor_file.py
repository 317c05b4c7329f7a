"""Rotor model files (TOML with units; the format is in :mod:`vibrolab.rotor.spec`)."""

from __future__ import annotations

from pathlib import Path

from ..exceptions import ModelError


def load_rotor(path_or_name):
    """Load a Rotor from a rotor TOML file or a library rotor name.

    Parameters
    ----------
    path_or_name : str or os.PathLike
        A rotor file (TOML with units; the format is in ``vibrolab.rotor.spec``), or one of
        the library rotors ``"jeffcott"``, ``"overhung-fan"``, ``"compressor"``.

    Returns
    -------
    Rotor

    Raises
    ------
    ModelError
        Neither a file nor a library name, or an invalid rotor file.

    Examples
    --------
    The library Jeffcott rotor: a 20 kg disk at mid-span of a 0.8 m, 30 mm shaft.

    >>> import vibrolab as vl
    >>> rotor = vl.load_rotor("jeffcott")
    >>> rotor.name, len(rotor.shaft), rotor.disks[0].node, rotor.disks[0].mass
    ('Jeffcott rotor', 8, 4, 20.0)
    """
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
