"""Rotating machinery: Jeffcott and finite-element rotors, complex whirl modes, Campbell diagrams,
critical speeds, unbalance response, API 684 separation margins and stability screens.

Light to import (numpy and scipy only; nothing is compiled at start).  The names::

    from vibrolab.rotor import Rotor, ShaftElement, Disk, Bearing, JeffcottRotor
    from vibrolab.rotor import rotor_modes, campbell, critical_speed_map, unbalance_response
"""

from importlib import import_module

_NAMES = {
    "Rotor": "model", "ShaftElement": "model", "Disk": "model", "Bearing": "model", "Pedestal": "model",
    "assess_rotor": "assessment", "RotorAssessment": "assessment",
    "JeffcottRotor": "jeffcott", "rotor_modes": "modes", "RotorModes": "modes",
    "campbell": "campbell", "CampbellDiagram": "campbell", "critical_speed_map": "campbell",
    "synchronous_critical_speeds": "campbell", "unbalance_response": "unbalance",
    "UnbalanceResponse": "unbalance", "separation_margins": "unbalance", "stability_screen": "stability",
    "library_rotor": "library", "rotor_from_spec": "spec", "simulate_runup": "runup",
}
__all__ = sorted(_NAMES)


def __getattr__(name):
    if name not in _NAMES:
        raise AttributeError(f"module 'vibrolab.rotor' has no attribute {name!r}")
    value = getattr(import_module(f"vibrolab.rotor.{_NAMES[name]}"), name)
    globals()[name] = value
    return value
