"""Shared pieces of FRF-based identification: input handling, pole/residue model, LSFD, result.

Pole–residue model of a single-reference FRF column (Ewins 2000, *Modal Testing*, 2nd ed.,
ch. 2 "modal model"; Heylen, Lammens & Sas 1997, *Modal Analysis Theory and Testing*, KU Leuven):

    H_o(ω) = (jω)^p { Σ_r [ R_or / (jω − λ_r) + R_or* / (jω − λ_r*) ] + U_o + L_o / (jω)² }

with ``p`` = 0, 1, 2 for receptance, mobility and accelerance, poles
``λ_r = −ζ_r ω_r + j ω_r √(1 − ζ_r²)``, complex residues ``R_or`` (their column is the mode
shape scaled by the reference) and complex upper/lower residuals ``U_o``, ``L_o`` for modes
outside the band (a stiffness-like and a mass-like term of the receptance, so they too carry
the factor (jω)^p).  Given the poles the model is linear in the real and imaginary parts of
``R``, ``U`` and ``L``: the least-squares frequency-domain (LSFD) step solves it directly.

An exponential window on the response multiplies every modal term ``e^{λ t}`` by
``e^{−σ_w t}``: the windowed FRF has poles ``λ − σ_w`` and the *same* residues, so the true
poles are ``λ_meas + σ_w`` (Fladung & Rost 1997, MSSP 11(1)).  Results report corrected
frequencies and damping ratios; :meth:`ModalFit.synthesize` can rebuild the windowed FRF for
overlaying on the measurement.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..exceptions import SignalError
from ..signal._input import band_mask

__all__ = ["ModalFit", "frf_input", "lsfd", "poles_from", "modal_from_poles"]

FRF_POWER = {"receptance": 0, "mobility": 1, "accelerance": 2}


def frf_input(frf, frequency_hz=None, *, frf_type=None, fmin=None, fmax=None):
    """Return (frequency_hz (n_f,), H (n_out, n_f) complex, frf_type, σ_w, estimate or None)."""
    from .frf_estimation import FRFEstimate

    est = None
    sigma_w = 0.0
    if isinstance(frf, FRFEstimate):
        est = frf
        f = np.asarray(frf.frequency_hz, dtype=float)
        H = np.asarray(frf.frf, dtype=complex)
        sigma_w = float(frf.window_decay_rate)
        if frf_type is None:
            frf_type = frf.frf_type
    else:
        if frequency_hz is None:
            raise SignalError("FRF identification: give frequency_hz with a plain FRF array")
        f = np.asarray(frequency_hz, dtype=float).ravel()
        H = np.asarray(frf, dtype=complex)
        if H.ndim == 1:
            H = H[np.newaxis, :]
    if H.ndim != 2 or H.shape[1] != f.size:
        raise SignalError(f"FRF has shape {H.shape} but there are {f.size} frequencies (mismatched lengths)")
    if not (np.all(np.isfinite(f)) and np.all(np.isfinite(H))):
        raise SignalError("FRF identification: NaN or infinite values in the FRF or frequencies")
    if f.size > 1 and not np.all(np.diff(f) > 0):
        raise SignalError("FRF identification: frequencies must be strictly increasing")
    frf_type = frf_type or "receptance"
    if frf_type not in FRF_POWER:
        raise SignalError(f"frf_type must be one of {', '.join(FRF_POWER)}, got {frf_type!r}")
    sel = (f > 0) & band_mask(f, fmin, fmax)
    if sel.sum() < 6:
        raise SignalError(f"FRF identification: only {int(sel.sum())} lines in {fmin}–{fmax} Hz; need at least 6")
    if not np.any(np.abs(H[:, sel]) > 0):
        raise SignalError("FRF identification: the FRF is zero everywhere in the band")
    return f[sel], H[:, sel], frf_type, sigma_w, est


class SinglePeakFitter:
    """Settings shared by the single-mode fitters (circle fit, SDOF curve fit): the approximate
    resonance ``frequency_hz`` (None: the largest peak), the search band ``fmin``/``fmax`` (Hz),
    the fit band half-width ``n_bandwidths`` in half-power bandwidths (None: the fitter's
    ``N_BANDWIDTHS``), ``frf_type`` and ``output`` (row of a multi-output FRF)."""

    N_BANDWIDTHS = 3.0

    def __init__(self, frequency_hz=None, *, fmin=None, fmax=None, n_bandwidths=None, frf_type=None, output=0):
        self.frequency_hz = frequency_hz
        self.fmin = fmin
        self.fmax = fmax
        self.n_bandwidths = float(self.N_BANDWIDTHS if n_bandwidths is None else n_bandwidths)
        self.frf_type = frf_type
        self.output = int(output)


def poles_from(natural_frequency_hz, damping_ratio) -> np.ndarray:
    """λ = −ζω + jω√(1−ζ²) (rad/s) for arrays of frequencies (Hz) and damping ratios."""
    w = 2 * np.pi * np.asarray(natural_frequency_hz, dtype=float)
    z = np.asarray(damping_ratio, dtype=float)
    return -z * w + 1j * w * np.sqrt(np.clip(1 - z**2, 0, None))


def modal_from_poles(poles):
    """(natural_frequency_hz, damping_ratio) from poles λ: ω = |λ|, ζ = −Re λ / |λ|."""
    p = np.asarray(poles, dtype=complex)
    w = np.abs(p)
    return w / (2 * np.pi), -p.real / np.where(w > 0, w, 1.0)


def _basis(omega, poles, power, residuals):
    """Real-parameter design matrix (complex-valued columns) of the pole–residue model."""
    jw = 1j * omega
    cols = []
    for lam in poles:
        a = (jw**power) / (jw - lam)
        b = (jw**power) / (jw - np.conj(lam))
        cols.append(a + b)  # multiplies Re R
        cols.append(1j * (a - b))  # multiplies Im R
    if "upper" in residuals:
        cols += [jw**power, 1j * jw**power]
    if "lower" in residuals:
        cols += [jw**power / jw**2, 1j * jw**power / jw**2]
    return np.column_stack(cols) if cols else np.zeros((omega.size, 0), complex)


def lsfd(frequency_hz, H, poles, *, frf_type="receptance", residuals=("upper", "lower")):
    """Residues (n_out, n_modes) and residuals {name: (n_out,)} for given poles (least squares)."""
    omega = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    power = FRF_POWER[frf_type]
    A = _basis(omega, poles, power, residuals)
    Ar = np.vstack([A.real, A.imag])
    n_modes = len(poles)
    res = np.zeros((H.shape[0], n_modes), complex)
    extra = {k: np.zeros(H.shape[0], complex) for k in residuals}
    for o in range(H.shape[0]):
        b = np.concatenate([H[o].real, H[o].imag])
        scale = np.linalg.norm(Ar, axis=0)
        scale[scale == 0] = 1.0
        x, *_ = np.linalg.lstsq(Ar / scale, b, rcond=None)
        x = x / scale
        res[o] = x[0:2 * n_modes:2] + 1j * x[1:2 * n_modes:2]
        k = 2 * n_modes
        for name in residuals:
            extra[name][o] = x[k] + 1j * x[k + 1]
            k += 2
    return res, extra


def synthesize_frf(frequency_hz, poles, residues, *, frf_type="receptance", residuals=None):
    """Evaluate the pole–residue model (see module doc); returns (n_out, n_f) complex."""
    omega = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    jw = 1j * omega
    p = FRF_POWER[frf_type]
    residues = np.atleast_2d(residues)
    out = np.zeros((residues.shape[0], omega.size), complex)
    for r, lam in enumerate(poles):
        out += (jw**p) * (residues[:, r:r + 1] / (jw - lam) + np.conj(residues[:, r:r + 1]) / (jw - np.conj(lam)))
    for name, vals in (residuals or {}).items():
        vals = np.asarray(vals)[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            out += (jw**p) * (vals if name == "upper" else vals / jw**2)
    return out


@dataclass(frozen=True)
class ModalFit:
    """Identified modal parameters.

    ``natural_frequencies_hz``, ``damping_ratios``: one per mode, corrected for an exponential
    window's decay rate ``window_decay_rate``; ``poles`` (rad/s) likewise; ``residues``
    (n_outputs, n_modes) complex; ``mode_shapes`` (n_outputs, n_modes) real, each column
    normalised to unit largest magnitude (the residue column rotated to real).
    """

    natural_frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    poles: np.ndarray
    residues: np.ndarray
    method: str
    frf_type: str
    frequency_range_hz: tuple[float, float]
    window_decay_rate: float = 0.0
    residuals: dict = field(default_factory=dict, repr=False, compare=False)
    output_names: tuple[str, ...] = ()
    measured: object = field(default=None, repr=False, compare=False)  # FRFEstimate or (f, H)
    extra: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def n_modes(self) -> int:
        return len(self.natural_frequencies_hz)

    @property
    def mode_shapes(self) -> np.ndarray:
        R = np.atleast_2d(self.residues)
        out = np.zeros(R.shape)
        for r in range(R.shape[1]):
            col = R[:, r]
            k = int(np.argmax(np.abs(col)))
            if abs(col[k]) == 0:
                continue
            rot = col * np.conj(col[k]) / abs(col[k])
            out[:, r] = rot.real / np.max(np.abs(rot))
        return out

    def synthesize(self, frequency_hz, *, windowed: bool = True) -> np.ndarray:
        """Model FRF at ``frequency_hz``; ``windowed=True`` includes the exponential window's
        extra decay (to compare with the windowed measurement)."""
        poles = self.poles - (self.window_decay_rate if windowed else 0.0)
        return synthesize_frf(frequency_hz, poles, self.residues, frf_type=self.frf_type, residuals=self.residuals)

    def to_dict(self) -> dict:
        d = {
            "method": self.method,
            "natural_frequencies_hz": self.natural_frequencies_hz,
            "damping_ratios": self.damping_ratios,
            "frf_type": self.frf_type,
            "frequency_range_hz": list(self.frequency_range_hz),
            "window_decay_rate_per_s": self.window_decay_rate,
            "mode_shapes": self.mode_shapes,
            "residues": [[{"real": float(c.real), "imag": float(c.imag)} for c in row] for row in np.atleast_2d(self.residues)],
        }
        for k, v in self.extra.items():
            if k.endswith("_") or k.startswith("_"):
                continue
            d[k] = v
        return d

    def plot(self, ax=None, **kwargs):
        from ..plotting.signals import plot_modal_fit

        return plot_modal_fit(self, ax=ax, **kwargs)

    def summary(self) -> str:
        """Method, FRF type and band, and one row per mode: natural frequency (Hz), damping ratio."""
        from .._text import fmt, text_table

        lo, hi = self.frequency_range_hz
        note = (f"; exponential window decay {fmt(self.window_decay_rate, '1/s')} removed from damping"
                if self.window_decay_rate else "")
        head = f"{self.method} on {self.frf_type} FRF, band {fmt(lo, 'Hz')} – {fmt(hi, 'Hz')}{note}"
        rows = [(str(i + 1), fmt(float(fn), "Hz", 6), fmt(float(z), digits=4))
                for i, (fn, z) in enumerate(zip(self.natural_frequencies_hz, self.damping_ratios))]
        return head + "\n" + (text_table(rows, headers=["mode", "natural frequency", "damping ratio"]) or "no modes")

    def to_dataframe(self):
        """One row per mode (index ``mode``, from 1): ``natural_frequency_hz``, ``damping_ratio``
        and the real mode shape (unit largest magnitude) per output as ``shape.<output>``."""
        import pandas as pd

        shapes = self.mode_shapes
        names = self.output_names or tuple(str(i) for i in range(shapes.shape[0]))
        cols = {"natural_frequency_hz": np.asarray(self.natural_frequencies_hz, dtype=float),
                "damping_ratio": np.asarray(self.damping_ratios, dtype=float),
                **{f"shape.{n}": shapes[i] for i, n in enumerate(names)}}
        return pd.DataFrame(cols, index=pd.Index(np.arange(1, self.n_modes + 1), name="mode"))
