"""Resonance peaks of a measured FRF: local maxima of |H| (the largest over the outputs) with a
prominence of at least ``min_prominence`` × the largest magnitude, at least ``min_separation_hz``
apart (default 3 lines) — :func:`scipy.signal.find_peaks`.  Used by :mod:`~vibrolab.identify.peaks`
(mode-by-mode fits) and :meth:`vibrolab.identify.frf_estimation.FRFEstimate.summary`; a module of
its own so that the estimate does not import the fits.
"""

from __future__ import annotations

import numpy as np

from ..exceptions import SignalError

__all__ = ["find_frf_peaks"]


def find_frf_peaks(frequency_hz, H, n_modes, *, min_prominence=0.02, min_separation_hz=None):
    from scipy.signal import find_peaks

    mag = np.abs(np.atleast_2d(H)).max(axis=0)
    df = frequency_hz[1] - frequency_hz[0]
    dist = 3 if min_separation_hz is None else max(1, int(round(min_separation_hz / df)))
    idx, props = find_peaks(mag, prominence=min_prominence * mag.max(), distance=dist)
    if idx.size == 0:
        raise SignalError("no resonance peaks found in the FRF band")
    order = np.argsort(props["prominences"])[::-1][:n_modes]
    return np.sort(frequency_hz[idx[order]])
