"""Fit the confidence calibration map (vibrolab.monitoring.calibration.CALIBRATION) and check it on
a held-out seed.

Run:  OPENBLAS_NUM_THREADS=1 python benchmarks/fit_confidence_calibration.py [--per-level 20]

Fit: the synthetic benchmark (bench_diagnosis_accuracy.py) at seed 2026, 5 kinds × 5 levels
(−6…+6 dB) × ``per-level`` records; every named bearing finding gives (evidence score, right?).
Check: the same at seed 2027 (no record in common), per bin of the calibrated confidence: the
fraction right beside the bin's mean confidence.  Prints the table to paste into calibration.py.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_diagnosis_accuracy import reliability_table, run  # noqa: E402

from vibrolab.monitoring.calibration import calibrated_confidence, fit_isotonic  # noqa: E402


def main(per_level: int = 20, fit_seed: int = 2026, check_seed: int = 2027):
    rows, cpu = run(per_level, fit_seed)
    named = [r for r in rows if r[5] is not None]
    table = fit_isotonic([r[5] for r in named], [r[2] == "right" for r in named])
    print(f"fit on seed {fit_seed}: {len(rows)} cases, {len(named)} named findings, "
          f"{sum(r[2] == 'right' for r in named)} right ({cpu:.0f} s CPU)")
    print(f"CALIBRATION = {table!r}")
    held, cpu = run(per_level, check_seed)
    held = [r[:4] + (None if r[5] is None else calibrated_confidence(r[5], table), r[5]) for r in held]
    print(f"\nheld-out seed {check_seed}: {len(held)} cases ({cpu:.0f} s CPU)")
    print("\n".join(reliability_table(held, 4, "calibrated confidence (held-out seed)")))
    print("\n" + "\n".join(reliability_table(held, 5, "evidence score (held-out seed)")))


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--per-level", type=int, default=20)
    a = ap.parse_args()
    main(a.per_level)
