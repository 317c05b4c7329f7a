"""Zero-phase Butterworth filters and decimation.

Butterworth filters of order ``order`` designed as second-order sections
(:func:`scipy.signal.butter`, ``output="sos"``) and applied forwards and backwards
(:func:`scipy.signal.sosfiltfilt`): no phase shift, magnitude response squared (so the
−3 dB point of the one-way design becomes −6 dB, and the effective order doubles; Oppenheim &
Schafer, *Discrete-Time Signal Processing*, 3rd ed., §5 on zero-phase filtering).
Decimation low-passes below the new Nyquist frequency (8th-order Chebyshev I at 0.8·fs_new/2,
zero phase, :func:`scipy.signal.decimate`) before keeping every ``factor``-th sample.
"""

from __future__ import annotations

import numpy as np

from ..exceptions import SignalError
from ._input import as_channels
from .._docs import fill_doc

__all__ = ["bandpass", "lowpass", "highpass", "filter_signal", "decimate"]


def _wrap(x, data, fs):
    from .record import Signal

    if isinstance(x, Signal):
        return Signal(data, fs, x.channels, x.units, x.source, dict(x.metadata))
    return data[0] if np.ndim(x) == 1 else data


def filter_signal(x, fs=None, *, kind: str, low_hz=None, high_hz=None, order: int = 4):
    """Zero-phase Butterworth ``kind`` = "lowpass" | "highpass" | "bandpass" | "bandstop"."""
    from scipy.signal import butter, sosfiltfilt

    data, fs, _, _ = as_channels(x, fs, what=kind)
    nyq = fs / 2
    if not isinstance(order, (int, np.integer)) or not 1 <= order <= 12:
        raise SignalError(f"{kind}: order must be an integer in 1..12, got {order!r}")

    def check(name, v):
        if v is None:
            raise SignalError(f"{kind}: {name} is required")
        v = float(v)
        if not 0 < v < nyq:
            raise SignalError(f"{kind}: {name} = {v:g} Hz must be between 0 and the Nyquist frequency {nyq:g} Hz")
        return v

    if kind == "lowpass":
        wn, btype = check("high_hz (cut-off)", high_hz), "lowpass"
    elif kind == "highpass":
        wn, btype = check("low_hz (cut-off)", low_hz), "highpass"
    elif kind in ("bandpass", "bandstop"):
        lo, hi = check("low_hz", low_hz), check("high_hz", high_hz)
        if lo >= hi:
            raise SignalError(f"{kind}: low_hz ({lo:g} Hz) must be below high_hz ({hi:g} Hz)")
        wn, btype = (lo, hi), kind
    else:
        raise SignalError(f"filter kind must be lowpass/highpass/bandpass/bandstop, got {kind!r}")
    sos = butter(order, wn, btype=btype, fs=fs, output="sos")
    n = data.shape[1]
    padlen = min(n - 1, 3 * (2 * len(sos) + 1))
    if n < 4:
        raise SignalError(f"{kind}: record too short to filter ({n} samples)")
    y = sosfiltfilt(sos, data, axis=-1, padlen=padlen)
    return _wrap(x, y, fs)


def lowpass(x, fs=None, cutoff_hz=None, *, order: int = 4):
    return filter_signal(x, fs, kind="lowpass", high_hz=cutoff_hz, order=order)


def highpass(x, fs=None, cutoff_hz=None, *, order: int = 4):
    return filter_signal(x, fs, kind="highpass", low_hz=cutoff_hz, order=order)


@fill_doc
def bandpass(x, fs=None, low_hz=None, high_hz=None, *, order: int = 4):
    """Zero-phase Butterworth band-pass filter.

    Parameters
    ----------
    %(signal_x)s
    %(signal_fs)s
    low_hz, high_hz : float
        Band edges, Hz (0 < low_hz < high_hz < fs/2).
    order : int, optional
        Order of the one-way design, 1–12 (default 4).

    Returns
    -------
    Signal or ndarray
        The filtered record, the same type and shape as ``x``.

    Raises
    ------
    SignalError
        Missing or out-of-range edges, a bad order, a record of fewer than 4 samples.

    Notes
    -----
    Second-order sections (:func:`scipy.signal.butter`) applied forwards and backwards
    (:func:`scipy.signal.sosfiltfilt`): no phase shift, magnitude squared, so the −3 dB edges
    of the one-way design become −6 dB (Oppenheim & Schafer, *Discrete-Time Signal
    Processing*, 3rd ed., §5).

    Examples
    --------
    5 Hz + 50 Hz through a 30–70 Hz band: the 50 Hz sine (r.m.s. 1/√2) is what is left.

    >>> import numpy as np
    >>> import vibrolab as vl
    >>> fs = 1000.0
    >>> t = np.arange(10_000) / fs
    >>> x = np.sin(2 * np.pi * 5.0 * t) + np.sin(2 * np.pi * 50.0 * t)
    >>> y = vl.bandpass(x, fs, 30.0, 70.0)
    >>> round(float(y.std()), 3), round(2 ** -0.5, 3)
    (0.707, 0.707)
    """
    return filter_signal(x, fs, kind="bandpass", low_hz=low_hz, high_hz=high_hz, order=order)


def decimate(x, factor: int, fs=None):
    """Anti-alias filter and keep every ``factor``-th sample.

    Returns ``(y, fs_new)`` for arrays and a Signal (with ``fs/factor``) for a Signal.
    """
    from scipy.signal import decimate as _decimate

    data, fs, _, _ = as_channels(x, fs, what="decimate")
    if not isinstance(factor, (int, np.integer)) or factor < 1:
        raise SignalError(f"decimate: factor must be a positive integer, got {factor!r}")
    if factor == 1:
        y = data.copy()
    else:
        if data.shape[1] < 27 * factor:
            raise SignalError(f"decimate: record of {data.shape[1]} samples is too short for factor {factor}")
        y = data
        # scipy recommends at most 13 per IIR stage: split larger factors into stages.
        remaining = int(factor)
        while remaining > 1:
            step = remaining
            if remaining > 13:
                step = next((q for q in range(13, 1, -1) if remaining % q == 0), remaining)
            ftype = "iir" if step <= 13 else "fir"
            y = _decimate(y, step, ftype=ftype, zero_phase=True, axis=-1)
            remaining //= step
    fs_new = fs / factor
    out = _wrap(x, y, fs_new)
    from .record import Signal

    return out if isinstance(x, Signal) else (out, fs_new)
