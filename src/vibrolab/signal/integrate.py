"""Integration and differentiation in the frequency domain (acceleration ↔ velocity ↔ displacement).

For a record ``x(t)`` with DFT ``X(f)``, integrating ``n`` times divides each line by
``(j 2π f)^n``, differentiating multiplies by it (Brandt & Brincker 2014, "Integrating time
signals in frequency domain – comparison with time domain integration", *Measurement* 58).  Lines below the user's high-pass
frequency ``highpass_hz`` are set to zero: without that the 1/f^n gain amplifies sensor offset
and low-frequency noise into a drifting integral.  The mean is removed first (``detrend="linear"`` removes a linear trend too).
The result is exact for components periodic in the record and above the cut-off; other
components show end effects over roughly one period of the cut-off (``pad=True`` zero-pads to
twice the length, which moves the DFT's wrap-around away from the ends at the price of a
small low-frequency error).
"""

from __future__ import annotations

import numpy as np

from ..exceptions import SignalError
from ._input import as_channels
from .._docs import fill_doc

__all__ = ["integrate", "integrate_spectrum", "differentiate", "acceleration_to_velocity", "acceleration_to_displacement",
           "velocity_to_displacement"]

_UNIT_UP = {"m/s^2": "m/s", "m/s**2": "m/s", "m/s²": "m/s", "m/s": "m", "mm/s^2": "mm/s", "mm/s": "mm",
            "in/s^2": "in/s", "in/s": "in"}
_UNIT_DOWN = {v: k for k, v in _UNIT_UP.items() if "**" not in k and "²" not in k}

#: The Parameters, Returns, Raises and Notes of :func:`integrate` and :func:`differentiate`
#: (one copy: they take the same options and share the method).
_LINE_SECTIONS = """\
Parameters
----------
%(signal_x)s
%(signal_fs)s
order : int, optional
    1, 2 or 3.
highpass_hz : float, optional
    Lines below it are removed (default when integrating: two lines, 2·fs/n — choose it
    yourself, e.g. below the lowest frequency of interest; when differentiating: none).
lowpass_hz : float, optional
    Lines above it are removed.
%(signal_detrend)s
pad : bool, optional
    Zero-pad to twice the length (moves the DFT's wrap-around away from the ends).

Returns
-------
Signal or ndarray
    A Signal for a Signal, its units shifted one step per order along ``"m/s^2"`` →
    ``"m/s"`` → ``"m"`` (rightwards when integrating, leftwards when differentiating); an
    array for an array.

Raises
------
SignalError
    Fewer than 4 samples, a bad order, cut-off or detrend.

Notes
-----
Each DFT line is divided (integration) or multiplied (differentiation) by (j2πf)^order
(Brandt & Brincker, "Integrating time signals in frequency domain", *Measurement* 58,
2014).  Exact for components periodic in the record and above the cut-off."""
_fill_lines = fill_doc(line_sections=_LINE_SECTIONS)


def integrate_spectrum(frequency_hz, spectrum, order: int = 1):
    """Integrate a spectrum ``order`` times: each line divided by (j2πf)^order, the DC line set to 0.

    ``spectrum`` may be complex (an rfft: phase kept) or real (an amplitude spectrum: the
    magnitude |A|/(2πf)^order is returned).  Brandt & Brincker 2014 (see module doc).
    """
    f = np.asarray(frequency_hz, dtype=float)
    a = np.asarray(spectrum)
    out = np.zeros(np.broadcast(f, a).shape, dtype=complex if np.iscomplexobj(a) else float)
    pos = f > 0
    w = 2.0 * np.pi * f[pos]
    if np.iscomplexobj(a):
        out[..., pos] = a[..., pos] / (1j * w) ** order
    else:
        out[..., pos] = a[..., pos] / w**order
    return out


def _shift_units(units, order):
    out = []
    for u in units:
        for _ in range(abs(order)):
            table = _UNIT_UP if order > 0 else _UNIT_DOWN
            if u in table:
                u = table[u]
            elif u in ("unknown", ""):
                u = "unknown"
            else:
                u = f"({u})*s" if order > 0 else f"({u})/s"
        out.append(u)
    return tuple(out)


def _wrap(x, data, fs, chans, units):
    from .record import Signal

    if isinstance(x, Signal):
        return Signal(data, fs, tuple(chans), tuple(units), x.source, dict(x.metadata))
    return data[0] if np.ndim(x) == 1 else data


