"""Plots of continuous systems: mode shapes, Timoshenko vs Euler–Bernoulli, plates, forced
response, FE convergence (matplotlib imported inside; every function takes ``ax=`` and
returns the Figure)."""

from __future__ import annotations

import numpy as np


def _axes(ax, figsize=(7, 4)):
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    return ax.figure, ax


def plot_continuous_modes(result, *, ax=None, max_modes: int = 6, **style):
    """The first ``max_modes`` mode shapes along the length (largest value 1)."""
    fig, ax = _axes(ax)
    n = min(max_modes, result.n_modes)
    x = np.linspace(0.0, result.length, max(201, int(12 * result.roots[:n].max()) if n else 201))
    shapes = result.shape(x, np.arange(n)) if n else np.zeros((len(x), 0))
    for j in range(n):
        ax.plot(x, shapes[:, j], label=f"mode {j + 1}: {result.natural_frequencies_hz[j]:.4g} Hz", **style)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("position x [m]")
    ax.set_ylabel("mode shape (max 1)")
    ax.set_title(f"{result.kind} {result.boundary}")
    ax.legend(fontsize=8, loc="best")
    return fig


def plot_timoshenko_comparison(result, *, ax=None, **style):
    """Frequency ratio Timoshenko / Euler–Bernoulli against slenderness L/r."""
    fig, ax = _axes(ax)
    for j in range(result.ratios.shape[1]):
        ax.semilogx(result.slenderness, result.ratios[:, j], marker="o", ms=3, label=f"mode {j + 1}", **style)
    ax.axhline(0.95, color="0.5", ls=":", lw=0.8)
    ax.set_xlabel("slenderness L/r")
    ax.set_ylabel("ω Timoshenko / ω Euler–Bernoulli")
    ax.set_title(f"Timoshenko vs Euler–Bernoulli, {result.boundary}")
    ax.legend(fontsize=8)
    return fig


def plot_plate_modes(result, *, ax=None, max_modes: int = 6, **style):
    """Nodal patterns of the first plate modes (contour of sin(mπx/a) sin(nπy/b))."""
    import matplotlib.pyplot as plt

    n = min(max_modes, len(result.natural_frequencies))
    if ax is None:
        fig, axes = plt.subplots(2, (n + 1) // 2, figsize=(2.6 * ((n + 1) // 2), 4.6), squeeze=False)
        axes = axes.ravel()
    else:
        fig, axes = ax.figure, [ax] * n
    x = np.linspace(0, result.width, 60)
    y = np.linspace(0, result.height, 60)
    for j in range(n):
        m, k = result.mode_indices[j]
        z = np.outer(np.sin(k * np.pi * y / result.height), np.sin(m * np.pi * x / result.width))
        axes[j].contourf(x, y, z, levels=15, cmap=style.get("cmap", "RdBu_r"))
        axes[j].set_title(f"({m},{k}) {result.natural_frequencies_hz[j]:.4g} Hz", fontsize=8)
        axes[j].set_aspect("equal")
        axes[j].set_xticks([]), axes[j].set_yticks([])
    return fig


def plot_beam_response(result, *, ax=None, **style):
    """Amplitude (harmonic) or time history (moving load) of a forced beam response."""
    fig, ax = _axes(ax)
    ax.plot(result.abscissa, result.values * 1e3, **style)
    ax.set_xlabel(result.abscissa_label)
    ax.set_ylabel(f"{result.quantity} [mm]")
    ax.set_title(result.title)
    ax.grid(True, alpha=0.3)
    return fig


def plot_convergence(result, *, ax=None, **style):
    """Log-log relative frequency error against element size, with the fitted slopes."""
    fig, ax = _axes(ax)
    for label, errors in result.errors.items():
        slope = result.rates[label]
        ax.loglog(result.element_sizes, errors, marker="o", label=f"{label} (slope {slope:.2f})", **style)
    from matplotlib.ticker import NullFormatter

    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("element length h / L")
    ax.set_ylabel("relative frequency error")
    ax.set_title(result.title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def frame_geometry(system):
    """(node positions {name: (x, y)}, element chains [(beam, [node names])]) of a beam model
    built by :class:`vibrolab.model.frame.Frame` (from ``system.metadata["frame"]``)."""
    frame = system.metadata.get("frame") if isinstance(system.metadata, dict) else None
    if not frame:
        raise ValueError("not a beam model (no metadata['frame'])")
    pos = {k: np.asarray(v, float)[:2] for k, v in frame["nodes"].items()}
    chains = []
    for b in frame["beams"]:
        p0, p1, n = pos[b["start"]], pos[b["end"]], b["n_elements"]
        names = [b["start"]] + [f"{b['name']}.{i}" for i in range(1, n)] + [b["end"]]
        for i, name in enumerate(names[1:-1], start=1):
            pos[name] = p0 + (p1 - p0) * i / n
        chains.append((b["name"], names))
    return pos, chains


def _node_motion(system, shape, name):
    index = {d: i for i, d in enumerate(system.dofs)}
    return np.array([shape[index[f"{name}.{d}"]] if f"{name}.{d}" in index else 0.0 for d in ("ux", "uy")])


def plot_frame_modes(result, *, system, ax=None, max_modes: int = 4, scale: float = 0.12, **style):
    """Mode shapes of a beam model drawn on its geometry: the undeformed frame in grey and each
    mode's deflected shape (largest node motion ``scale`` × the frame size).  Without ``ax`` a
    pyplot-free Figure, one panel per mode."""
    from matplotlib.figure import Figure

    pos, chains = frame_geometry(system)
    n = min(max_modes, result.n_modes)
    if ax is None:
        fig = Figure(figsize=(min(3.2 * n, 14), 3.2))
        axes = fig.subplots(1, n, squeeze=False).ravel()
    else:
        fig, axes = ax.figure, [ax] * n
    pts = np.array(list(pos.values()))
    size = max(np.ptp(pts[:, 0]), np.ptp(pts[:, 1]), 1e-9)
    shapes = np.real(np.asarray(result.mode_shapes))
    for j in range(n):
        moves = {k: _node_motion(system, shapes[:, j], k) for k in pos}
        peak = max(np.abs(np.array(list(moves.values()))).max(), 1e-300)
        for _, names in chains:
            xy = np.array([pos[k] for k in names])
            axes[j].plot(xy[:, 0], xy[:, 1], color="0.75", lw=2)
            d = np.array([pos[k] + scale * size * moves[k] / peak for k in names])
            axes[j].plot(d[:, 0], d[:, 1], color=style.get("color", "C0"), lw=1.6)
        axes[j].set_title(f"mode {j + 1}: {result.natural_frequencies_hz[j]:.4g} Hz", fontsize=9)
        axes[j].set_aspect("equal")
        axes[j].axis("off")
    return fig
