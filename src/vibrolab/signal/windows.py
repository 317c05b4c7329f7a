"""Window functions for spectral analysis and impact testing.

Window specifications are strings ``"name"`` or ``"name:parameter"``:

* ``"rectangular"`` (``"boxcar"``, ``"none"``), ``"hann"``, ``"hamming"``, ``"blackman"``,
  ``"flattop"`` — periodic (DFT-even) forms from :func:`scipy.signal.get_window`, as is right
  for spectral analysis (Harris 1978, "On the use of windows for harmonic analysis with the
  discrete Fourier transform", Proc. IEEE 66(1), §II).  The flat-top window has < 0.01 dB
  scalloping loss, so a sine's amplitude reads true wherever it falls between bins.
* ``"force:F"`` — impact-test force window: 1 over the first fraction ``F`` of the record,
  0 after (removes the noise after the hammer pulse), as in pyFRF's ``Force:F``.
* ``"exponential:E"`` — impact-test response window ``w[n] = E ** (n / (N-1))``: decays
  from 1 to ``E`` at the last sample (pyFRF's ``Exponential:E``).  It forces a lightly damped
  response to die out within the record (no leakage) but adds a known decay rate
  ``σ_w = -ln(E) / ((N-1) Δt)`` to every mode; :func:`exponential_decay_rate` gives it so that
  identified damping can be corrected: ``ζ_true ω_n = ζ_meas ω_n - σ_w`` (Ewins 2000,
  *Modal Testing*, 2nd ed., ch. 3 on windowing impact records; Fladung & Rost 1997, "Application and
  correction of the exponential window for frequency response functions", MSSP 11(1)).
"""

from __future__ import annotations

import math

import numpy as np

from ..exceptions import SignalError

__all__ = ["get_window", "parse_window", "exponential_decay_rate", "WINDOW_NAMES"]

_ALIASES = {
    "rect": "boxcar",
    "rectangular": "boxcar",
    "uniform": "boxcar",
    "none": "boxcar",
    "boxcar": "boxcar",
    "hann": "hann",
    "hanning": "hann",
    "hamming": "hamming",
    "blackman": "blackman",
    "blackmanharris": "blackmanharris",
    "flattop": "flattop",
    "flat-top": "flattop",
    "flat_top": "flattop",
    "force": "force",
    "exponential": "exponential",
    "exp": "exponential",
}

WINDOW_NAMES = ("rectangular", "hann", "hamming", "blackman", "blackmanharris", "flattop", "force:F", "exponential:E")


def parse_window(spec, field: str = "window") -> tuple[str, float | None]:
    """``"exponential:0.01"`` → ("exponential", 0.01); raises SignalError on an unknown name
    (messages name ``field``, the field the spec came from, e.g. ``force_window``)."""
    if spec is None:
        return "boxcar", None
    text = str(spec).strip().lower()
    name, _, arg = text.partition(":")
    name = name.strip()
    if name not in _ALIASES:
        raise SignalError(f"{field} {spec!r} is not known (choose from {', '.join(WINDOW_NAMES)})")
    name = _ALIASES[name]
    param = None
    if arg.strip():
        try:
            param = float(arg)
        except ValueError:
            raise SignalError(f"{field} {spec!r}: parameter {arg!r} is not a number") from None
    if name == "force":
        param = 0.01 if param is None else param
        if not 0 < param <= 1:
            raise SignalError(f"{field} {spec!r}: force-window fraction must be in (0, 1], got {param:g}")
    elif name == "exponential":
        param = 0.01 if param is None else param
        if not 0 < param <= 1:
            raise SignalError(f"{field} {spec!r}: exponential end value must be in (0, 1], got {param:g}")
    elif param is not None:
        raise SignalError(f"{field} {spec!r}: {name} takes no parameter")
    return name, param


def get_window(spec, n: int) -> np.ndarray:
    """The window ``spec`` (see module doc) as an array of ``n`` samples."""
    name, param = parse_window(spec)
    if n < 1:
        raise SignalError(f"window length must be at least 1, got {n}")
    if name == "force":
        w = np.zeros(n)
        w[: max(1, int(param * n))] = 1.0
        return w
    if name == "exponential":
        return np.exp(math.log(param) * np.arange(n) / max(n - 1, 1))
    from scipy.signal import get_window as _scipy_window

    return _scipy_window(name, n, fftbins=True)


def exponential_decay_rate(spec, n: int, fs: float) -> float:
    """Decay rate σ_w (1/s) that window ``spec`` adds to every mode (0 unless exponential).

    ``w(t) = exp(-σ_w t)`` with ``σ_w = -ln(E) / ((n-1)/fs)`` (see module doc).
    """
    name, param = parse_window(spec)
    if name != "exponential" or param == 1.0:
        return 0.0
    return -math.log(param) * fs / max(n - 1, 1)
