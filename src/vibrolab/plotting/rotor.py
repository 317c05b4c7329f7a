"""Rotor plots: Campbell diagram, unbalance response (Bode and polar), mode shape, critical map.

Every function takes the result, ``ax=None`` and style keywords and returns the Figure.
"""

from __future__ import annotations

import numpy as np

TWO_PI = 2 * np.pi
_WHIRL_COLOURS = {"forward": "#1f6feb", "backward": "#cf222e", "mixed": "#6e7781", "": "#6e7781"}


def _axes(ax, figsize=(7.5, 4.8)):
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    return ax.figure, ax


def _shade_operating(ax, operating):
    """The operating range (minimum, maximum continuous speed, rad/s) as a grey band."""
    if operating is not None:
        ax.axvspan(operating[0] * 60 / TWO_PI, operating[1] * 60 / TWO_PI, color="#8c959f", alpha=0.18, lw=0,
                   label="operating range")


def plot_campbell(diagram, *, ax=None, operating=None, **style):
    """Whirl frequencies (Hz) against speed (rpm), coloured by whirl, with the order lines and
    the critical speeds marked; ``operating`` (min, max rad/s) shades the operating range."""
    fig, ax = _axes(ax)
    _shade_operating(ax, operating)
    rpm = diagram.speeds_rpm
    f = diagram.damped_natural_frequencies_hz
    for j in range(f.shape[1]):  # each branch in runs of one whirl label, one line per run
        labels = [w[j] for w in diagram.whirl]
        start = 0
        for i in range(1, len(rpm) + 1):
            if i == len(rpm) or labels[i] != labels[start]:
                stop = min(i + 1, len(rpm))  # the run ends on the next run's first point: no gap
                ax.plot(rpm[start:stop], f[start:stop, j], color=_WHIRL_COLOURS.get(labels[start], "#6e7781"), lw=1.6,
                        **style)
                start = i
    top = np.nanmax(f) if np.isfinite(f).any() else 1.0
    for k in diagram.orders:
        ax.plot(rpm, k * diagram.speeds / TWO_PI, "k--", lw=0.9)
        end = min(rpm[-1], 60 * top / k)  # label the line where it leaves the axes
        ax.annotate(f"{k:g}×", (end, k * end / 60), fontsize=8, ha="right", va="bottom")
    for c in diagram.critical_speeds:
        ax.plot(c.speed * 60 / TWO_PI, c.order * c.speed / TWO_PI, "o", mfc="none", mec="k", ms=7)
    from matplotlib.lines import Line2D

    from matplotlib.patches import Patch

    handles = [Line2D([], [], color=_WHIRL_COLOURS[w]) for w in ("forward", "backward", "mixed")] + \
        [Line2D([], [], ls="", marker="o", mfc="none", mec="k")]
    labels = ["forward whirl", "backward whirl", "mixed", "critical speed"]
    if operating is not None:
        handles.append(Patch(color="#8c959f", alpha=0.35))
        labels.append("operating range")
    ax.legend(handles, labels, fontsize=8, loc="upper left")
    ax.set(xlabel="speed [rpm]", ylabel="whirl frequency [Hz]", ylim=(0, 1.05 * top),
           title=f"Campbell diagram — {diagram.rotor_name}")
    ax.grid(alpha=0.3)
    return fig


