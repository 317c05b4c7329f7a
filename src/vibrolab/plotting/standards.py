"""A measured value against the bands of the standard that judges it: vibration severity zones
(ISO 10816-1 / 20816), whole-body comfort reactions (ISO 2631-1 Annex C) and road classes
(ISO 8608).  matplotlib is imported inside; each takes ``ax=`` and returns the Figure (the
plotting contract, :mod:`vibrolab.plotting`).
"""

from __future__ import annotations

import numpy as np

from .text import plain

_ZONE_COLOURS = {"A": "#2ca02c", "B": "#bcbd22", "C": "#ff7f0e", "D": "#d62728"}


def _axes(ax, figsize):
    if ax is not None:
        return ax.figure, ax
    from . import new_figure

    fig, axes = new_figure(figsize=figsize)
    return fig, axes[0, 0]


def plot_severity(severity, *, ax=None, **style):
    """The zones A–D of the machine class as one horizontal bar (mm/s r.m.s.), the measured
    velocity marked by a vertical line.  Returns the Figure."""
    fig, ax = _axes(ax, (8, 2.4))
    b = severity.boundaries_mm_s
    top = max(1.5 * b[2], 1.2 * severity.velocity_rms_mm_s)
    edges = (0.0, *b, top)
    for k, zone in enumerate("ABCD"):
        ax.barh(0, edges[k + 1] - edges[k], left=edges[k], height=0.6, color=_ZONE_COLOURS[zone], alpha=0.55,
                edgecolor="white", label=f"zone {zone}")
        ax.text(0.5 * (edges[k] + edges[k + 1]), 0.42, zone, ha="center", va="bottom", fontsize=9)
    v = severity.velocity_rms_mm_s
    ax.plot([v, v], [-0.4, 0.4], **{"color": "black", "lw": 2.0, **style})
    ax.annotate(f"{v:.3g} mm/s: zone {severity.zone}", (v, -0.4), xytext=(4, -2), textcoords="offset points",
                fontsize=9, va="top")
    lo, hi = severity.band_hz
    ax.set_xlim(0, top)
    ax.set_ylim(-0.8, 0.8)
    ax.set_yticks([])
    ax.set_xlabel(f"velocity r.m.s. {lo:g}–{hi:g} Hz (mm/s)")
    flag = " (⚑ unconfirmed)" if severity.unconfirmed else ""
    ax.set_title(f"Vibration severity, {plain(severity.machine_class)}{flag}", fontsize=10)
    return fig


def plot_comfort_metrics(metrics, *, ax=None, **style):
    """The weighted r.m.s. a_w of one or several axes (a ComfortMetrics, a sequence of them or a
    dict axis → ComfortMetrics) as vertical lines over the overlapping ISO 2631-1 Annex C comfort
    bands (one bar per reaction).  Returns the Figure."""
    from ..vehicle.standards import COMFORT_SCALE

    items = (list(metrics.items()) if isinstance(metrics, dict) else
             [(m.weighting, m) for m in (metrics if isinstance(metrics, (list, tuple)) else [metrics])])
    fig, ax = _axes(ax, (8, 3.6))
    values = [m.weighted_rms_acceleration for _, m in items]
    top = max(1.25 * max(hi for _, hi, _ in COMFORT_SCALE if np.isfinite(hi)), 1.2 * max(values, default=0.0))
    for k, (lo, hi, label) in enumerate(COMFORT_SCALE):
        ax.barh(k, (hi if np.isfinite(hi) else top) - lo, left=lo, height=0.6, color=f"C{k}", alpha=0.35)
    ax.set_yticks(range(len(COMFORT_SCALE)), [label for _, _, label in COMFORT_SCALE], fontsize=8)
    for j, (name, m) in enumerate(items):
        ax.plot([m.weighted_rms_acceleration] * 2, [-0.5, len(COMFORT_SCALE) - 0.5],
                **{"color": f"C{j}" if len(items) > 1 else "black", "lw": 1.8, **style},
                label=(f"{plain(name)}: " if isinstance(metrics, dict) else "")
                + f"a_w = {m.weighted_rms_acceleration:.3g} m/s² ({m.weighting})")
    ax.set_xlim(0, top)
    ax.set_xlabel("frequency-weighted r.m.s. acceleration a_w (m/s²)")
    ax.set_title("ISO 2631-1 Annex C comfort reactions (⚑ indicative)", fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(True, axis="x", alpha=0.3)
    return fig


def plot_road_class(estimate, *, ax=None, **style):
    """The ISO 8608 class bounds Gd(n) = Gd(n0)·(n/n0)^−2 (thin lines, class letters between),
    the fitted Gd(n0)·(n/n0)^−w over the fitted band and — when the estimate kept it — the
    measured displacement PSD, on log-log axes (m³ against cycles/m).  Returns the Figure."""
    from ..vehicle.standards import ISO8608_CLASSES, N0, N_MAX, N_MIN, WAVINESS

    fig, ax = _axes(ax, (7, 4.5))
    n = np.geomspace(N_MIN, N_MAX, 200)
    for key, (lower, centre, _upper) in ISO8608_CLASSES.items():
        if lower is not None:
            ax.loglog(n, lower * (n / N0) ** -WAVINESS, color="0.6", lw=0.6)
        ax.text(N_MAX * 0.8, centre * (N_MAX * 0.8 / N0) ** -WAVINESS, key, fontsize=8, color="0.4", va="center")
    measured = getattr(estimate, "spatial_frequency_cycles_m", None)
    if measured is not None:
        ax.loglog(estimate.spatial_frequency_cycles_m, estimate.psd_m3, color="C0", lw=0.8, label="measured PSD")
    lo, hi = estimate.band_cycles_m
    nb = np.geomspace(lo, hi, 50)
    ax.loglog(nb, estimate.reference_psd_m3 * (nb / N0) ** -estimate.waviness,
              **{"color": "C3", "lw": 1.8, **style},
              label=f"fit: class {estimate.road_class}, Gd(n0) = {estimate.reference_psd_m3:.3g} m³, w = {estimate.waviness:.3g}")
    ax.set_xlim(N_MIN, N_MAX)
    ax.set_xlabel("spatial frequency n (cycles/m)")
    ax.set_ylabel("displacement PSD Gd (m³)")
    ax.set_title("Road profile against the ISO 8608 classes", fontsize=10)
    ax.legend(fontsize=8, loc="lower left")
    ax.grid(True, which="both", alpha=0.3)
    return fig
