"""Recordings diagnosed per second for a CWRU-length record (12 kHz, ~10 s, 121 265 samples).

Run:  OPENBLAS_NUM_THREADS=1 python benchmarks/bench_diagnose.py

Side by side in the same run:
* vibrolab ``diagnose`` (full: speed refinement, spectra, kurtogram, envelope, severity, all
  rules) on CWRU 105.mat DE (or a synthetic record of the same length when the data is absent);
* the envelope part alone (``envelope_spectrum`` with the kurtogram);
* a plain scipy baseline doing only what the MANIFEST sanity check did: 4th-order Butterworth
  band-pass 2.5–4.5 kHz (``sosfiltfilt``), ``scipy.signal.hilbert`` envelope, Hann FFT — no band
  selection, no rules, no severity.
* the same diagnosis on CWRU 118, where the first stage names nothing and the second stage
  (raw kurtogram band, whitened sub-bands) runs;
* the opt-in methods (``method="cyclic"``, ``method="med"``) on the same record as the first row.
Process CPU time, medians of repeats with min–max; ratios relative to the scipy baseline.
"""

from __future__ import annotations

import os
import platform
import statistics
import time
import warnings
from pathlib import Path

import numpy as np

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "cwru" / "105.mat"


def _load():
    if DATA.exists():
        from vibrolab.io.signals import read_signal

        s = read_signal(DATA)
        return s, s.channel("DE"), s.fs, "CWRU 105.mat DE"
    rng = np.random.default_rng(0)
    x = rng.standard_normal(121265) * 0.1
    return None, x, 12000.0, "synthetic (CWRU length)"


def _time(fn, repeats):
    """Process CPU time per call (median, min, max): the machine is shared, wall time swings."""
    out = []
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        out.append(time.process_time() - t0)
    return statistics.median(out), min(out), max(out)


def main(repeats: int = 15):
    from scipy.signal import butter, hilbert, sosfiltfilt

    from vibrolab.monitoring.diagnose import diagnose
    from vibrolab.monitoring.envelope import envelope_spectrum

    sig, x, fs, what = _load()
    warnings.simplefilter("ignore")

    def full():
        if sig is not None:
            return diagnose(sig, bearing="6205")
        return diagnose(x, fs=fs, bearing="6205", speed_hz=29.95, units="g")

    sig118 = None
    p118 = DATA.parent / "118.mat"
    if p118.exists():
        from vibrolab.io.signals import read_signal

        sig118 = read_signal(p118)

    def second_stage():  # nothing named on the first stage: kurtogram + whitened sub-bands too
        return diagnose(sig118, bearing="6205")

    def opt_in(method):  # the opt-in methods on the same record (not the default path)
        if sig is not None:
            return lambda: diagnose(sig, bearing="6205", method=method)
        return lambda: diagnose(x, fs=fs, bearing="6205", speed_hz=29.95, units="g", method=method)

    def env_only():
        return envelope_spectrum(x, fs, min_bandwidth_hz=500)

    sos = butter(4, [2500, 4500], btype="bandpass", fs=fs, output="sos")

    def scipy_baseline():
        y = sosfiltfilt(sos, x)
        e = np.abs(hilbert(y))
        w = np.hanning(e.size)
        return np.abs(np.fft.rfft((e - e.mean()) * w))

    for fn in (full, env_only, scipy_baseline) + ((second_stage,) if sig118 is not None else ()):  # warm-up
        fn()
    rows = [
        ("vibrolab diagnose (full)", _time(full, repeats)),
    ] + ([("vibrolab diagnose, second stage (CWRU 118: nothing named first)", _time(second_stage, repeats))]
         if sig118 is not None else []) + [
        ("vibrolab diagnose --method cyclic (opt-in)", _time(opt_in("cyclic"), max(3, repeats // 3))),
        ("vibrolab diagnose --method med (opt-in)", _time(opt_in("med"), max(3, repeats // 3))),
        ("vibrolab envelope_spectrum + kurtogram", _time(env_only, repeats)),
        ("scipy butter+sosfiltfilt+hilbert+FFT (fixed band)", _time(scipy_baseline, repeats)),
    ]
    base = rows[-1][1][0]
    print(f"record: {what}, {x.size} samples at {fs:g} Hz ({x.size / fs:.2f} s); {repeats} repeats")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}")
    print()
    print("| pipeline (process CPU time) | median ms | min–max ms | recordings/s | time vs scipy baseline |")
    print("|---|---|---|---|---|")
    for name, (med, lo, hi) in rows:
        print(f"| {name} | {med * 1e3:.1f} | {lo * 1e3:.1f}–{hi * 1e3:.1f} | {1 / med:.1f} | {med / base:.2f}× |")


if __name__ == "__main__":
    main()
