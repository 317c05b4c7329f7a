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
files (loading and name resolution are ``vibrolab.model.loading``, re-exported here); building a System from a spec is ``vibrolab.model.spec``, damping
``vibrolab.model.damping``, the rigid-body check ``vibrolab.model.checks``, and the vehicle
road-input bookkeeping ``vibrolab.library.road_inputs``.
"""

from __future__ import annotations

from typing import Mapping

# Re-exported so existing imports keep working (the definitions moved to the model layer).
from ..model.loading import (_is_file_like, apply_overrides, load_model, read_spec,  # noqa: F401  (moved to model/)
                             resolve_spec)
from ..model.spec import build_spec as _build  # noqa: F401  (used by model_writer)
from ..model.spec import build_system, parameter_paths  # noqa: F401
from ..model.spec_values import (BASE_FIELDS, BODY_FIELDS, DAMPING_FIELDS, DOF_FIELDS,  # noqa: F401
                                 ELEMENT_FIELDS, GROUND, MATRIX_FIELDS, POINT_FIELDS, SCHEMA_VERSION,
                                 SI_UNITS, TOP_LEVEL, quantity)
from ..model.spec_values import inverse_time as _inverse_time  # noqa: F401
from .model_writer import format_value  # noqa: F401


def check_system(system, where: str) -> None:
    """Warn (VibrolabWarning) when K has rigid-body modes (``vibrolab.model.checks``)."""
    from ..model.checks import warn_rigid_body_modes

    warn_rigid_body_modes(system, where)


# ---------------------------------------------------------------------------------- writing
# (implemented in model_writer.py; these wrappers keep the public names here)
def save_model(system_or_spec, path=None) -> str:
    r"""Write a System or a spec as a TOML model file (atomically); return the text.

    Parameters
    ----------
    system_or_spec : System or dict
        The model to write.
    path : str or os.PathLike, optional
        Destination; with None only the text is returned.  An existing file that vibrolab
        did not write is not overwritten.

    Returns
    -------
    str
        The TOML text.  Numbers are written in SI with their unit (``mass = "250 kg"``), so
        the file reads back to exactly the same model.

    Raises
    ------
    ModelError
        Something that is neither a System nor a spec dict.

    Examples
    --------
    >>> import vibrolab as vl
    >>> text = vl.save_model(vl.load_model("quarter-car-2dof"))
    >>> print(text.splitlines()[0])
    schema_version = 1
    >>> '[dofs.body]\nmass = "250 kg"' in text
    True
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
