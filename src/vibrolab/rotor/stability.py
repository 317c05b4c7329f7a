"""API 617 Level I stability screen: log decrement of the first forward mode against an applied
cross-coupled stiffness.

A destabilising cross-coupling Q (k_xy = Q, k_yx = −Q, the aerodynamic cross-coupling of an
impeller stage) is added at a node (the mid-span or the impeller) and the log decrement δ of the
lowest forward whirl mode is followed as Q grows, at the maximum continuous speed.  The screen
passes when δ stays above the criterion at the anticipated cross-coupling (API 617 8th ed.,
§2.6.5 and API 684 §2.8 — criterion δ ≥ 0.1 ⚑ from memory, kept as a parameter); Q₀ (δ = 0) is
the stability threshold.  For a Jeffcott rotor with damping c the threshold is Q₀ = c ω_n (see
:mod:`vibrolab.rotor.jeffcott`), which the tests check.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from ..exceptions import ModelError
from .model import Bearing, Rotor
from .modes import rotor_modes

#: API 617 Level I criterion on the log decrement (⚑ from memory; configurable)
MIN_LOG_DEC = 0.1


@dataclass(frozen=True)
class StabilityScreen:
    speed: float
    node: int
    cross_coupling: np.ndarray  # N/m
    logarithmic_decrements: np.ndarray
    threshold: float | None  # Q where δ = 0
    criterion: float
    anticipated: float | None
    passes: bool | None

    def to_dict(self) -> dict:
        return {"speed_rpm": self.speed * 60 / (2 * np.pi), "node": self.node,
                "cross_coupling_n_m": self.cross_coupling.tolist(), "logarithmic_decrements": self.logarithmic_decrements.tolist(),
                "threshold_cross_coupling_n_m": self.threshold, "criterion_log_dec": self.criterion,
                "anticipated_cross_coupling_n_m": self.anticipated, "passes": self.passes}

    def summary(self) -> str:
        thr = "above the range" if self.threshold is None else f"{self.threshold:.4g} N/m"
        lines = [f"API 617 Level I screen at {self.speed * 60 / (2 * np.pi):.6g} rpm, cross-coupling at node {self.node}",
                 f"first forward mode log dec: {self.logarithmic_decrements[0]:.4g} without cross-coupling; "
                 f"threshold (δ = 0) {thr}"]
        if self.anticipated is not None:
            d = float(np.interp(self.anticipated, self.cross_coupling, self.logarithmic_decrements))
            lines.append(f"at the anticipated {self.anticipated:.4g} N/m: δ = {d:.4g} (criterion ≥ {self.criterion:g}) → "
                         f"{'pass' if self.passes else 'FAIL'}")
        return "\n".join(lines)

    def plot(self, ax=None, **style):
        import matplotlib.pyplot as plt

        if ax is None:
            fig, ax = plt.subplots(figsize=(7, 4.2))
        ax.plot(self.cross_coupling, self.logarithmic_decrements, **style)
        ax.axhline(self.criterion, color="C3", ls="--", lw=0.9, label=f"criterion δ = {self.criterion:g}")
        ax.axhline(0, color="k", lw=0.6)
        if self.anticipated is not None:
            ax.axvline(self.anticipated, color="C2", ls=":", label="anticipated cross-coupling")
        ax.set(xlabel="applied cross-coupling Q [N/m]", ylabel="log dec of first forward mode",
               title="API 617 Level I stability screen")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        return ax.figure


def _first_forward_log_dec(rotor: Rotor, speed: float) -> float:
    m = rotor_modes(rotor, speed, n_modes=8, method="auto")
    for w, d in zip(m.whirl, m.logarithmic_decrements):
        if w == "forward":
            return float(d)
    return float(m.logarithmic_decrements[0])


def stability_screen(rotor: Rotor, speed: float, *, node=None, max_cross_coupling: float | None = None,
                     anticipated: float | None = None, points: int = 21, criterion: float = MIN_LOG_DEC) -> StabilityScreen:
    """δ of the first forward mode for Q from 0 to ``max_cross_coupling`` (N/m) at ``node``."""
    node = rotor.n_nodes // 2 if node is None else rotor.node_index(node, where=f"{rotor.name}: cross-coupling node")
    if max_cross_coupling is None:
        max_cross_coupling = 0.2 * max(float(np.max(np.abs(b.coefficients(speed)[0]))) for b in rotor.bearings) \
            if rotor.bearings else 1e6
    if not (max_cross_coupling > 0):
        raise ModelError(f"{rotor.name}: max_cross_coupling (the largest cross-coupling) must be positive, got {max_cross_coupling!r}")
    def delta(q):
        extra = Bearing(node, kxx=0.0, kyy=0.0, kxy=q, kyx=-q, name="applied cross-coupling")
        return _first_forward_log_dec(dataclasses.replace(rotor, bearings=rotor.bearings + (extra,)), speed)

    Q = np.linspace(0.0, max_cross_coupling, points)
    deltas = np.array([delta(q) for q in Q])
    threshold = None
    sign = np.flatnonzero((deltas[:-1] > 0) & (deltas[1:] <= 0))
    if sign.size:
        i = sign[0]
        # δ(Q) = 0 inside the sampled bracket, by Brent's method (scipy.optimize.brentq)
        threshold = float(Q[i + 1]) if deltas[i + 1] == 0 else \
            float(scipy.optimize.brentq(delta, Q[i], Q[i + 1], xtol=1e-13 * Q[i + 1], rtol=1e-10))
    passes = None
    if anticipated is not None:
        passes = bool(np.interp(anticipated, Q, deltas) >= criterion)
    return StabilityScreen(float(speed), node, Q, deltas, threshold, criterion, anticipated, passes)

