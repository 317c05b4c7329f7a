"""Opt-in bearing-evidence methods beside the envelope path: MED and the cyclic spectral coherence.

* **Minimum-entropy deconvolution (MED)** — Wiggins, *Geoexploration* 16 (1978) 21–35; applied to
  bearings by Endo & Randall, MSSP 21 (2007) 906–919, and Sawalhi, Randall & Endo, MSSP 21 (2007)
  2616–2633.  An FIR filter f (length L) is sought that maximises the kurtosis of its output
  y = f ∗ x, O(f) = Σy⁴ / (Σy²)².  Setting ∂O/∂f = 0 gives (Endo & Randall 2007, eq. 4–6)

      A f = (Σy² / Σy⁴) · b,    A_lp = Σₙ x[n−l] x[n−p] (Toeplitz autocorrelation),
                                b_l  = Σₙ y[n]³ x[n−l],

  solved by fixed-point iteration from a delayed unit impulse, f normalised each step; it stops
  when the kurtosis changes by less than 0.1 % (or after ``max_iterations``).  The filter undoes
  the transmission path (the resonance ringing), so the impacts come back as short pulses whose
  squared envelope spectrum is then searched as usual.

* **Cyclic spectral coherence → enhanced envelope spectrum (EES)** — Antoni, MSSP 21 (2007)
  597–630 (cyclic spectral analysis of rolling-element bearing signals); Randall & Antoni, MSSP
  25 (2011) 485–520, §3.5; the STFT estimator is the one of Antoni, Xin & Hamzaoui, "Fast
  computation of the spectral correlation", MSSP 92 (2017) 248–277.  With X(k, f) the STFT (Hann
  window Nw, hop R = Nw/4, phase referred to the global time), the spectral correlation at cyclic
  frequency α = p·Δf + β (Δf = fs/Nw, |β| ≤ Δf/2) is estimated from the shifted products

      S(α, f) ≈ Σₖ w_k X(k, f) X*(k, f − p·Δf) e^{−j2πβ kR/fs} / Σₖ w_k,

  (one FFT over k per shift p, divided by the window's response at β), the coherence is γ(α, f) = S(α, f)/√(S(0, f) S(0, f − pΔf)) and the
  EES is its modulus averaged over the carrier frequencies f (Antoni et al. 2017, §5: the
  "integrated" coherence).  The coherence is self-normalised, so a weak impulsive band counts as
  much as a strong smooth one; this is what helps when the impacts are buried in other noise.

Both return an :class:`~.envelope.EnvelopeSpectrum`-shaped view so that the same family rules
(:mod:`.bearing_evidence`) read them.  They are opt-in (``diagnose(..., method="med"|"cyclic")``):
measured effect in docs/monitoring.md, "Opt-in methods".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import SignalError
from .envelope import EnvelopeSpectrum, envelope_spectrum

__all__ = ["MEDResult", "med_filter", "cyclic_ees", "METHODS"]

#: ``diagnose(method=...)``: "auto" (the envelope stages; see verdict docs), "envelope", "med", "cyclic".
METHODS = ("auto", "envelope", "med", "cyclic")


@dataclass(frozen=True)
class MEDResult:
    """The MED filter, its output and the kurtosis before and after."""

    filter: np.ndarray
    output: np.ndarray
    kurtosis_in: float
    kurtosis_out: float
    iterations: int
    input: np.ndarray | None = None

    def to_dict(self) -> dict:
        return {"taps": int(self.filter.size), "kurtosis_in": self.kurtosis_in, "kurtosis_out": self.kurtosis_out,
                "iterations": self.iterations, "filter": self.filter.tolist()}

    def summary(self) -> str:
        return (f"minimum-entropy deconvolution: {self.filter.size} taps, kurtosis {self.kurtosis_in:.3g} → "
                f"{self.kurtosis_out:.3g} in {self.iterations} iterations")

    def plot(self, ax=None, **style):
        from ..plotting.monitoring import plot_med_result

        return plot_med_result(self, ax=ax, **style)


def _kurtosis(y: np.ndarray) -> float:
    """Normalised fourth moment Σy⁴·N/(Σy²)² (3 for Gaussian noise)."""
    m2 = float(np.mean(y * y))
    return float(np.mean(y**4) / (m2 * m2)) if m2 > 0 else 0.0


def med_filter(x, *, length: int = 64, max_iterations: int = 30, tolerance: float = 1e-3) -> MEDResult:
    """Minimum-entropy deconvolution of ``x`` by an FIR filter of ``length`` taps (module doc)."""
    from scipy.linalg import solve_toeplitz
    from scipy.signal import fftconvolve

    x = np.asarray(x, dtype=float)
    x = x - x.mean()
    L = int(length)
    if x.ndim != 1 or x.size < 4 * L:
        raise SignalError(f"MED: need a one-channel signal of at least {4 * L} samples for a {L}-tap filter, got {x.size}")
    n = x.size
    r = fftconvolve(x, x[::-1], mode="full")[n - 1:n - 1 + L]  # autocorrelation lags 0..L−1: A is Toeplitz(r)
    r[0] *= 1.0 + 1e-9  # a hair of diagonal loading keeps A definite
    f = np.zeros(L)
    f[L // 2] = 1.0
    k_in = _kurtosis(x)
    k_old, it = k_in, 0
    for it in range(1, max_iterations + 1):
        y = fftconvolve(x, f, mode="full")[:n]  # y[n] = Σ_l f[l] x[n−l]
        y3 = y**3
        b = fftconvolve(y3, x[::-1], mode="full")[n - 1:n - 1 + L]  # b_l = Σ_n y[n]³ x[n−l]
        f = solve_toeplitz(r, b)
        f /= np.linalg.norm(f) or 1.0
        k_new = _kurtosis(fftconvolve(x, f, mode="full")[:n])
        if abs(k_new - k_old) <= tolerance * abs(k_old):
            k_old = k_new
            break
        k_old = k_new
    y = fftconvolve(x, f, mode="full")[:n]
    return MEDResult(f, y, k_in, _kurtosis(y), it, x)


def med_view(x, fs: float, keep_hz: float, *, length: int | None = None) -> tuple[EnvelopeSpectrum, MEDResult]:
    """Squared envelope spectrum (full band) of the MED output; filter ≈ 5 ms of taps (32–256)."""
    L = length or int(min(256, max(32, round(0.005 * fs))))
    res = med_filter(x, length=L)
    view = envelope_spectrum(res.output, fs, band_hz=(0.0, fs / 2), max_frequency_hz=keep_hz)
    from dataclasses import replace

    return replace(view, band_source=f"minimum-entropy deconvolution ({L} taps, kurtosis {res.kurtosis_in:.1f} → "
                                     f"{res.kurtosis_out:.1f})"), res


def _stft(x: np.ndarray, nw: int, hop: int) -> np.ndarray:
    """Hann STFT, frames × (nw/2 + 1) bins, phase referred to the global time (module doc)."""
    k = (x.size - nw) // hop + 1
    frames = np.lib.stride_tricks.as_strided(x, shape=(k, nw), strides=(x.strides[0] * hop, x.strides[0]))
    X = np.fft.rfft(frames * np.hanning(nw), axis=1)
    j = np.arange(X.shape[1])
    return X * np.exp(-2j * np.pi * np.outer(np.arange(k) * hop, j) / nw)


def cyclic_ees(x, fs: float, alpha_max_hz: float, *, window: int | None = None,
               carrier_band_hz: tuple[float, float] | None = None) -> EnvelopeSpectrum:
    """Enhanced envelope spectrum: cyclic spectral coherence averaged over the carrier band (module doc).

    ``window`` (samples, a power of two) sets Δf = fs/window, the carrier resolution; by default
    Δf ≈ 100 Hz.  The cyclic resolution is ≈ 1/T (T the record length), as the SES's.
    """
    x = np.asarray(x, dtype=float)
    x = x - x.mean()
    nw = window or 1 << max(4, int(round(math.log2(fs / 100.0))))
    hop = nw // 4
    if x.size < 8 * nw:
        raise SignalError(f"cyclic coherence: {x.size} samples are too few for a {nw}-sample window (need {8 * nw})")
    X = _stft(x, nw, hop)
    K, nb = X.shape
    df, frame_rate = fs / nw, fs / hop
    M = 1 << int(math.ceil(math.log2(K)))  # zero-padded FFT over frames: cyclic step frame_rate/M
    wk = np.hanning(K)
    s0 = (np.abs(X) ** 2 * wk[:, None]).sum(axis=0) / wk.sum()
    lo, hi = carrier_band_hz or (df, fs / 2 - df)
    P = int(math.ceil(alpha_max_hz / df))
    half = M * hop // nw // 2  # bins of the frame FFT in ±Δf/2
    ees = np.zeros((P + 1) * 2 * half)
    # a cyclic frequency β off the shift p·Δf is seen through the window: |Σ w² e^{−j2πβn/fs}| / Σ w²
    # (Antoni et al. 2017, §4.2); dividing by it makes the estimate flat in β
    w2 = np.hanning(nw) ** 2
    beta = (np.arange(2 * half) - half) * frame_rate / M
    gain = np.abs(np.exp(-2j * np.pi * np.outer(beta, np.arange(nw)) / fs) @ w2) / w2.sum()
    for p in range(P + 1):
        j = np.arange(p, nb)
        fj = j * df
        j = j[(fj - p * df >= lo) & (fj <= hi) & (j - p >= 1)]
        if j.size == 0:
            continue
        prod = X[:, j] * np.conj(X[:, j - p]) * wk[:, None]
        S = np.fft.fft(prod, n=M, axis=0) / wk.sum()  # row ν ↔ β = ν·frame_rate/M (signed)
        gamma = np.abs(S) / np.sqrt(s0[j] * s0[j - p] + 1e-300)
        g = gamma.mean(axis=1)
        seg = np.concatenate([g[M - half:], g[:half]])  # β from −Δf/2 to Δf/2
        ees[p * 2 * half:(p + 1) * 2 * half] = seg / gain
    alpha = (np.arange(ees.size) - half) * frame_rate / M
    keep = (alpha >= 0) & (alpha <= alpha_max_hz)
    return EnvelopeSpectrum(alpha[keep], ees[keep], (float(lo), float(hi)),
                            f"cyclic spectral coherence integrated over {lo:.0f}–{hi:.0f} Hz (window {nw})", False)
