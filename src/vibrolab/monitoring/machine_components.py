"""The parts of a :class:`~vibrolab.monitoring.machine.Machine`: shafts, gears, belts, rolling
bearings, fans and induction motors, each a frozen dataclass in SI units (m, rad, Hz);
re-exported by :mod:`vibrolab.monitoring.machine`, which reads them from TOML.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..exceptions import ParameterError
from ..validation import require_int


class _Counted:
    """A part with a whole count (a gear's teeth, a fan's blades), named by ``_count`` and checked >= 1."""

    _count = _kind = ""

    def __post_init__(self):
        value = require_int(getattr(self, self._count), self._count, minimum=1, where=f"{self._kind} '{self.name}'")
        object.__setattr__(self, self._count, value)


@dataclass(frozen=True)
class Bearing:
    """Rolling-element bearing geometry (SI: metres, radians).

    ``n_elements`` rolling elements of diameter ``element_diameter`` on a pitch circle of
    diameter ``pitch_diameter`` with contact angle ``contact_angle``; ``shaft`` is the shaft
    turning the inner ring (outer ring stationary).  Kinematics in :mod:`.faults`.
    """

    name: str
    n_elements: int
    element_diameter: float
    pitch_diameter: float
    contact_angle: float = 0.0
    shaft: str | None = None
    designation: str | None = None
    source: str | None = None
    where: str = "bearing"

    def __post_init__(self):
        where = self.where
        if isinstance(self.n_elements, bool) or not isinstance(self.n_elements, int) or self.n_elements < 1:
            raise ParameterError(f"{where}: number of rolling elements n must be a positive integer, got {self.n_elements!r}")
        for label, v in (("element diameter d", self.element_diameter), ("pitch diameter D", self.pitch_diameter)):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ParameterError(f"{where}: {label} must be positive, got {v!r} m")
        if self.element_diameter >= self.pitch_diameter:
            raise ParameterError(
                f"{where}: element diameter d = {self.element_diameter * 1e3:.4g} mm must be smaller than the "
                f"pitch diameter D = {self.pitch_diameter * 1e3:.4g} mm (d/D < 1)"
            )
        if not (math.isfinite(self.contact_angle) and 0.0 <= self.contact_angle < math.pi / 2):
            raise ParameterError(
                f"{where}: contact angle must be in [0, 90) deg, got {math.degrees(self.contact_angle):.4g} deg"
            )
        if self.n_elements * self.element_diameter > math.pi * self.pitch_diameter * 1.0001:
            raise ParameterError(
                f"{where}: {self.n_elements} elements of d = {self.element_diameter * 1e3:.4g} mm do not fit on a pitch "
                f"circle of D = {self.pitch_diameter * 1e3:.4g} mm (n·d > π·D)"
            )

    @property
    def diameter_ratio(self) -> float:
        """r = (d/D)·cos φ (REFERENCE §1.1)."""
        return self.element_diameter / self.pitch_diameter * math.cos(self.contact_angle)

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "designation": self.designation,
            "n_elements": self.n_elements,
            "element_diameter_m": self.element_diameter,
            "pitch_diameter_m": self.pitch_diameter,
            "contact_angle_deg": math.degrees(self.contact_angle),
            "shaft": self.shaft,
            "source": self.source,
        }


@dataclass(frozen=True)
class Shaft:
    """A shaft; ``speed_hz`` (rotation frequency, Hz) may be derived from a drive (gear/belt)."""

    name: str
    speed_hz: float | None = None
    tach_channel: str | None = None
    pulses_per_rev: float = 1.0

    def to_dict(self) -> dict:
        return {"name": self.name, "speed_hz": self.speed_hz, "tach_channel": self.tach_channel}


@dataclass(frozen=True)
class Gear(_Counted):
    """A gear of ``teeth`` teeth on ``shaft``; ``meshes_with`` names the mating gear."""

    name: str
    teeth: int
    shaft: str | None = None
    meshes_with: str | None = None

    _count, _kind = "teeth", "gear"


@dataclass(frozen=True)
class Belt:
    """A belt from ``driver_shaft`` (pulley ``driver_diameter``) to ``driven_shaft``; SI metres."""

    name: str
    driver_shaft: str
    driven_shaft: str | None
    driver_diameter: float
    driven_diameter: float | None
    length: float

    def __post_init__(self):
        for label, v in (("driver_diameter", self.driver_diameter), ("driven_diameter", self.driven_diameter), ("length", self.length)):
            if v is not None and not (math.isfinite(v) and v > 0):
                raise ParameterError(f"belt '{self.name}': {label} must be positive, got {v!r} m")
        if self.length <= math.pi * self.driver_diameter / 2:
            raise ParameterError(
                f"belt '{self.name}': length {self.length:.4g} m is too short for a {self.driver_diameter:.4g} m pulley"
            )


@dataclass(frozen=True)
class Fan(_Counted):
    """A fan or impeller of ``blades`` blades on ``shaft``."""

    name: str
    blades: int
    shaft: str | None = None

    _count, _kind = "blades", "fan"


@dataclass(frozen=True)
class InductionMotor:
    """An induction motor: supply ``line_frequency_hz`` and number of ``poles`` (not pole pairs)."""

    name: str
    line_frequency_hz: float
    poles: int = 4
    shaft: str | None = None

    def __post_init__(self):
        if not (math.isfinite(self.line_frequency_hz) and self.line_frequency_hz > 0):
            raise ParameterError(f"motor '{self.name}': line_frequency must be positive, got {self.line_frequency_hz!r} Hz")
        if isinstance(self.poles, bool) or not isinstance(self.poles, int) or self.poles < 2 or self.poles % 2:
            raise ParameterError(f"motor '{self.name}': poles must be an even integer >= 2, got {self.poles!r}")

    @property
    def synchronous_speed_hz(self) -> float:
        """n_s = 2·f_line / poles (rev/s)."""
        return 2.0 * self.line_frequency_hz / self.poles
