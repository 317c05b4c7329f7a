"""Discrete road events: the :class:`Road` base and the deterministic roads — :class:`SineRoad`,
:class:`BumpRoad` (:func:`bump`, :func:`pothole`), :func:`speed_bump` and :class:`StepRoad`.

Every road is an object with ``height(x, y=0.0)`` (m) for distance ``x`` (m, along the road)
and lateral position ``y`` (m, + left); :mod:`vibrolab.vehicle.road` (which re-exports these)
adds the random ISO 8608 roads and measured profiles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._docs import fill_doc
from ..exceptions import ParameterError
from ..validation import require_positive

_fill = fill_doc(
    road_start="""start : float, optional
    Distance of its start, m.""",
)


def _positive(value, what, unit, allow_zero=False):
    return require_positive(value, what, unit, allow_zero=allow_zero)


# ---------------------------------------------------------------------- base class
class Road:
    """A road profile; subclasses implement :meth:`height` (m) for distance x (m)."""

    name = "road"
    #: True for random roads described by a PSD (frequency-domain analysis possible).
    is_random = False

    def height(self, x, y: float = 0.0):  # pragma: no cover - abstract
        raise NotImplementedError

    def length_needed(self) -> float:
        """Distance over which the road has features (m); 0 where it is endless."""
        return 0.0

    def to_dict(self) -> dict:
        return {"type": type(self).__name__, "name": self.name}

    def plot(self, ax=None, *, distance=None, **style):
        """Height against distance (:func:`vibrolab.plotting.ride.plot_road`); returns the Figure."""
        from ..plotting.ride import plot_road

        return plot_road(self, ax=ax, distance=distance, **style)


@dataclass(frozen=True)
class SineRoad(Road):
    """A sinusoidal road h(x) = amplitude·sin(2π x / wavelength + phase).

    At speed v the excitation frequency is v/wavelength (Hz).

    Parameters
    ----------
    amplitude : float
        m (>= 0).
    wavelength : float
        m (> 0).
    phase : float, optional
        rad.
    name : str, optional
        Display name.

    Raises
    ------
    ParameterError
        A negative amplitude or a non-positive wavelength.

    Examples
    --------
    >>> import vibrolab as vl
    >>> float(vl.SineRoad(0.01, 5.0).height(1.25))       # a quarter wavelength: the crest
    0.01
    """

    amplitude: float
    wavelength: float
    phase: float = 0.0
    name: str = "sine"

    def __post_init__(self):
        _positive(self.amplitude, "sine road amplitude", "m", allow_zero=True)
        _positive(self.wavelength, "sine road wavelength", "m")

    def height(self, x, y: float = 0.0):
        x = np.asarray(x, dtype=float)
        return self.amplitude * np.sin(2.0 * math.pi * x / self.wavelength + self.phase)

    def to_dict(self):
        return {"type": "sine", "amplitude_m": self.amplitude, "wavelength_m": self.wavelength}


@dataclass(frozen=True)
class BumpRoad(Road):
    """A single bump (``height`` > 0) or pothole (``height`` < 0) of ``length`` starting at ``start``.

    ``shape="cosine"``: h = H·(1 − cos(2π s/L))/2 for 0 ≤ s ≤ L (s = x − start), the usual
    smooth "1 − cos" bump of ride studies (e.g. Gillespie, *Fundamentals of Vehicle
    Dynamics*, ch. 5); ``shape="rectangular"``: h = H over 0 ≤ s < L (a plank or a sharp-edged
    pothole; the tyre envelopment that rounds it in reality is not modelled).
    """

    height_m: float
    length: float
    start: float = 5.0
    shape: str = "cosine"
    name: str = "bump"

    def __post_init__(self):
        if not math.isfinite(self.height_m):
            raise ParameterError(f"bump height: must be finite, got {self.height_m!r}")
        _positive(self.length, "bump length", "m")
        if self.shape not in ("cosine", "rectangular"):
            raise ParameterError(f"bump shape: must be 'cosine' or 'rectangular', got {self.shape!r}")

    def height(self, x, y: float = 0.0):
        s = np.asarray(x, dtype=float) - self.start
        inside = (s >= 0) & (s < self.length)
        if self.shape == "cosine":
            h = 0.5 * self.height_m * (1.0 - np.cos(2.0 * math.pi * s / self.length))
        else:
            h = np.full_like(s, self.height_m)
        return np.where(inside, h, 0.0)

    def length_needed(self):
        return self.start + self.length

    def to_dict(self):
        return {"type": "pothole" if self.height_m < 0 else "bump", "height_m": self.height_m,
                "length_m": self.length, "start_m": self.start, "shape": self.shape}


@_fill
def bump(height: float, length: float, *, shape: str = "cosine", start: float = 5.0) -> BumpRoad:
    """A single bump on a flat road.

    Parameters
    ----------
    height : float
        H, m (> 0).
    length : float
        L, m (> 0).
    shape : str, optional
        ``"cosine"`` (h = H (1 − cos(2π s/L))/2, the "1 − cos" bump of ride studies,
        Gillespie, *Fundamentals of Vehicle Dynamics*, ch. 5) or ``"rectangular"`` (a plank).
    %(road_start)s

    Returns
    -------
    BumpRoad
        A bump of height +H.

    Raises
    ------
    ParameterError
        A non-positive height or length, an unknown shape.

    Examples
    --------
    >>> import vibrolab as vl
    >>> b = vl.bump(0.05, 0.5)
    >>> b.height([4.0, 5.25, 6.0]).tolist()              # flat, the top, flat again
    [0.0, 0.05, 0.0]
    """
    _positive(height, "bump height", "m")
    return BumpRoad(float(height), float(length), float(start), shape, name="bump")


@_fill
def pothole(depth: float, length: float, *, shape: str = "cosine", start: float = 5.0) -> BumpRoad:
    """A pothole: a negative bump.

    Parameters
    ----------
    depth : float
        m, given positive.
    length : float
        m (> 0).
    shape : str, optional
        ``"cosine"`` or ``"rectangular"`` (a sharp-edged pothole; tyre envelopment is not
        modelled).
    %(road_start)s

    Returns
    -------
    BumpRoad
        A bump of height −depth: the same shape, downwards.

    Raises
    ------
    ParameterError
        A non-positive depth or length, an unknown shape.

    Examples
    --------
    >>> import vibrolab as vl
    >>> float(vl.pothole(0.05, 0.5).height(5.25))
    -0.05
    """
    _positive(depth, "pothole depth", "m")
    return BumpRoad(-float(depth), float(length), float(start), shape, name="pothole")


@dataclass(frozen=True)
class SpeedBumpRoad(Road):
    """A road hump: ``profile="round"`` is the circular-arc ("Watts") hump approximated by a
    parabola h = H·(1 − (2s/L − 1)²); ``profile="flat"`` is a flat-topped table with linear
    ramps of ``ramp_length`` each side.  Typical UK round-top humps are 3.7 m long and
    50–100 mm high (UK DfT Traffic Advisory Leaflet 7/96 "Highways (Road Humps) Regulations");
    the default (75 mm × 3.7 m) is a typical value, not a design rule."""

    height_m: float = 0.075
    length: float = 3.7
    start: float = 5.0
    profile: str = "round"
    ramp_length: float = 1.0
    name: str = "speed bump"

    def __post_init__(self):
        _positive(self.height_m, "speed bump height", "m")
        _positive(self.length, "speed bump length", "m")
        if self.profile not in ("round", "flat"):
            raise ParameterError(f"speed bump profile: must be 'round' or 'flat', got {self.profile!r}")
        if self.profile == "flat" and not 0 < 2 * self.ramp_length <= self.length:
            raise ParameterError(f"speed bump ramp_length: must be in (0, length/2], got {self.ramp_length:g} m")

    def height(self, x, y: float = 0.0):
        s = np.asarray(x, dtype=float) - self.start
        inside = (s >= 0) & (s <= self.length)
        if self.profile == "round":
            h = self.height_m * (1.0 - (2.0 * s / self.length - 1.0) ** 2)
        else:
            r = self.ramp_length
            h = self.height_m * np.clip(np.minimum(s, self.length - s) / r, 0.0, 1.0)
        return np.where(inside, h, 0.0)

    def length_needed(self):
        return self.start + self.length

    def to_dict(self):
        return {"type": "speed_bump", "height_m": self.height_m, "length_m": self.length,
                "start_m": self.start, "profile": self.profile}


@_fill
def speed_bump(height: float = 0.075, length: float = 3.7, *, profile: str = "round",
               start: float = 5.0, ramp_length: float = 1.0) -> SpeedBumpRoad:
    """A road hump (speed bump).

    Parameters
    ----------
    height : float, optional
        H, m (default 75 mm).
    length : float, optional
        L, m (default 3.7 m).
    profile : str, optional
        ``"round"``: the circular-arc ("Watts") hump approximated by the parabola
        h = H (1 − (2s/L − 1)²); ``"flat"``: a flat-topped table with linear ramps.
    %(road_start)s
    ramp_length : float, optional
        Ramp length of a flat hump, m (<= L/2).

    Returns
    -------
    SpeedBumpRoad

    Raises
    ------
    ParameterError
        A non-positive height or length, an unknown profile, a ramp longer than L/2.

    Notes
    -----
    Typical UK round-top humps are 3.7 m long and 50–100 mm high (UK DfT Traffic Advisory
    Leaflet 7/96); the default is a typical value, not a design rule.

    Examples
    --------
    >>> import vibrolab as vl
    >>> hump = vl.speed_bump()
    >>> float(hump.height(5.0 + 3.7 / 2)), float(hump.height(5.0 + 3.7 / 4))   # H, then ¾ H
    (0.075, 0.05625)
    """
    return SpeedBumpRoad(float(height), float(length), float(start), profile, float(ramp_length))


@dataclass(frozen=True)
class StepRoad(Road):
    """A step of ``height_m`` (up if > 0) at distance ``position`` (a kerb, a bridge joint)."""

    height_m: float
    position: float = 5.0
    name: str = "step"

    def __post_init__(self):
        if not math.isfinite(self.height_m):
            raise ParameterError(f"step height: must be finite, got {self.height_m!r}")

    def height(self, x, y: float = 0.0):
        x = np.asarray(x, dtype=float)
        return np.where(x >= self.position, self.height_m, 0.0)

    def length_needed(self):
        return self.position

    def to_dict(self):
        return {"type": "step", "height_m": self.height_m, "position_m": self.position}
