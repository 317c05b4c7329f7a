"""Vibration severity: overall r.m.s. velocity (10–1000 Hz) from acceleration, ISO zones A–D.

ISO 10816-1 / 20816-1 and ISO 20816-3 measure broadband r.m.s. vibration *velocity*, normally
10–1000 Hz, on bearing housings (REFERENCE §4).  From an acceleration record the velocity is
obtained by integration in the frequency domain, V(f) = A(f)/(j·2πf), restricted to the band
(band limits applied as an ideal filter; Parseval gives the r.m.s. of what is kept) — the
standard route for accelerometer data (e.g. Brandt, *Noise and Vibration Analysis*, Wiley 2011,
§5.6 "integration and differentiation in the frequency domain").

Zone boundaries are data (``vibrolab/data/iso_severity.toml``); pass your own table to
:func:`classify_severity` to use other values.  Values marked ⚑ there are unconfirmed.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..exceptions import ParameterError, SignalError

__all__ = ["Severity", "zone_table", "velocity_rms", "classify_severity", "acceleration_scale"]

STANDARD_GRAVITY = 9.80665  # m/s², CGPM 1901 (ISO 80000-3)

DEFAULT_CLASS = "iso_10816_1.class_I"


@lru_cache(maxsize=1)
def zone_table() -> dict[str, dict]:
    """Flattened zone table: ``"iso_10816_1.class_II"`` → entry with ``boundaries_mm_s``."""
    import tomllib
    from importlib.resources import files

    raw = tomllib.loads(files("vibrolab").joinpath("data/iso_severity.toml").read_text(encoding="utf-8"))
    out = {}
    for std, classes in raw.items():
        for name, entry in classes.items():
            out[f"{std}.{name}"] = entry
    return out


def _lookup_class(machine_class: str, table: dict | None) -> tuple[str, dict]:
    table = table if table is not None else zone_table()
    key = machine_class.strip()
    if key in table:
        return key, table[key]
    # short forms: "I", "class_II", "group2_rigid"
    for k in table:
        tail = k.split(".", 1)[-1]
        if key.lower() in (tail.lower(), tail.lower().removeprefix("class_")):
            return k, table[k]
    raise ParameterError(f"severity class {machine_class!r} is unknown (known: {', '.join(sorted(table))})")


@dataclass(frozen=True)
class Severity:
    """Overall velocity r.m.s. (mm/s) in ``band_hz`` and its zone for ``machine_class``."""

    velocity_rms_mm_s: float
    zone: str
    machine_class: str
    boundaries_mm_s: tuple[float, float, float]
    band_hz: tuple[float, float]
    source: str = ""
    unconfirmed: bool = False

    def to_dict(self) -> dict:
        return {
            "velocity_rms_mm_s": self.velocity_rms_mm_s,
            "zone": self.zone,
            "machine_class": self.machine_class,
            "boundaries_mm_s": list(self.boundaries_mm_s),
            "band_hz": list(self.band_hz),
            "source": self.source,
            "unconfirmed": self.unconfirmed,
        }

    def summary(self) -> str:
        flag = " (⚑ boundaries unconfirmed)" if self.unconfirmed else ""
        return (
            f"velocity r.m.s. {self.velocity_rms_mm_s:.3g} mm/s ({self.band_hz[0]:g}–{self.band_hz[1]:g} Hz): zone {self.zone} "
            f"of {self.machine_class}, boundaries A/B {self.boundaries_mm_s[0]:g}, B/C {self.boundaries_mm_s[1]:g}, "
            f"C/D {self.boundaries_mm_s[2]:g} mm/s{flag}"
        )

    def plot(self, ax=None, **style):
        """The zones A–D as a bar with the measured velocity marked
        (:func:`vibrolab.plotting.standards.plot_severity`); returns the Figure."""
        from ..plotting.standards import plot_severity

        return plot_severity(self, ax=ax, **style)


_G_NAMES = {"g", "gn", "g0", "g_0", "g_n", "g-force", "gee", "standard_gravity"}


def acceleration_scale(units: str | None) -> tuple[float, str]:
    """Factor converting the recording's units to m/s² and the unit name read.

    ``"g"``/``"g (assumed)"``/``"g_0"``/``"gn"`` → 9.80665 (standard gravity; a bare ``g`` on an
    accelerometer channel is never the gram); otherwise any unit pint knows whose dimension is
    an acceleration (``"m/s^2"``, ``"mm/s**2"``, ``"ft/s^2"``, ``"in/s^2"``, ``"Gal"``, …).
    Anything else raises :class:`SignalError` (velocity severity needs an acceleration record).
    """
    raw = (units or "").strip()
    u = raw.lower().replace("(assumed)", "").strip()
    if u in _G_NAMES:
        return STANDARD_GRAVITY, "g"
    u = u.replace("²", "^2").replace(" ", "")
    if u in ("m/s^2", "m/s2", "m/s**2", "ms-2", "m*s^-2"):
        return 1.0, "m/s^2"
    text = raw.replace("(assumed)", "").strip().replace("²", "^2")
    if len(text) > 32:
        raise SignalError(f"units {raw[:32]!r}…: a unit name of {len(raw)} characters is not a unit")
    text = re.sub(r"(?<=[A-Za-z])2$", "^2", text)  # "m/s2", "mm/s2"
    try:
        from ..units import registry

        ureg = registry()
        q = ureg.Quantity(1.0, text)
        scale = float(q.to("m/s**2").magnitude)
    except Exception:
        scale = None
    if scale is None or not math.isfinite(scale) or scale <= 0:
        raise SignalError(
            f"units {units!r}: severity needs an acceleration unit (e.g. 'g', 'm/s^2', 'mm/s^2', 'ft/s^2')"
        )
    return scale, text


def velocity_rms(
    acceleration,
    fs: float,
    *,
    band_hz: tuple[float, float] = (10.0, 1000.0),
    scale: float = 1.0,
    spectrum: np.ndarray | None = None,
) -> float:
    """Broadband r.m.s. velocity (m/s) in ``band_hz`` of an acceleration record (m/s² × ``scale``).

    Frequency-domain integration V = A/(j2πf) over the rfft bins inside the band; the r.m.s.
    follows from Parseval's theorem (one-sided: 2·Σ|V_k|²/N², DC and Nyquist once).
    """
    a = np.asarray(acceleration, dtype=float) * scale
    if a.ndim != 1 or a.size < 16:
        raise SignalError(f"velocity r.m.s.: need a one-channel record of at least 16 samples, got shape {a.shape}")
    lo, hi = float(band_hz[0]), float(band_hz[1])
    if not (0 < lo < hi):
        raise ParameterError(f"severity band {lo:g}–{hi:g} Hz: need 0 < low < high")
    if hi > fs / 2:
        raise SignalError(f"severity band up to {hi:g} Hz exceeds the Nyquist frequency {fs / 2:g} Hz of the recording")
    n = a.size
    if n / fs < 1.0 / lo:
        raise SignalError(
            f"recording of {n / fs:.3g} s is shorter than one period of the band's lower limit {lo:g} Hz (need ≥ {1 / lo:.3g} s)"
        )
    A = np.fft.rfft(a - a.mean()) if spectrum is None else np.asarray(spectrum) * scale
    f = np.fft.rfftfreq(n, 1.0 / fs)
    keep = (f >= lo) & (f <= hi)
    from ..signal.integrate import integrate_spectrum

    V = integrate_spectrum(f[keep], A[keep])
    weight = np.full(V.size, 2.0)
    if n % 2 == 0 and keep[-1]:
        weight[-1] = 1.0
    return float(math.sqrt(np.sum(weight * np.abs(V) ** 2)) / n)


def classify_severity(
    velocity_rms_mm_s: float,
    machine_class: str = DEFAULT_CLASS,
    *,
    table: dict | None = None,
    band_hz: tuple[float, float] = (10.0, 1000.0),
) -> Severity:
    """Zone A–D of a velocity r.m.s. (mm/s) for ``machine_class`` (key of the zone table)."""
    if not (math.isfinite(velocity_rms_mm_s) and velocity_rms_mm_s >= 0):
        raise ParameterError(f"velocity r.m.s. must be a non-negative number, got {velocity_rms_mm_s!r} mm/s")
    key, entry = _lookup_class(machine_class, table)
    b = entry.get("boundaries_mm_s")
    if not (isinstance(b, (list, tuple)) and len(b) == 3 and all(isinstance(v, (int, float)) for v in b) and b[0] < b[1] < b[2]):
        raise ParameterError(f"severity class {key}: boundaries_mm_s must be three increasing numbers, got {b!r}")
    zone = "A" if velocity_rms_mm_s < b[0] else "B" if velocity_rms_mm_s < b[1] else "C" if velocity_rms_mm_s < b[2] else "D"
    return Severity(
        float(velocity_rms_mm_s),
        zone,
        key,
        (float(b[0]), float(b[1]), float(b[2])),
        (float(band_hz[0]), float(band_hz[1])),
        entry.get("source", ""),
        entry.get("status") == "unconfirmed",
    )
