"""Calibrated confidence of a named bearing finding: a monotone map from the evidence score to P(right).

The bearing rules score a match 0–1 (:func:`.rules._bearing_confidence`: line strength,
harmonics, sidebands, distance from nominal) — an *evidence score* that ranks findings but is not
a probability.  This module maps it to the fraction of named findings that were right, fitted by
isotonic regression (pool-adjacent-violators; Barlow, Bartholomew, Bremner & Brunk, *Statistical
Inference under Order Restrictions*, Wiley 1972; Zadrozny & Elkan, KDD 2002 for its use as a
calibration map) on the synthetic benchmark (:mod:`.synthetic`), with two guards:

* the scores are first pooled into bins of at least ``min_bin`` findings (a bin of one right
  finding says little), then adjacent bins are merged while their estimates decrease;
* each bin's estimate is the Laplace (rule-of-succession) mean (k + 1)/(n + 2) of k right out of
  n, so a bin with no wrong finding reads below 1 — it cannot promise certainty.

:data:`CALIBRATION` holds the fit: ``(score upper bound, P(right))`` steps, fitted by
``benchmarks/fit_confidence_calibration.py`` on seed 2026 (500 cases, −6…+6 dB) and checked on the
held-out seed 2027 (docs/monitoring.md, "Calibrated confidence").  Shaft, gear and electrical
findings keep their rule confidence (not calibrated); the doubt factors of :mod:`.verdict` apply
after this map.
"""

from __future__ import annotations

import bisect

__all__ = ["CALIBRATION", "calibrated_confidence", "fit_isotonic"]

#: (upper bound of the evidence score, P(right)) — benchmarks/fit_confidence_calibration.py, seed 2026:
#: 500 cases, 249 named bearing findings, all 249 right; bins of ≥ 25 findings, so each reads
#: (25 + 1)/(25 + 2) = 0.963 (the last, 50 findings, 0.98).  Upper bounds rounded up to 4 decimals.
CALIBRATION: tuple[tuple[float, float], ...] = (
    (0.5134, 0.963), (0.6594, 0.963), (0.7183, 0.963), (0.7407, 0.963), (0.7652, 0.963),
    (0.7903, 0.963), (0.8161, 0.963), (0.8472, 0.963), (1.0000, 0.98),
)


def calibrated_confidence(score: float, table=CALIBRATION) -> float:
    """P(right) for a named bearing finding of evidence ``score`` (a step function, non-decreasing)."""
    uppers = [u for u, _ in table]
    i = min(bisect.bisect_left(uppers, float(score)), len(table) - 1)
    return float(table[i][1])


def fit_isotonic(scores, right, *, min_bin: int = 25) -> tuple[tuple[float, float], ...]:
    """Monotone steps ``(score upper bound, P(right))`` from findings' scores and whether each was right."""
    pairs = sorted(zip((float(s) for s in scores), (bool(r) for r in right)))
    if not pairs:
        return ((1.0, 0.5),)
    blocks: list[list] = []  # [upper score, k right, n]
    for s, r in pairs:
        if blocks and (blocks[-1][2] < min_bin or s == blocks[-1][0]):
            b = blocks[-1]
            b[0], b[1], b[2] = s, b[1] + r, b[2] + 1
        else:
            blocks.append([s, int(r), 1])
    if len(blocks) > 1 and blocks[-1][2] < min_bin:  # a short last bin joins its neighbour
        last = blocks.pop()
        blocks[-1] = [last[0], blocks[-1][1] + last[1], blocks[-1][2] + last[2]]

    def p(b):
        return (b[1] + 1) / (b[2] + 2)

    merged: list[list] = []
    for b in blocks:  # pool adjacent violators on the Laplace estimates
        merged.append(list(b))
        while len(merged) > 1 and p(merged[-2]) > p(merged[-1]):
            hi = merged.pop()
            lo = merged.pop()
            merged.append([hi[0], lo[1] + hi[1], lo[2] + hi[2]])
    steps = [(b[0], round(p(b), 3)) for b in merged]
    steps[-1] = (max(1.0, steps[-1][0]), steps[-1][1])
    return tuple(steps)
