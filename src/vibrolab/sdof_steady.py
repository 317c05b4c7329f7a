"""Steady-state harmonic results of the SDOF system: a force, a rotating unbalance, a base motion.

Split from ``sdof.py`` (which computes them: :meth:`vibrolab.sdof.SDOF.steady_state`,
``unbalance_response``, ``base_motion_response``); importable from ``vibrolab.sdof`` as before.
Formulas: Rao, *Mechanical Vibrations*, 6th ed., §3.4 (force), §3.7 (unbalance), §3.6 (base
motion), §9.10 (transmitted force).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ._fields import KeyedDict, constant, hz


def _f(x):
    return None if x is None else float(x)


@dataclass(frozen=True)
class SteadyState(KeyedDict):
    """Steady-state response to a harmonic force F0 sin(Ωt + ψ): x = X sin(Ωt + ψ − φ).

    ``transmitted_force_*`` is the force through spring and damper into the foundation,
    F_T = k x + c x' (Rao §9.10); ``isolation_percent`` = 100 (1 − TR) (negative: amplified).
    """

    force_amplitude: float
    frequency: float
    frequency_ratio: float
    magnification_factor: float
    phase: float
    amplitude: float
    transmissibility: float
    transmitted_force_amplitude: float
    transmitted_force_phase: float
    isolation_percent: float

    JSON_KEYS = {
        "excitation": constant("force"),
        "force_amplitude_n": "force_amplitude",
        "forcing_frequency_rad_s": "frequency",
        "forcing_frequency_hz": hz("frequency"),
        "frequency_ratio": "frequency_ratio",
        "magnification_factor": "magnification_factor",
        "phase_rad": "phase",
        "steady_state_amplitude_m": "amplitude",
        "transmissibility": "transmissibility",
        "force_transmissibility": "transmissibility",  # F_T/F0 (the same number, named)
        "transmitted_force_amplitude_n": "transmitted_force_amplitude",
        "transmitted_force_phase_rad": "transmitted_force_phase",
        "isolation_percent": "isolation_percent",
    }


@dataclass(frozen=True)
class UnbalanceResponse(KeyedDict):
    """Rotating unbalance m e at speed Ω: force m e Ω² sin Ωt on the machine of total mass M.

    X = (m e / M) r² MF  (Rao §3.7); transmitted force = m e Ω² TR.
    """

    unbalance: float
    speed: float
    frequency_ratio: float
    magnification_factor: float
    normalized_amplitude: float
    amplitude: float
    phase: float
    force_amplitude: float
    transmissibility: float
    transmitted_force_amplitude: float
    transmitted_force_phase: float

    JSON_KEYS = {
        "excitation": constant("unbalance"),
        "unbalance_kg_m": "unbalance",
        "forcing_frequency_rad_s": "speed",
        "forcing_frequency_hz": hz("speed"),
        "speed_rpm": lambda r: r.speed * 60 / (2 * math.pi),
        "frequency_ratio": "frequency_ratio",
        "magnification_factor": "magnification_factor",
        "normalized_unbalance_amplitude": "normalized_amplitude",
        "steady_state_amplitude_m": "amplitude",
        "phase_rad": "phase",
        "unbalance_force_amplitude_n": "force_amplitude",
        "transmissibility": "transmissibility",
        "transmitted_force_amplitude_n": "transmitted_force_amplitude",
        "transmitted_force_phase_rad": "transmitted_force_phase",
    }

    def summary(self) -> str:
        return (f"unbalance {self.unbalance:g} kg·m at {self.speed:.4g} rad/s (r = {self.frequency_ratio:.4g}): "
                f"amplitude {self.amplitude:.4g} m, force {self.force_amplitude:.4g} N, "
                f"transmitted {self.transmitted_force_amplitude:.4g} N")

    def plot(self, ax=None, **style):
        """Steady-state displacement x(t) = X sin(Ωt − φ) over two periods
        (:func:`vibrolab.plotting.sdof.plot_unbalance_response`); returns the Figure."""
        from .plotting.sdof import plot_unbalance_response

        return plot_unbalance_response(self, ax=ax, **style)


@dataclass(frozen=True)
class BaseMotionResponse:
    """Support motion y = Y sin Ωt (Rao §3.6): absolute x = X sin(Ωt − φ_x), relative z = x − y.

    X/Y = TR (Rao §3.6), Z/Y = r² MF, force on the base
    F_T = m Ω² X = k Y r² TR.
    """

    base_amplitude: float
    frequency: float
    frequency_ratio: float
    magnification_factor: float
    displacement_transmissibility: float
    absolute_amplitude: float
    absolute_phase: float
    relative_amplitude: float
    relative_phase: float
    base_force_amplitude: float

    #: old JSON keys kept for scripts, and the key each one repeats (issue 14, defect 6)
    ALIASES = {
        "transmissibility": "displacement_transmissibility",
        "steady_state_amplitude_m": "absolute_amplitude_m",
        "phase_rad": "absolute_phase_rad",
        "transmitted_force_amplitude_n": "base_force_amplitude_n",
        "magnification_factor": "force_magnification_factor",
    }

    def to_dict(self) -> dict:
        d = {
            "excitation": "base",
            "base_amplitude_m": self.base_amplitude,
            "forcing_frequency_rad_s": self.frequency,
            "forcing_frequency_hz": self.frequency / (2 * math.pi),
            "frequency_ratio": self.frequency_ratio,
            "displacement_transmissibility": self.displacement_transmissibility,  # X/Y
            "relative_motion_ratio": self.frequency_ratio**2 * self.magnification_factor,  # Z/Y = r² MF
            "absolute_amplitude_m": self.absolute_amplitude,
            "absolute_phase_rad": self.absolute_phase,
            "relative_amplitude_m": self.relative_amplitude,
            "relative_phase_rad": self.relative_phase,
            "base_force_amplitude_n": self.base_force_amplitude,
            # MF of a *force* of the same frequency, for reference only: Z/Y = r² MF
            "force_magnification_factor": self.magnification_factor,
        }
        d.update({old: d[new] for old, new in self.ALIASES.items()})
        d["aliases"] = dict(self.ALIASES)
        return d

    def summary(self) -> str:
        return (f"base motion {self.base_amplitude:.4g} m at {self.frequency:.4g} rad/s "
                f"(r = {self.frequency_ratio:.4g}): absolute amplitude {self.absolute_amplitude:.4g} m "
                f"(X/Y = {self.displacement_transmissibility:.4g}), relative amplitude "
                f"{self.relative_amplitude:.4g} m, force on the base {self.base_force_amplitude:.4g} N")

    def plot(self, ax=None, **style):
        """Base y(t), absolute x(t) and relative z(t) displacement over two periods
        (:func:`vibrolab.plotting.sdof.plot_base_motion_response`); returns the Figure."""
        from .plotting.sdof import plot_base_motion_response

        return plot_base_motion_response(self, ax=ax, **style)
