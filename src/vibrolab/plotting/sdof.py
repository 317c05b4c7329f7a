"""Plots for the SDOF system and damping identification.

matplotlib is imported inside the functions only.  Every function takes ``ax=`` (an Axes to draw
on; a new Figure is made when None) and returns the Figure (the plotting contract,
:mod:`vibrolab.plotting`).  Curves come from the library (:mod:`vibrolab.sdof`); nothing here
computes physics beyond sampling those functions.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from .save import save_figure  # noqa: F401  (the one PNG writer; kept importable from here)

CURVES = {
    "magnification": ("magnification_factor", "magnification factor X k / F0"),
    "transmissibility": ("transmissibility", "transmissibility TR"),
    "unbalance": ("normalized_unbalance_amplitude", "M X / (m e)"),
}


def _new_axes(ax, figsize=(7.0, 4.0)):
    if ax is not None:
        return ax
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=110, layout="constrained")
    return fig.subplots()


def plot_sdof_response(response, *, ax=None, label="x(t)"):
    """Displacement of a single-dof :class:`~vibrolab.sdof_response.TimeResponse` against time,
    with the decay envelope or the steady-state amplitude.  Returns the Figure."""
    ax = _new_axes(ax)
    t = response.time
    ax.plot(t, response.displacement * 1e3, color="C0", lw=1.4, label=label)
    if response.envelope is not None:
        ax.plot(t, response.envelope * 1e3, color="C3", lw=1.0, ls="--", label="envelope ±X0 e^(−ζωn t)")
        ax.plot(t, -response.envelope * 1e3, color="C3", lw=1.0, ls="--")
    if response.steady_state_amplitude is not None and math.isfinite(response.steady_state_amplitude):
        amp = response.steady_state_amplitude * 1e3
        ax.axhline(amp, color="C2", lw=1.0, ls=":", label="steady-state amplitude ±X")
        ax.axhline(-amp, color="C2", lw=1.0, ls=":")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("displacement (mm)")
    ax.set_title("complete response" if response.kind == "harmonic" else "free response")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    return ax.figure


def _steady_time(angular_frequency: float, periods: float, n: int = 400) -> np.ndarray:
    """``periods`` periods of Ω (1 s when Ω = 0, the static case)."""
    span = periods * 2.0 * math.pi / angular_frequency if angular_frequency > 0 else 1.0
    return np.linspace(0.0, span, n)


def _steady_waves(ax, t, waves, title, **style):
    """Draw (label, amplitude m, angular frequency, phase lag) waves A sin(Ωt − φ) in mm."""
    for label, amplitude, w, lag in waves:
        ax.plot(t, 1e3 * amplitude * np.sin(w * t - lag), label=label, **style)
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("displacement (mm)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    return ax.figure


def plot_unbalance_response(result, *, ax=None, periods: float = 2.0, **style):
    """Steady-state displacement x = X sin(Ωt − φ) of a rotating-unbalance response
    (:class:`~vibrolab.sdof.UnbalanceResponse`, Rao §3.7) over ``periods`` periods.  Returns the Figure."""
    ax = _new_axes(ax)
    w = result.speed
    return _steady_waves(ax, _steady_time(w, periods), [("x(t)", result.amplitude, w, result.phase)],
                         f"unbalance response at {w / (2 * math.pi):.4g} Hz", **style)


def plot_base_motion_response(result, *, ax=None, periods: float = 2.0, **style):
    """Base y = Y sin Ωt, absolute x = X sin(Ωt − φx) and relative z = Z sin(Ωt − φz) of a
    base-motion response (:class:`~vibrolab.sdof.BaseMotionResponse`, Rao §3.6) over
    ``periods`` periods.  Returns the Figure."""
    ax = _new_axes(ax)
    w = result.frequency
    waves = [("base y(t)", result.base_amplitude, w, 0.0),
             ("absolute x(t)", result.absolute_amplitude, w, result.absolute_phase),
             ("relative z(t)", result.relative_amplitude, w, result.relative_phase)]
    return _steady_waves(ax, _steady_time(w, periods), waves, f"base motion at {w / (2 * math.pi):.4g} Hz",
                         **style)


def plot_time_response(response, ax=None, *, label="x(t)"):
    """Deprecated name (it clashed with :func:`vibrolab.plotting.time.plot_time_response`):
    use :func:`plot_sdof_response`.  Returns the Axes, as it always did."""
    warnings.warn("vibrolab.plotting.sdof.plot_time_response is deprecated; use plot_sdof_response "
                  "(returns the Figure)", DeprecationWarning, stacklevel=2)
    ax = _new_axes(ax)
    plot_sdof_response(response, ax=ax, label=label)
    return ax


def plot_frequency_curve(kind, damping_ratio, operating_ratio=None, ax=None, *, r_max=None, reference=(0.05, 0.1, 0.2, 0.5, 1.0)):
    """MF / TR / unbalance curve against r = Ω/ωn for ``damping_ratio``, operating point marked.

    Light grey curves show the ``reference`` damping ratios for comparison.
    """
    from .. import sdof_ratios as _sdof

    func_name, ylabel = CURVES[kind]
    func = getattr(_sdof, func_name)
    ax = _new_axes(ax)
    top = max(3.0, 1.3 * operating_ratio) if (r_max is None and operating_ratio is not None) else (r_max or 3.0)
    r = np.linspace(0.0, top, 1201)
    r = np.union1d(r, [1.0, math.sqrt(max(0.0, 1 - 2 * damping_ratio**2))])
    for zr in reference:
        if abs(zr - damping_ratio) > 1e-9:
            ax.plot(r, func(r, zr), color="0.8", lw=0.8)
            y = float(func(1.0, zr))  # label each reference curve at r = 1, where they separate
            ax.annotate(f"ζ={zr:g}", (1.0, y), xytext=(3, 0), textcoords="offset points", fontsize=7, color="0.5",
                        ha="left", va="center")
    with np.errstate(divide="ignore"):
        y = np.asarray(func(r, damping_ratio), dtype=float)
    finite = y[np.isfinite(y)]
    ymax = max(1.5, min(float(finite.max()) * 1.15 if finite.size else 10.0, 50.0))
    ax.plot(r, np.clip(y, 0, ymax * 2), color="C0", lw=1.8, label=f"ζ = {damping_ratio:.4g}")
    if operating_ratio is not None:
        yo = float(func(operating_ratio, damping_ratio))
        ax.plot([operating_ratio], [min(yo, ymax)], "o", color="C3", ms=7, zorder=5,
                label=f"operating point r = {operating_ratio:.4g}, {yo:.4g}")
        ax.axvline(operating_ratio, color="C3", lw=0.7, ls=":")
    if kind == "transmissibility":
        ax.axvline(math.sqrt(2.0), color="0.5", lw=0.8, ls="--")
        ax.annotate("r = √2 (TR = 1)", (math.sqrt(2.0), ymax * 0.9), fontsize=7, color="0.4", ha="left")
        ax.axhline(1.0, color="0.6", lw=0.6)
    ax.set_ylim(0, ymax)
    ax.set_xlim(0, top)
    ax.set_xlabel("frequency ratio r = Ω / ωn")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    return ax.figure


def sdof_figure(response=None, curve=None):
    """A Figure with the time response on top and/or the frequency curve below.

    ``curve`` is ``(kind, damping_ratio, operating_ratio)`` or None.
    """
    from matplotlib.figure import Figure

    panels = [p for p in (response, curve) if p is not None]
    fig = Figure(figsize=(7.5, 3.6 * max(1, len(panels))), dpi=110, layout="constrained")
    axes = fig.subplots(max(1, len(panels)), 1, squeeze=False)[:, 0]
    i = 0
    if response is not None:
        plot_sdof_response(response, ax=axes[i])
        i += 1
    if curve is not None:
        kind, z, r = curve
        plot_frequency_curve(kind, z, r, ax=axes[i])
    return fig


def plot_decay_fit(result, time=None, displacement=None, ax=None):
    """A measured decay with the extrema used and the fitted envelope b ± C e^(−σt).
    Returns the Figure."""
    ax = _new_axes(ax)
    if time is not None and displacement is not None:
        ax.plot(time, displacement, color="0.4", lw=0.8, label="record")
        tt = np.asarray(time, dtype=float)
    else:
        tt = np.linspace(result.peak_times.min(), result.peak_times.max(), 400)
    up, lo = result.envelope(tt)
    ax.plot(tt, up, color="C3", ls="--", lw=1.0, label=f"fit: ζ = {result.damping_ratio:.4g}")
    ax.plot(tt, lo, color="C3", ls="--", lw=1.0)
    ax.plot(result.peak_times, result.peak_values, "o", color="C0", ms=4, label=f"{result.n_extrema} extrema used")
    ax.axhline(result.offset, color="0.6", lw=0.6)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("displacement")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    return ax.figure


def plot_half_power(result, frequency_hz=None, amplitude=None, ax=None):
    """An amplitude curve with the peak, the half-power level and the two half-power points.
    Returns the Figure."""
    ax = _new_axes(ax)
    if frequency_hz is not None and amplitude is not None:
        ax.plot(frequency_hz, amplitude, color="C0", lw=1.2, label="amplitude")
    level = result.peak_amplitude / math.sqrt(2.0)
    ax.axhline(level, color="0.5", ls=":", lw=0.8, label="peak / √2")
    ax.plot([result.lower_frequency_hz, result.upper_frequency_hz], [level, level], "o", color="C3",
            label=f"f1, f2: ζ = {result.damping_ratio:.4g}")
    ax.plot([result.peak_frequency_hz], [result.peak_amplitude], "^", color="C2", label="peak")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("amplitude")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    return ax.figure
