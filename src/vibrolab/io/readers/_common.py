"""Helpers shared by the readers: size limits, file checks, time columns, array orientation."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ...exceptions import SignalError
from ...signal.record import check_signal_fs

#: Largest signal file (bytes on disk) the readers open.  A CWRU record is 3 MB, an IMS
#: snapshot 1.1 MB; 256 MiB holds 32 million float64 samples (an hour at 8.9 kHz).
MAX_SIGNAL_FILE_BYTES = 256 * 2**20
#: Largest decompressed size (bytes) of the arrays in an ``.npz`` (a zip may expand 1000×):
#: checked from the zip directory *before* anything is decompressed.
MAX_DECOMPRESSED_BYTES = 256 * 2**20

_TIME_NAMES = {"t", "time", "time_s", "time(s)", "time [s]", "time (s)", "seconds", "s", "t_s", "t [s]", "t (s)"}


def _mib(n: int) -> str:
    return f"{n / 2**20:.4g} MiB"


def check_regular_file(p: Path) -> None:
    """Refuse anything but a regular file (``/dev/zero``, FIFOs, sockets) and files over the cap."""
    from ...validation import require_regular_file

    where = str(p)
    if os.path.isdir(p):
        raise IsADirectoryError(21, "Is a directory", where)
    size = require_regular_file(p, what="recording file", error=SignalError)
    if size > MAX_SIGNAL_FILE_BYTES:
        raise SignalError(
            f"{where}: file size {_mib(size)} exceeds the limit of {_mib(MAX_SIGNAL_FILE_BYTES)} "
            "for one recording (vibrolab.io.readers.MAX_SIGNAL_FILE_BYTES); split it"
        )


def _fs_from_time(t: np.ndarray, where: str) -> tuple[float, float]:
    """(fs, t0) from a time column; refuse a non-uniform or non-increasing time base."""
    if t.size < 2:
        raise SignalError(f"{where}: need at least 2 samples to derive fs from the time column")
    dt = np.diff(t)
    step = (t[-1] - t[0]) / (t.size - 1)
    if not np.all(dt > 0) or step <= 0:
        i = int(np.argmax(~(dt > 0)))
        raise SignalError(f"{where}: time column is not strictly increasing (at sample {i + 1}: {t[i]} → {t[i + 1]})")
    dev = np.max(np.abs(dt - step))
    # Text files round the time stamps; allow 1 % of a step of jitter (round-off), no more.
    if dev > 0.01 * step + 1e-12 * abs(t[-1]):
        i = int(np.argmax(np.abs(dt - step)))
        raise SignalError(
            f"{where}: time column is not uniformly sampled (step {dt[i]:.6g} s at sample {i} vs mean "
            f"{step:.6g} s); resample it first or give fs= and time_column=False"
        )
    # Round-off in stored time stamps: 1/step of 1/25600 s reads 25600.0000000002; keep 12 digits.
    return float(f"{1.0 / step:.12g}"), float(t[0])


def _is_signal_array(v) -> bool:
    a = np.asarray(v)
    return a.dtype.kind in "fiu" and a.ndim in (1, 2) and a.size > 1


def _as_channels(arr: np.ndarray) -> np.ndarray:
    """Orient a 1-D/2-D array as (n_channels, n_samples): samples along the longer axis."""
    arr = np.asarray(arr, dtype=float)
    if arr.ndim == 1:
        return arr[np.newaxis, :]
    return arr if arr.shape[1] >= arr.shape[0] else arr.T
