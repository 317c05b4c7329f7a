"""Plots for the harvester, conveyor and shaking-table commands.

Each takes ``ax=`` — None (a new Figure), one Axes (the first panel only) or a sequence of Axes
(one per panel) — and returns the Figure (the plotting contract, :mod:`vibrolab.plotting`).
"""

from __future__ import annotations

import math

import numpy as np


def _panels(ax, n, nrows, ncols, figsize):
    """(Figure, list of n Axes or None for panels not drawn)."""
    if ax is None:
        from . import new_figure

        fig, axes = new_figure(nrows, ncols, figsize=figsize)
        return fig, list(axes.ravel())
    if hasattr(ax, "plot"):
        return ax.figure, [ax] + [None] * (n - 1)
    axes = list(ax)
    return axes[0].figure, axes + [None] * (n - len(axes))


def _label_log_panel(ax, xlabel, ylabel, *, fontsize=None):
    """Axis labels, legend and the log-axis grid of one panel."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=fontsize)
    ax.grid(True, which="both", alpha=0.3)


def plot_harvester(h, frequency, load, base_acceleration=1.0, *, ax=None):
    """Power against load resistance at ``frequency`` (rad/s), and against frequency at ``load``."""
    fig, (a1, a2) = _panels(ax, 2, 1, 2, (10, 3.8))
    R_opt = float(h.optimal_load(frequency))
    R = np.geomspace(R_opt / 1e3, R_opt * 1e3, 400)
    a1.loglog(R, h.power(frequency, R, base_acceleration) * 1e3)
    a1.axvline(R_opt, color="C3", ls="--", lw=1, label=f"R_opt = {R_opt:.3g} Ω")
    a1.set_title(f"at {frequency / (2 * math.pi):.3g} Hz")
    _label_log_panel(a1, "load resistance (Ω)", "power (mW)")
    if a2 is None:
        return fig
    w = np.linspace(0.5, 1.5, 600) * h.short_circuit_frequency
    for Rk, lab in ((load, f"R = {load:.3g} Ω"), (load / 100, "R/100 (near short circuit)"), (load * 100, "100 R (near open circuit)")):
        a2.semilogy(w / (2 * math.pi), h.power(w, Rk, base_acceleration) * 1e3, label=lab)
    for wr, lab, ha in ((h.short_circuit_frequency, "f_sc ", "right"), (h.open_circuit_frequency, " f_oc", "left")):
        a2.axvline(wr / (2 * math.pi), color="0.5", ls=":", lw=1)
        a2.text(wr / (2 * math.pi), a2.get_ylim()[1], lab, ha=ha, va="bottom", fontsize=8)
    _label_log_panel(a2, "frequency (Hz)", "power (mW)", fontsize=8)
    return fig


def plot_conveyor(c, *, ax=None):
    """Trough amplitude and floor force against operating ratio, the operating point marked."""
    from ..applications.conveyor import floor_force_curve
    from ..sdof import magnification_factor

    r = np.linspace(0.2, 4.0, 500)
    fig, (a1, a2) = _panels(ax, 2, 1, 2, (10, 3.8))
    X = c.force_amplitude / (c.mass * (c.speed / r) ** 2) * magnification_factor(r, c.damping_ratio)
    a1.semilogy(r, X * 1e3)
    a1.plot([c.frequency_ratio], [c.amplitude * 1e3], "o", color="C3", label="operating point")
    _label_log_panel(a1, "operating ratio Ω/ω_n (same exciter speed)", "trough amplitude (mm)")
    if a2 is None:
        return fig
    a2.semilogy(r, floor_force_curve(c, r))
    a2.axhline(c.force_amplitude, color="0.5", ls="--", lw=1, label="exciter force F0")
    a2.axvline(math.sqrt(2), color="0.5", ls=":", lw=1, label="r = √2")
    a2.plot([c.frequency_ratio], [c.floor_force_amplitude], "o", color="C3")
    _label_log_panel(a2, "operating ratio Ω/ω_n", "floor force amplitude (N)", fontsize=8)
    return fig


def plot_response_spectrum(spectrum, *, ax=None, **style):
    """Absolute-acceleration response spectrum S_a(T), one curve per damping ratio, with the PGA;
    ``style`` goes to the curves."""
    fig, (ax,) = _panels(ax, 1, 1, 1, (7, 4))
    for i, z in enumerate(spectrum.damping_ratios):
        ax.plot(spectrum.periods_s, spectrum.spectral_acceleration_m_s2[i], **{"label": f"ζ = {z:.0%}", **style})
    ax.axhline(spectrum.peak_ground_acceleration_m_s2, color="0.5", ls="--", lw=0.8, label="PGA")
    ax.set_xlabel("period T (s)")
    ax.set_ylabel("S_a (m/s²)")
    ax.set_title("Absolute-acceleration response spectrum")
    ax.grid(alpha=0.3)
    ax.legend()
    return fig


def plot_specimen_response(response, *, ax=None, **style):
    """Displacement of each specimen dof relative to the table (mm) against time; ``style`` goes
    to the curves."""
    from .text import plain

    fig, (ax,) = _panels(ax, 1, 1, 1, (8, 3.2))
    for i, d in enumerate(response.dofs):
        ax.plot(response.time, np.asarray(response.relative_displacement)[i] * 1e3, **{"lw": 0.8, "label": plain(d), **style})
    ax.set_xlabel("time (s)")
    ax.set_ylabel("displacement relative to the table (mm)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def plot_shaking_table(a, fs, spectrum, response=None, system=None, *, ax=None):
    """Table acceleration, its response spectrum and (with ``response``) the specimen's motion
    relative to the table."""
    from .text import plain

    n = 3 if response is not None else 2
    fig, axes = _panels(ax, n, n, 1, (8, 2.8 * n))
    t = np.arange(len(a)) / fs
    axes[0].plot(t, a, lw=0.7)
    axes[0].set_xlabel("time (s)")
    axes[0].set_ylabel("table acceleration (m/s²)")
    if axes[1] is not None:
        plot_response_spectrum(spectrum, ax=axes[1])
    if response is not None and axes[2] is not None:
        for i, d in enumerate(system.dofs):
            axes[2].plot(t, np.asarray(response.relative_displacement)[i] * 1e3, lw=0.8, label=plain(d))
        axes[2].set_xlabel("time (s)")
        axes[2].set_ylabel("displacement relative to the table (mm)")
        axes[2].legend(fontsize=8)
    return fig
