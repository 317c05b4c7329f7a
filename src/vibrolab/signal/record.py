"""The :class:`Signal` record (a sampled multi-channel recording) and its validation.

This is the one type every signal-processing function takes (``signal/``, ``identify/``,
``monitoring/``); the readers in :mod:`vibrolab.io.signals` build it from files.  It lives here,
not in ``io/``, so that physics never imports io (docs/architecture.md, the layer rule).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace

import numpy as np

from ..exceptions import SignalError

__all__ = ["Signal", "require_variance", "check_signal_fs", "units_tuple"]


def sample_matrix(samples, where: str, *, copy: bool = False) -> np.ndarray:
    """Samples as a real float64 (n_channels, n_samples) array (a 1-D array is one channel);
    refuses complex, non-numeric, other-rank and empty data with an error naming ``where``.
    ``copy`` makes a new array even when the input already is one."""
    data = np.asarray(samples)
    if data.dtype.kind == "c":
        raise SignalError(f"{where}: samples must be real numbers, got complex data")
    try:
        data = np.array(data, dtype=np.float64) if copy else np.asarray(data, dtype=np.float64)
    except (TypeError, ValueError):
        raise SignalError(f"{where}: samples must be numbers, got dtype {data.dtype}") from None
    if data.ndim == 1:
        data = data[np.newaxis, :]
    if data.ndim != 2:
        raise SignalError(f"{where}: data must be (n_samples,) or (n_channels, n_samples), got shape {data.shape}")
    if data.shape[0] == 0 or data.shape[1] == 0:
        raise SignalError(f"{where}: empty signal (shape {data.shape})")
    return data


@dataclass(frozen=True)
class Signal:
    """A sampled multi-channel recording.

    Parameters
    ----------
    data : (n_channels, n_samples) array_like
        The samples (float64, time on the last axis).
    fs : float
        Sampling rate, Hz (> 0).
    channels : tuple of str
        Channel names, one per row, distinct.
    units : tuple of str
        The unit of each channel as declared (``"g (assumed)"``, ``"m/s^2"``, ``"N"``,
        ``"unknown"``); carried, never converted.
    source : str, optional
        Where it came from (a file name).
    metadata : dict, optional
        Anything else the file said (``{"rpm": 1797.0}`` …).

    Raises
    ------
    SignalError
        Complex or non-numeric samples, a wrong shape, an empty record, a bad ``fs``, or
        channel names or units that do not match the rows.

    Examples
    --------
    >>> import numpy as np
    >>> import vibrolab as vl
    >>> sig = vl.Signal(np.zeros((2, 500)), 1000.0, ("x", "y"), ("m/s^2", "m/s^2"))
    >>> sig.n_channels, sig.n_samples, sig.duration, sig.dt
    (2, 500, 0.5, 0.001)
    >>> sig.index("y")
    1
    """

    data: np.ndarray
    fs: float
    channels: tuple[str, ...]
    units: tuple[str, ...]
    source: str = ""
    metadata: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        where = self.source or "signal"
        data = sample_matrix(self.data, where, copy=True)
        bad = ~np.isfinite(data)
        if bad.any():
            ch, i = np.argwhere(bad)[0]
            name = self.channels[ch] if ch < len(self.channels) else str(ch)
            raise SignalError(
                f"{where}: channel {name!r} has {int(bad[ch].sum())} non-finite sample(s) "
                f"(first at sample {i}: {data[ch, i]}); remove or interpolate them first"
            )
        fs = check_signal_fs(self.fs, where)
        channels = tuple(str(c) for c in self.channels)
        if len(channels) != data.shape[0]:
            raise SignalError(f"{where}: {len(channels)} channel name(s) for {data.shape[0]} channel(s) of data")
        if len(set(channels)) != len(channels):
            raise SignalError(f"{where}: duplicate channel names {channels}")
        units = self.units
        if isinstance(units, str):
            units = (units,) * data.shape[0]
        units = tuple(str(u) for u in units)
        if len(units) != data.shape[0]:
            raise SignalError(f"{where}: {len(units)} unit(s) for {data.shape[0]} channel(s)")
        data.setflags(write=False)
        object.__setattr__(self, "data", data)
        object.__setattr__(self, "fs", fs)
        object.__setattr__(self, "channels", channels)
        object.__setattr__(self, "units", units)
        object.__setattr__(self, "metadata", dict(self.metadata or {}))

    # -- shape -------------------------------------------------------------------------------
    @property
    def n_channels(self) -> int:
        return self.data.shape[0]

    @property
    def n_samples(self) -> int:
        return self.data.shape[1]

    @property
    def duration(self) -> float:
        """Record length ``n_samples / fs`` in s."""
        return self.n_samples / self.fs

    @property
    def dt(self) -> float:
        return 1.0 / self.fs

    @property
    def time(self) -> np.ndarray:
        """Sample times in s, starting at ``metadata['t0']`` (0 when absent)."""
        t0 = float(self.metadata.get("t0", 0.0))
        return t0 + np.arange(self.n_samples) / self.fs

    # -- channels ----------------------------------------------------------------------------
    def index(self, key) -> int:
        """Row of channel ``key``.

        ``key`` may be: an ``int`` (0-based row of ``data``, negative allowed); the channel's
        name (exact, then case-insensitive); a CWRU-style suffix (``"DE"``, ``"_DE_time"``,
        ``"de"`` matches ``X105_DE_time``); or a string of digits, taken as the 0-based column
        of the *file* (so a CSV or pyFRF record with a time column at 0 has its channels at 1,
        2, …).
        """
        n = self.n_channels
        if isinstance(key, (bool, np.bool_)):
            raise SignalError(f"{self.source or 'signal'}: channel must be a name or an index, got {key!r}")
        if isinstance(key, (int, np.integer)):
            k = int(key)
            if -n <= k < n:
                return k % n
            raise SignalError(f"{self.source or 'signal'}: channel index {k} out of range ({n} channel(s): {self._list()})")
        if not isinstance(key, str):
            raise SignalError(f"{self.source or 'signal'}: channel must be a name or an index, got {key!r}")
        text = key.strip()
        if text in self.channels:
            return self.channels.index(text)
        low = text.lower()
        hits = [i for i, c in enumerate(self.channels) if c.lower() == low]
        if len(hits) == 1:
            return hits[0]
        suffix = low.strip("_")
        if suffix.endswith("_time"):
            suffix = suffix[: -len("_time")]
        hits = [i for i, c in enumerate(self.channels) if c.lower().endswith(f"_{suffix}_time") or c.lower().endswith(f"_{suffix}")]
        if len(hits) == 1:
            return hits[0]
        if len(hits) > 1:
            raise SignalError(f"{self.source or 'signal'}: channel {key!r} is ambiguous among {self._list()}")
        if re.fullmatch(r"[-+]?\d+", text):
            col = int(text)
            cols = self.metadata.get("file_columns")
            if cols is not None and col in cols:
                return list(cols).index(col)
            if cols is None:
                return self.index(col)
            raise SignalError(
                f"{self.source or 'signal'}: file column {col} is not a signal channel "
                f"(channels are columns {list(cols)}: {self._list()})"
            )
        raise SignalError(f"{self.source or 'signal'}: no channel {key!r} (channels: {self._list()})")

    def channel(self, key) -> np.ndarray:
        """The samples of one channel (read-only 1-D view); see :meth:`index` for ``key``."""
        return self.data[self.index(key)]

    def unit(self, key) -> str:
        return self.units[self.index(key)]

    def select(self, keys) -> "Signal":
        """A new Signal holding only the channels ``keys`` (one key or a sequence of keys)."""
        if isinstance(keys, (str, int, np.integer)):
            keys = [keys]
        rows = [self.index(k) for k in keys]
        meta = dict(self.metadata)
        cols = meta.get("file_columns")
        if cols is not None:
            meta["file_columns"] = tuple(cols[r] for r in rows)
        return replace(
            self,
            data=self.data[rows],
            channels=tuple(self.channels[r] for r in rows),
            units=tuple(self.units[r] for r in rows),
            metadata=meta,
        )

    def with_units(self, units) -> "Signal":
        return replace(self, units=units_tuple(units, self.n_channels, self.source))

    def _list(self) -> str:
        return ", ".join(repr(c) for c in self.channels)

    def to_dict(self) -> dict:
        """Description (not the samples) for JSON output."""
        return {
            "source": self.source,
            "fs_hz": self.fs,
            "n_samples": self.n_samples,
            "duration_s": self.duration,
            "channels": list(self.channels),
            "units": list(self.units),
            "metadata": {k: v for k, v in self.metadata.items() if k != "file_columns"},
        }

    def __repr__(self) -> str:  # arrays are long; keep it to one line
        return (
            f"Signal({self.n_channels} ch × {self.n_samples} samples, fs={self.fs:g} Hz, "
            f"channels={self.channels}, units={self.units}, source={self.source!r})"
        )


def require_variance(x: np.ndarray, what: str = "signal") -> None:
    """Raise SignalError when ``x`` is empty or constant (analyses that divide by its spread)."""
    x = np.asarray(x, dtype=float)
    if x.size == 0:
        raise SignalError(f"{what}: empty signal")
    if not np.all(np.isfinite(x)):
        raise SignalError(f"{what}: has NaN or infinite samples")
    spread = float(np.ptp(x))
    if spread == 0.0 or spread <= 1e-14 * max(float(np.max(np.abs(x))), 1e-300):
        raise SignalError(f"{what}: signal is constant (every sample = {float(x.flat[0]):g}); nothing to analyse")


def check_signal_fs(fs, where: str) -> float:
    """``fs`` as a positive finite float (Hz), or a SignalError naming ``where``."""
    if isinstance(fs, bool) or fs is None:
        raise SignalError(f"{where}: sampling rate fs must be a positive number of Hz, got {fs!r}")
    try:
        value = float(fs)
    except (TypeError, ValueError):
        raise SignalError(f"{where}: sampling rate fs must be a positive number of Hz, got {fs!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise SignalError(f"{where}: sampling rate fs must be positive and finite, got {fs!r} Hz")
    return value


def units_tuple(units, n: int, where: str) -> tuple[str, ...]:
    """One unit label per channel from ``None`` ("unknown"), one label, or a sequence."""
    if units is None:
        return ("unknown",) * n
    if isinstance(units, str):
        return (units,) * n
    units = tuple(str(u) for u in units)
    if len(units) != n:
        raise SignalError(f"{where}: {len(units)} unit(s) given for {n} channel(s)")
    return units
