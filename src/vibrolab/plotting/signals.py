"""Plots of measured signals: spectra, PSD, spectrogram, features, FRF estimates, modal fits,
stabilisation diagrams.  matplotlib is imported inside the functions; each takes ``ax=`` and
returns the matplotlib Figure."""

from __future__ import annotations

import numpy as np


def _ax(ax, figsize=(8, 4.2)):
    if ax is None:
        from . import new_figure

        fig, axes = new_figure(figsize=figsize)  # pyplot-free: nothing leaks (plotting contract)
        return fig, axes[0, 0]
    return ax.figure, ax


def plot_spectrum(spec, ax=None, *, channel=None, n_peaks: int = 5, log: bool = True, fmax=None):
    """Amplitude spectrum (log magnitude), the largest peaks marked."""
    fig, ax = _ax(ax)
    rows = range(len(spec.channels)) if channel is None else [spec._index(channel)]
    f = spec.frequency_hz
    sel = slice(None) if fmax is None else f <= fmax
    for k in rows:
        ax.plot(f[sel], spec.amplitude[k][sel], lw=0.8, label=f"{spec.channels[k]}")
        for p in spec.peaks(n_peaks, channel=k):
            ax.plot(p.frequency_hz, p.amplitude, "v", color="C3", ms=5)
            ax.annotate(f"{p.frequency_hz:.5g} Hz", (p.frequency_hz, p.amplitude), textcoords="offset points",
                        xytext=(3, 4), fontsize=7)
    if log:
        ax.set_yscale("log")
    ax.set_xlabel("frequency (Hz)")
    unit = spec.units[rows[0] if isinstance(rows, list) else 0]
    ax.set_ylabel(f"{spec.scaling} amplitude ({unit})")
    ax.set_title(f"Amplitude spectrum — {spec.window} window, Δf = {spec.resolution_hz:.3g} Hz, "
                 f"{spec.n_averages} average(s)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_psd(p, ax=None, *, fmax=None, **style):
    """Welch PSD of every channel (log scale); ``style`` goes to the curves (e.g. ``lw=1.5``)."""
    fig, ax = _ax(ax)
    f = p.frequency_hz
    sel = slice(None) if fmax is None else f <= fmax
    for k, ch in enumerate(p.channels):
        ax.semilogy(f[sel], p.psd[k][sel], **{"lw": 0.8, "label": ch, **style})
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(f"PSD ({p.units[0]})")
    ax.set_title(f"Welch PSD — {p.window}, Δf = {p.resolution_hz:.3g} Hz, {p.n_averages} averages")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_spectrogram(sg, ax=None, *, fmax=None, db_range: float = 80.0):
    fig, ax = _ax(ax)
    level = 10 * np.log10(np.maximum(sg.psd, 1e-300))
    top = level.max()
    mesh = ax.pcolormesh(sg.time_s, sg.frequency_hz, level, shading="auto", vmin=top - db_range, vmax=top,
                         cmap="viridis")
    fig.colorbar(mesh, ax=ax, label=f"PSD (dB re 1 {sg.units})")
    if fmax is not None:
        ax.set_ylim(0, fmax)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("frequency (Hz)")
    ax.set_title(f"Spectrogram — {sg.channel}, {sg.n_per_segment}-sample {sg.window} segments")
    return fig


def plot_features(feat, ax=None, **style):
    """r.m.s., peak, crest factor and kurtosis of every channel as grouped bars (log scale);
    ``style`` goes to the bars."""
    fig, ax = _ax(ax, figsize=(8, 3.6))
    names = ("rms", "peak", "crest_factor", "kurtosis")
    x = np.arange(len(names))
    width = 0.8 / max(1, len(feat.channels))
    for i, ch in enumerate(feat.channels):
        vals = [getattr(feat, n)[i] for n in names]
        ax.bar(x + i * width, vals, width, **{"label": ch, **style})
    ax.set_xticks(x + 0.4 - width / 2)
    ax.set_xticklabels(names)
    ax.set_yscale("log")
    ax.set_title("Time-domain features")
    ax.legend(fontsize=8)
    ax.grid(True, axis="y", alpha=0.3)
    return fig


def _measured(obj):
    """(frequency_hz, H (n_out, n_f), coherence or None) from an FRFEstimate or (f, H)."""
    if obj is None:
        return None
    if hasattr(obj, "frf"):
        return obj.frequency_hz, obj.frf, obj.coherence
    f, H = obj
    return np.asarray(f), np.atleast_2d(H), None


def plot_frf(est, ax=None, *, model=None, output: int = 0, fmin=None, fmax=None):
    """|H| (log), phase and coherence of an FRF estimate; ``model`` (a ModalFit) overlaid.

    With ``ax`` given, only the magnitude is drawn there."""
    f, H, coh = _measured(est)
    from ..signal._input import band_mask

    sel = band_mask(f, fmin, fmax) & (f > 0)
    if ax is None:
        from . import new_figure

        fig, axes = new_figure(3, 1, figsize=(9, 7.5), sharex=True, gridspec_kw={"height_ratios": [3, 1.4, 1]})
        ax_m, ax_p, ax_c = axes[:, 0]
    else:
        fig, ax_m, ax_p, ax_c = ax.figure, ax, None, None
    label = getattr(est, "estimator", "measured")
    ax_m.semilogy(f[sel], np.abs(H[output][sel]), lw=0.9, color="C0", label=f"measured {label}")
    if ax_p is not None:
        ax_p.plot(f[sel], np.angle(H[output][sel]), lw=0.8, color="C0")
    if model is not None:
        fm = f[sel]
        lo, hi = model.frequency_range_hz
        inb = (fm >= lo) & (fm <= hi)
        Hm = model.synthesize(fm[inb])[min(output, model.residues.shape[0] - 1)]
        ax_m.semilogy(fm[inb], np.abs(Hm), lw=1.1, ls="--", color="C3",
                      label=f"identified model ({model.method}, {model.n_modes} modes)")
        if ax_p is not None:
            ax_p.plot(fm[inb], np.angle(Hm), lw=1.0, ls="--", color="C3")
        for fn, z in zip(model.natural_frequencies_hz, model.damping_ratios):
            ax_m.axvline(fn, color="C3", lw=0.5, alpha=0.5)
            k = int(np.argmin(np.abs(fm - fn)))
            ax_m.annotate(f"{fn:.5g} Hz\nζ={z:.2g}", (fn, np.abs(H[output][sel][k])), textcoords="offset points",
                          xytext=(3, 6), fontsize=7, color="C3")
    ax_m.set_ylabel(f"|H| ({est.units[output] if hasattr(est, 'units') else 'unknown'})")
    ax_m.grid(True, which="both", alpha=0.3)
    ax_m.legend(fontsize=8, loc="lower right")
    title = "FRF estimate"
    if hasattr(est, "n_averages"):
        title += f" — {est.estimator}, {est.n_averages} average(s), windows {est.force_window} / {est.response_window}"
    ax_m.set_title(title, fontsize=9)
    if ax_p is not None:
        ax_p.set_ylabel("phase (rad)")
        ax_p.set_ylim(-np.pi * 1.05, np.pi * 1.05)
        ax_p.grid(True, alpha=0.3)
        if coh is not None:
            ax_c.plot(f[sel], coh[output][sel], lw=0.8, color="C2")
        ax_c.set_ylim(0, 1.05)
        ax_c.set_ylabel("coherence")
        ax_c.set_xlabel("frequency (Hz)")
        ax_c.grid(True, alpha=0.3)
    else:
        ax_m.set_xlabel("frequency (Hz)")
    return fig


def plot_modal_fit(fit, ax=None, **kwargs):
    """The measured FRF that ``fit`` came from with the identified model overlaid."""
    if fit.measured is None:
        from ..exceptions import SignalError

        raise SignalError("this ModalFit carries no measured FRF to plot against")
    lo, hi = fit.frequency_range_hz
    kwargs.setdefault("fmin", lo)
    kwargs.setdefault("fmax", hi)
    return plot_frf(fit.measured, ax=ax, model=fit, **kwargs)


def plot_stabilisation(sd, ax=None, *, measured=None, output: int = 0):
    """Stabilisation diagram: poles per model order (● stable, · not), FRF magnitude behind."""
    fig, ax = _ax(ax, figsize=(9, 5))
    for o, f, s in zip(sd.orders, sd.frequencies_hz, sd.stable):
        ax.plot(f[~s], np.full((~s).sum(), o), ".", color="0.6", ms=3)
        ax.plot(f[s], np.full(s.sum(), o), "o", color="C3", ms=3.5, mfc="none")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("model order")
    ax.set_title("Stabilisation diagram (○ stable in frequency and damping, · other poles)")
    if measured is not None:
        f, H, _ = _measured(measured)
        ax2 = ax.twinx()
        lo = min(float(np.min(x)) for x in sd.frequencies_hz if x.size) if any(x.size for x in sd.frequencies_hz) else f[1]
        hi = max(float(np.max(x)) for x in sd.frequencies_hz if x.size) if any(x.size for x in sd.frequencies_hz) else f[-1]
        sel = (f >= lo * 0.95) & (f <= hi * 1.05) & (f > 0)
        ax2.semilogy(f[sel], np.abs(H[output][sel]), color="C0", lw=0.7, alpha=0.7)
        ax2.set_ylabel("|H|")
    ax.grid(True, alpha=0.3)
    return fig