def _apply(x, fs, order, highpass_hz, lowpass_hz, detrend, pad):
    from scipy.signal import detrend as _detrend

    data, fs, chans, units = as_channels(x, fs, what="integrate" if order > 0 else "differentiate")
    n = data.shape[1]
    if n < 4:
        raise SignalError(f"integration needs at least 4 samples, got {n}")
    if detrend:
        if detrend not in ("constant", "linear"):
            raise SignalError(f"detrend must be 'constant', 'linear' or False, got {detrend!r}")
        data = _detrend(data, axis=-1, type=detrend)
    n_fft = 2 * n if pad else n
    X = np.fft.rfft(data, n=n_fft, axis=-1)
    f = np.fft.rfftfreq(n_fft, 1.0 / fs)
    df = fs / n
    if highpass_hz is None:
        highpass_hz = 2.0 * df if order > 0 else 0.0
    highpass_hz = float(highpass_hz)
    if highpass_hz < 0 or not np.isfinite(highpass_hz):
        raise SignalError(f"highpass_hz must be a non-negative frequency, got {highpass_hz}")
    if order > 0 and highpass_hz <= 0:
        raise SignalError("integration needs a high-pass frequency > 0 Hz (highpass_hz) to avoid drift")
    if highpass_hz >= fs / 2:
        raise SignalError(f"highpass_hz = {highpass_hz:g} Hz is at or above the Nyquist frequency {fs / 2:g} Hz")
    keep = f >= highpass_hz
    if lowpass_hz is not None:
        if not 0 < float(lowpass_hz) <= fs / 2:
            raise SignalError(f"lowpass_hz must be in (0, {fs / 2:g}] Hz, got {lowpass_hz}")
        keep &= f <= float(lowpass_hz)
    jw = 2j * np.pi * f
    gain = np.zeros_like(jw)
    if order > 0:
        gain[keep] = 1.0 / jw[keep] ** order
    else:
        gain[keep] = jw[keep] ** (-order)
    y = np.fft.irfft(X * gain, n=n_fft, axis=-1)[:, :n]
    return x, y, fs, chans, _shift_units(units, order)


@_fill_lines
def integrate(x, fs=None, *, order: int = 1, highpass_hz: float | None = None, lowpass_hz: float | None = None,
              detrend="constant", pad: bool = False):
    """Integrate a record ``order`` times in the frequency domain (acceleration → velocity → displacement).

    %(line_sections)s

    Examples
    --------
    1 m/s² at 5 Hz integrates to a velocity of amplitude 1/(2π·5) m/s.

    >>> import numpy as np
    >>> import vibrolab as vl
    >>> fs = 1000.0
    >>> t = np.arange(10_000) / fs
    >>> v = vl.integrate(np.sin(2 * np.pi * 5.0 * t), fs)
    >>> round(float(abs(v).max()), 6), round(1 / (2 * np.pi * 5.0), 6)
    (0.031831, 0.031831)
    """
    if order not in (1, 2, 3):
        raise SignalError(f"integrate: order must be 1, 2 or 3, got {order}")
    x, y, fs, chans, units = _apply(x, fs, order, highpass_hz, lowpass_hz, detrend, pad)
    return _wrap(x, y, fs, chans, units)


@_fill_lines
def differentiate(x, fs=None, *, order: int = 1, highpass_hz: float | None = None, lowpass_hz: float | None = None,
                  detrend=False, pad: bool = False):
    """Differentiate a record ``order`` times in the frequency domain (multiply each line by (j2πf)^order).

    %(line_sections)s

    Examples
    --------
    1 mm at 5 Hz differentiates to a velocity of amplitude 2π·5·10⁻³ m/s.

    >>> import numpy as np
    >>> import vibrolab as vl
    >>> fs = 1000.0
    >>> t = np.arange(10_000) / fs
    >>> v = vl.differentiate(1e-3 * np.sin(2 * np.pi * 5.0 * t), fs)
    >>> round(float(abs(v).max()), 6), round(2 * np.pi * 5e-3, 6)
    (0.031416, 0.031416)
    """
    if order not in (1, 2, 3):
        raise SignalError(f"differentiate: order must be 1, 2 or 3, got {order}")
    x, y, fs, chans, units = _apply(x, fs, -order, highpass_hz, lowpass_hz, detrend, pad)
    return _wrap(x, y, fs, chans, units)


def acceleration_to_velocity(x, fs=None, *, highpass_hz=None, lowpass_hz=None):
    return integrate(x, fs, order=1, highpass_hz=highpass_hz, lowpass_hz=lowpass_hz)


def acceleration_to_displacement(x, fs=None, *, highpass_hz=None, lowpass_hz=None):
    return integrate(x, fs, order=2, highpass_hz=highpass_hz, lowpass_hz=lowpass_hz)


def velocity_to_displacement(x, fs=None, *, highpass_hz=None, lowpass_hz=None):
    return integrate(x, fs, order=1, highpass_hz=highpass_hz, lowpass_hz=lowpass_hz)
