"""Time-domain features of a vibration record.

Definitions (Randall 2011, *Vibration-based Condition Monitoring*, Wiley — the simple
time-domain indicators RMS, crest factor and kurtosis; ISO 13373-2:2016, processing of
vibration data for condition monitoring):

* ``rms = sqrt(mean(x²))`` of the record *after* removing its mean (``remove_mean=True``,
  the default; set False for the raw RMS including DC);
* ``peak = max |x|``, ``peak_to_peak = max x - min x``;
* ``crest_factor = peak / rms`` (√2 for a sine, ≈ 3–4 for Gaussian noise, large for impacts);
* ``kurtosis = m4 / m2²`` (Pearson, *not* excess: 3 for a Gaussian, 1.5 for a sine);
* ``skewness = m3 / m2^1.5``;
  with central moments ``m_k = mean((x - mean x)^k)`` (biased estimators, as in
  :func:`scipy.stats.kurtosis` with ``fisher=False, bias=True``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..exceptions import SignalError
from .record import require_variance
from ._input import as_channels
from .._docs import fill_doc

__all__ = ["Features", "features", "rms", "peak", "peak_to_peak", "crest_factor", "kurtosis", "skewness"]


def _prep(x, remove_mean=True):
    x = np.asarray(x, dtype=float)
    return x - x.mean(axis=-1, keepdims=True) if remove_mean else x


def rms(x, *, remove_mean: bool = True, axis=-1):
    return np.sqrt(np.mean(_prep(x, remove_mean) ** 2, axis=axis))


def peak(x, *, remove_mean: bool = True, axis=-1):
    return np.max(np.abs(_prep(x, remove_mean)), axis=axis)


def peak_to_peak(x, axis=-1):
    return np.ptp(np.asarray(x, dtype=float), axis=axis)


def crest_factor(x, *, remove_mean: bool = True, axis=-1):
    """peak / rms — the one crest factor (mean removed by default, see the module doc).

    ``remove_mean=False`` is the raw ratio, as ISO 2631-1 §6.2.1 uses it on a frequency-
    weighted acceleration (which has no DC: every weighting includes a high-pass);
    :func:`vibrolab.vehicle.comfort.crest_factor` calls this with it.
    """
    x = np.asarray(x, dtype=float)
    require_variance(x, "crest_factor")
    return peak(x, remove_mean=remove_mean, axis=axis) / rms(x, remove_mean=remove_mean, axis=axis)


def _standardized_moment(x, order: int, name: str):
    """E[(x − μ)^p] / σ^p along the last axis (population moments; Bendat & Piersol, *Random
    Data*, 4th ed., §3.2.4): p = 3 the skewness, p = 4 the kurtosis (3 for a Gaussian)."""
    x = np.asarray(x, dtype=float)
    require_variance(x, name)
    d = _prep(x)
    m2 = np.mean(d**2, axis=-1)
    return np.mean(d**order, axis=-1) / m2 ** (order / 2)


def kurtosis(x):
    return _standardized_moment(x, 4, "kurtosis")


def skewness(x):
    return _standardized_moment(x, 3, "skewness")


@dataclass(frozen=True)
class Features:
    """Per-channel features; every array has one entry per channel."""

    channels: tuple[str, ...]
    units: tuple[str, ...]
    fs: float
    n_samples: int
    mean: np.ndarray
    rms: np.ndarray
    peak: np.ndarray
    peak_to_peak: np.ndarray
    crest_factor: np.ndarray
    kurtosis: np.ndarray
    skewness: np.ndarray

    NAMES = ("mean", "rms", "peak", "peak_to_peak", "crest_factor", "kurtosis", "skewness")

    def to_dict(self) -> dict:
        return {
            "fs_hz": self.fs,
            "n_samples": self.n_samples,
            "duration_s": self.n_samples / self.fs,
            "channels": [
                {"channel": c, "units": u, **{k: float(getattr(self, k)[i]) for k in self.NAMES}}
                for i, (c, u) in enumerate(zip(self.channels, self.units))
            ],
        }

    def plot(self, ax=None, **kwargs):
        from ..plotting.signals import plot_features

        return plot_features(self, ax=ax, **kwargs)

    def summary(self) -> str:
        """Record length and one row per channel: r.m.s., peak, peak-to-peak (channel units),
        crest factor, kurtosis, skewness."""
        from .._text import fmt, text_table

        head = f"fs = {fmt(self.fs, 'Hz')}, {self.n_samples} samples ({fmt(self.n_samples / self.fs, 's')})"
        rows = [(c, u, fmt(float(self.rms[i])), fmt(float(self.peak[i])), fmt(float(self.peak_to_peak[i])),
                 fmt(float(self.crest_factor[i])), fmt(float(self.kurtosis[i])), fmt(float(self.skewness[i])))
                for i, (c, u) in enumerate(zip(self.channels, self.units))]
        return head + "\n" + text_table(rows, headers=["channel", "units", "rms", "peak", "peak-to-peak", "crest factor",
                                                       "kurtosis", "skewness"])

    def to_dataframe(self):
        """One row per channel (index ``channel``): ``units`` and every feature of :attr:`NAMES`."""
        import pandas as pd

        cols = {"units": list(self.units), **{k: np.asarray(getattr(self, k), dtype=float) for k in self.NAMES}}
        return pd.DataFrame(cols, index=pd.Index(list(self.channels), name="channel"))


@fill_doc
def features(x, fs=None, *, channels=None, units=None) -> Features:
    """Time-domain condition indicators of every channel: mean, r.m.s., peak, crest factor, ...

    Parameters
    ----------
    %(signal_x)s
    %(signal_fs)s
    %(signal_channels_units)s

    Returns
    -------
    Features
        ``mean``, ``rms``, ``peak``, ``peak_to_peak``, ``crest_factor``, ``kurtosis``,
        ``skewness``, each (n_channels,), in the signal's unit (dimensionless ratios).

    Raises
    ------
    SignalError
        An empty, constant or non-finite record.

    Notes
    -----
    Definitions as Randall, *Vibration-based Condition Monitoring*, Wiley 2011 (r.m.s., crest
    factor, kurtosis of the mean-removed record) and ISO 13373-2:2016.

    Examples
    --------
    A sine of amplitude 2: r.m.s. 2/√2, crest factor √2, kurtosis 3/2.

    >>> import numpy as np
    >>> import vibrolab as vl
    >>> fs = 1000.0
    >>> t = np.arange(10_000) / fs
    >>> f = vl.features(2.0 * np.sin(2 * np.pi * 50.0 * t), fs)
    >>> round(float(f.rms[0]), 4), round(float(f.crest_factor[0]), 4), round(float(f.kurtosis[0]), 4)
    (1.4142, 1.4142, 1.5)
    """
    data, fs, chans, un = as_channels(x, fs if fs is not None else (None if hasattr(x, "fs") else 1.0),
                                      what="features", channels=channels, units=units)
    with np.errstate(over="ignore"):  # huge samples are reported below, by name
        for i, c in enumerate(chans):
            require_variance(data[i], f"features: channel {c!r}")
    # Work on x / max|x| (kurtosis, skewness and crest factor are scale-free): x**4 overflows
    # from |x| ≈ 1e77, and ±1e308 data gave inf and null (issue #15 item 11).
    scale = np.max(np.abs(data), axis=1, keepdims=True)
    u = data / scale
    s = scale[:, 0]
    with np.errstate(over="ignore"):
        out = Features(
            channels=tuple(chans), units=tuple(un), fs=fs, n_samples=data.shape[1],
            mean=u.mean(axis=1) * s, rms=rms(u) * s, peak=peak(u) * s, peak_to_peak=peak_to_peak(u) * s,
            crest_factor=crest_factor(u), kurtosis=kurtosis(u), skewness=skewness(u),
        )
    for name in Features.NAMES:
        bad = ~np.isfinite(np.asarray(getattr(out, name), dtype=float))
        if bad.any():
            c = chans[int(np.argmax(bad))]
            raise SignalError(f"features: channel {c!r}: {name} exceeds the float range "
                              f"(samples up to {float(s[int(np.argmax(bad))]):.3g})")
    return out