def plot_unbalance_response(response, *, ax=None, kind: str = "bode", operating=None, **style):
    """Bode (major-axis amplitude and x/y phase against speed) or polar (x phasor) plot;
    ``operating`` (min, max rad/s) shades the operating range on the Bode plot."""
    import matplotlib.pyplot as plt

    rpm = response.speeds * 60 / TWO_PI
    if kind == "polar":
        fig, ax = _axes(ax, (5.5, 5.5))
        ax.plot(response.x.real, response.x.imag, **style)
        ax.plot(0, 0, "k+")
        ax.set(aspect="equal", xlabel="Re x [m]", ylabel="Im x [m]", title=f"polar plot at node {response.probe}")
        ax.grid(alpha=0.3)
        return fig
    if ax is None:
        fig, (ax, ax2) = plt.subplots(2, 1, figsize=(7.5, 6), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    else:
        fig, ax2 = ax.figure, None
    _shade_operating(ax, operating)
    ax.semilogy(rpm, response.major_axis, label="major axis", **style)
    ax.semilogy(rpm, np.abs(response.x), lw=0.8, alpha=0.7, label="x")
    ax.semilogy(rpm, np.abs(response.y), lw=0.8, alpha=0.7, label="y")
    for p in response.peaks:
        label = f"{p.speed * 60 / TWO_PI:.0f} rpm" + ("" if p.amplification_factor is None else f", AF {p.amplification_factor:.3g}")
        ax.annotate(label, (p.speed * 60 / TWO_PI, p.amplitude), fontsize=8, ha="center", va="bottom")
    ax.set(ylabel="amplitude [m]", title=f"unbalance response at node {response.probe}")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    if ax2 is not None:
        ax2.plot(rpm, np.degrees(np.angle(response.x)), label="x")
        ax2.plot(rpm, np.degrees(np.angle(response.y)), label="y")
        _shade_operating(ax2, operating)
        ax2.set(xlabel="speed [rpm]", ylabel="phase [deg]", yticks=[-180, -90, 0, 90, 180])
        ax2.grid(alpha=0.3)
    else:
        ax.set(xlabel="speed [rpm]")
    return fig


def plot_rotor_mode(modes, *, ax=None, mode: int = 0, **style):
    """The x and y components of one complex mode along the rotor, with its frequency and whirl."""
    fig, ax = _axes(ax)
    shape = modes.mode_shapes[:, mode]
    n_nodes = shape.size // 4
    z = np.arange(n_nodes)
    ax.plot(z, shape[0::4].real, "o-", label="x (real part)", **style)
    ax.plot(z, shape[1::4].real, "s--", label="y (real part)")
    ax.plot(z, np.abs(shape[0::4] + 1j * shape[1::4]) / 2 + np.abs(shape[0::4] - 1j * shape[1::4]) / 2, ":",
            color="k", label="orbit major axis")
    ax.set(xlabel="node", ylabel="shape (largest entry 1)",
           title=f"mode {mode + 1}: {modes.damped_natural_frequencies_hz[mode]:.4g} Hz, {modes.whirl[mode]} whirl, "
                 f"log dec {modes.logarithmic_decrements[mode]:.3g}")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def plot_critical_speed_map(cmap, *, ax=None, **style):
    """Undamped critical speeds against bearing stiffness, log-log."""
    fig, ax = _axes(ax)
    for j in range(cmap.critical_speeds.shape[1]):
        ax.loglog(cmap.bearing_stiffness, cmap.critical_speeds[:, j] * 60 / TWO_PI, label=f"critical {j + 1}", **style)
    ax.set(xlabel="bearing stiffness [N/m]", ylabel="critical speed [rpm]", title="undamped critical speed map")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    return fig


def _disk_radius(disk, shaft_radius):
    """A drawing radius for a disk given by its inertia: √(2 I_p/m) (a thin uniform disk)."""
    if disk.mass > 0 and disk.polar_inertia > 0:
        return max(np.sqrt(2 * disk.polar_inertia / disk.mass), 1.5 * shaft_radius)
    return 3 * shaft_radius


def plot_rotor_layout(rotor, *, ax=None, **style):
    """The rotor along its axis, to scale: shaft elements (outer and inner diameter), disks,
    bearings (spring and damper to ground or to a pedestal mass) and node numbers."""
    from matplotlib.patches import Rectangle

    z = rotor.nodes_z
    length = float(z[-1]) or 1.0
    fig, ax = _axes(ax, (8.5, 3.6))
    starts = rotor.element_starts
    r_max = max(e.outer_diameter for e in rotor.shaft) / 2
    for start, e in zip(starts, rotor.shaft):
        z0, ro, ri = z[start], e.outer_diameter / 2, e.inner_diameter / 2
        ax.add_patch(Rectangle((z0, -ro), e.length, 2 * ro, fc="#c9d1d9", ec="#57606a", lw=0.8, **style))
        if ri > 0:
            ax.add_patch(Rectangle((z0, -ri), e.length, 2 * ri, fc="white", ec="#8c959f", lw=0.5, ls="--"))
    top = r_max
    for d in rotor.disks:
        rd = _disk_radius(d, r_max)
        w = max(0.012 * length, 0.4 * rd * 0.15)
        ax.add_patch(Rectangle((z[d.node] - w / 2, -rd), w, 2 * rd, fc="#1f6feb", ec="#0d419d", lw=0.8, alpha=0.85))
        if d.name:
            ax.annotate(d.name, (z[d.node], rd), xytext=(0, 3), textcoords="offset points", ha="center", va="bottom",
                        fontsize=7, rotation=30)
        top = max(top, rd)
    ground = -1.35 * top
    for j, b in enumerate(rotor.bearings):
        zb = z[b.node]
        ped = getattr(b, "pedestal", None)
        foot = ground if ped is None else 0.5 * (ground - r_max)
        _spring(ax, zb - 0.012 * length, -r_max, foot, 0.008 * length)
        _damper(ax, zb + 0.012 * length, -r_max, foot, 0.008 * length)
        if ped is not None:
            h = 0.16 * (r_max - ground)
            ax.add_patch(Rectangle((zb - 0.03 * length, foot - h), 0.06 * length, h, fc="#d4a72c", ec="#7d4e00", lw=0.8))
            _spring(ax, zb - 0.012 * length, foot - h, ground, 0.008 * length)
            _damper(ax, zb + 0.012 * length, foot - h, ground, 0.008 * length)
        ax.plot([zb - 0.035 * length, zb + 0.035 * length], [ground, ground], color="k", lw=1.2)
        for k in range(5):
            x0 = zb - 0.035 * length + k * 0.0175 * length
            ax.plot([x0, x0 - 0.012 * length], [ground, ground - 0.06 * top], color="k", lw=0.6)
        ax.annotate(b.name or f"bearing at node {b.node}", (zb, ground - (0.08 + 0.14 * (j % 2)) * top), ha="center",
                    va="top", fontsize=7)
    for i, zi in enumerate(z):
        ax.annotate(str(i), (zi, r_max), xytext=(0, 2), textcoords="offset points", ha="center", va="bottom",
                    fontsize=6, color="#57606a")
    ax.plot([-0.03 * length, 1.03 * length], [0, 0], color="#57606a", lw=0.6, ls="-.")
    ax.set(xlim=(-0.05 * length, 1.05 * length), ylim=(ground - 0.45 * top, 1.45 * top), aspect="equal",
           xlabel="axial position z [m]", title=f"{rotor.name}: {len(rotor.shaft)} shaft elements, "
                                                 f"{len(rotor.disks)} disks, {len(rotor.bearings)} bearings/seals")
    ax.set_yticks([])
    for side in ("left", "right", "top"):
        ax.spines[side].set_visible(False)
    return fig


def _spring(ax, x, y_top, y_bottom, half_width):
    """A zig-zag spring from y_top down to y_bottom at x."""
    n = 8
    ys = np.linspace(y_top, y_bottom, n + 3)
    xs = np.r_[x, x + half_width * np.tile([1, -1], n // 2 + 1)[:n + 1], x]
    ax.plot(xs, ys, color="#1f6feb", lw=0.8)


def _damper(ax, x, y_top, y_bottom, half_width):
    """A dashpot from y_top down to y_bottom at x."""
    mid = 0.5 * (y_top + y_bottom)
    h = 0.18 * (y_top - y_bottom)
    ax.plot([x, x], [y_top, mid + 0.3 * h], color="#bc4c00", lw=0.8)
    ax.plot([x - half_width, x - half_width, x + half_width, x + half_width], [mid + h, mid - h, mid - h, mid + h],
            color="#bc4c00", lw=0.8)
    ax.plot([x - 0.7 * half_width, x + 0.7 * half_width], [mid + 0.3 * h, mid + 0.3 * h], color="#bc4c00", lw=1.2)
    ax.plot([x, x], [mid - h, y_bottom], color="#bc4c00", lw=0.8)
