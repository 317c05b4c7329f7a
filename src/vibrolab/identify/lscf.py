"""Multi-mode identification: least-squares complex-frequency (LSCF) with a stabilisation diagram.

Method (Guillaume, Verboven, Vanlanduit, Van der Auweraer & Peeters 2003, "A poly-reference
implementation of the least-squares complex frequency-domain estimator", Proc. IMAC XXI;
Peeters, Van der Auweraer, Guillaume & Leuridan 2004, "The PolyMAX frequency-domain method",
Shock Vib. 11): every FRF column ``H_o`` in the band is modelled by a common-denominator
rational fraction in the z-domain basis ``z_k = exp(j ω_k Δt)``, ``Δt = π / ω_max``,

    H_o(ω_k) ≈ B_o(z_k) / A(z_k),   A(z) = Σ_{i=0..n} a_i z^i,  B_o(z) = Σ b_oi z^i,

with real coefficients.  Linearising (``B_o − H_o A ≈ 0``) and eliminating the numerators
gives the reduced normal equations ``M a = 0`` with

    M = Σ_o (T_o − S_oᵀ R_o⁻¹ S_o),  R = Re(XᴴX),  S_o = −Re(Xᴴ diag(H_o) X),
    T_o = Re(Xᴴ diag(|H_o|²) X),     X_k,i = z_k^i,

solved with ``a_n = 1``.  The poles are ``λ = ln(z_r)/Δt`` for the roots ``z_r`` of ``A``.
Solving for every model order ``n`` = 2, 4, … ``max_order`` (sub-blocks of one set of matrices)
gives the stabilisation diagram; a pole is *stable* when the previous order has one within
``stability_frequency_tol`` in frequency and ``stability_damping_tol`` in damping ratio.
Physical modes are the clusters of stable poles that recur over many orders (at least half of
them; with ``n_modes`` given, at least a fifth, ranked by each mode's peak contribution
``|R| ω^p / σ`` to the FRF); their
residues (mode shapes) come from the least-squares frequency-domain step
(:func:`vibrolab.identify.modal_fit.lsfd`) with upper and lower residuals.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..exceptions import SignalError, VibrolabWarning
from ..validation import require_int
from .modal_fit import ModalFit, frf_input, lsfd, modal_from_poles
from .._docs import fill_doc

__all__ = ["LSCF", "lscf", "StabilisationDiagram"]


@dataclass(frozen=True)
class StabilisationDiagram:
    """Poles per model order: ``orders[i]`` with ``frequencies_hz[i]``, ``damping_ratios[i]``,
    ``stable[i]`` (boolean arrays)."""

    orders: tuple[int, ...]
    frequencies_hz: tuple[np.ndarray, ...]
    damping_ratios: tuple[np.ndarray, ...]
    stable: tuple[np.ndarray, ...]

    def to_dict(self) -> dict:
        return {
            "orders": list(self.orders),
            "poles": [
                {"order": o, "frequency_hz": f, "damping_ratio": z, "stable": s}
                for o, f, z, s in zip(self.orders, self.frequencies_hz, self.damping_ratios, self.stable)
            ],
        }

    def plot(self, ax=None, **kwargs):
        from ..plotting.signals import plot_stabilisation

        return plot_stabilisation(self, ax=ax, **kwargs)

    def summary(self) -> str:
        """Orders, pole counts and the stable poles of the highest order (Hz, ζ)."""
        from .._text import fmt, text_table

        if not self.orders:
            return "stabilisation diagram: no model orders"
        n = sum(int(np.size(f)) for f in self.frequencies_hz)
        n_stable = sum(int(np.count_nonzero(s)) for s in self.stable)
        head = (f"stabilisation diagram: orders {min(self.orders)}–{max(self.orders)} ({len(self.orders)} orders), "
                f"{n} poles, {n_stable} stable in frequency and damping")
        with_stable = [i for i, s in enumerate(self.stable) if np.any(s)]  # the highest order with stable poles
        k = max(with_stable or range(len(self.orders)), key=lambda i: self.orders[i])
        s = np.asarray(self.stable[k], bool)
        rows = [(fmt(float(fn), "Hz", 6), fmt(float(z), digits=4)) for fn, z in
                zip(np.asarray(self.frequencies_hz[k])[s], np.asarray(self.damping_ratios[k])[s])]
        return "\n".join([head, f"stable poles at order {self.orders[k]}:",
                          text_table(rows, headers=["frequency", "damping ratio"]) or "none"])

    def to_dataframe(self):
        """One row per pole: ``order``, ``frequency_hz``, ``damping_ratio``, ``stable``."""
        import pandas as pd

        sizes = [int(np.size(f)) for f in self.frequencies_hz]
        cat = (lambda arrs, dtype: np.concatenate([np.asarray(a, dtype).ravel() for a in arrs])
               if arrs else np.zeros(0, dtype))
        return pd.DataFrame({"order": np.repeat(np.asarray(self.orders, int), sizes),
                             "frequency_hz": cat(self.frequencies_hz, float),
                             "damping_ratio": cat(self.damping_ratios, float),
                             "stable": cat(self.stable, bool)})


#: The method, cited once for :class:`LSCF` and :func:`lscf`.
_LSCF_NOTES = """\
Least-squares complex-frequency-domain estimator (Guillaume et al., "A poly-reference
implementation of the least-squares complex frequency-domain estimator", IMAC XXI, 2003;
Peeters et al., "The PolyMAX frequency-domain method", *Shock Vib.* 11, 2004), a
stabilisation diagram over orders, then least-squares frequency-domain residues of the
pole–residue model (Ewins, *Modal Testing*, 2nd ed., ch. 2).  A mode m(ωn² − ω² + 2iζωnω)⁻¹ has the pole
λ = −ζωn + iωd and the residue −i/(2 m ωd)."""
_fill_lscf = fill_doc(lscf_notes=_LSCF_NOTES)


@_fill_lscf
class LSCF:
    """LSCF (PolyMAX-type) modal identification of FRFs (options here; data in :meth:`fit`).

    After :meth:`fit`: ``result_`` (a ``ModalFit``) and the stabilisation diagram.

    Parameters
    ----------
    n_modes : int, optional
        Number of modes to return (default: every cluster stable over at least half the orders).
    max_order : int, optional
        Highest denominator order (number of poles incl. conjugates); default
        ``max(4 n_modes + 8, 24)``, at most 120.
    fmin, fmax : float, optional
        Band, Hz (default: the whole FRF above 0 Hz).
    frf_type : str, optional
        ``"receptance"``, ``"mobility"`` or ``"accelerance"`` (for the residues; default from
        the FRF estimate, else receptance).
    stability_frequency_tol, stability_damping_tol : float, optional
        Relative tolerances between orders for a pole to count as stable.
    max_damping_ratio : float, optional
        Poles more damped than this are discarded as computational.
    residuals : tuple of str, optional
        Residual terms of the LSFD step (``"upper"``, ``"lower"``).

    Raises
    ------
    SignalError
        A bad ``n_modes``; from :meth:`fit`, no stable poles in the band.

    Notes
    -----
    %(lscf_notes)s

    Examples
    --------
    Two modes (5 Hz, ζ = 0.02 and 12 Hz, ζ = 0.03) of a closed-form receptance:

    %(modal_receptance_example)s
    >>> H = receptance(5.0, 0.02) + receptance(12.0, 0.03)
    >>> fit = vl.LSCF(n_modes=2).fit(H, f).result_
    >>> fit.natural_frequencies_hz.round(4).tolist(), fit.damping_ratios.round(4).tolist()
    ([5.0, 12.0], [0.02, 0.03])
    """

    def __init__(self, n_modes=None, *, max_order=None, fmin=None, fmax=None, frf_type=None,
                 stability_frequency_tol=0.01, stability_damping_tol=0.05, max_damping_ratio=0.3,
                 residuals=("upper", "lower")):
        if n_modes is not None:
            n_modes = require_int(n_modes, "n_modes", minimum=1, where="LSCF", error=SignalError)
        self.n_modes = n_modes
        self.max_order = max_order
        self.fmin = fmin
        self.fmax = fmax
        self.frf_type = frf_type
        self.stability_frequency_tol = float(stability_frequency_tol)
        self.stability_damping_tol = float(stability_damping_tol)
        self.max_damping_ratio = float(max_damping_ratio)
        self.residuals = tuple(residuals)

    # -- the estimator ---------------------------------------------------------------------------
    def fit(self, frf, frequency_hz=None):
        f, H, frf_type, sigma_w, est = frf_input(frf, frequency_hz, frf_type=self.frf_type,
                                                   fmin=self.fmin, fmax=self.fmax)
        max_order = self.max_order
        if max_order is None:
            max_order = min(120, max(24, 4 * (self.n_modes or 4) + 8))
        max_order = int(max_order)
        if max_order < 2:
            raise SignalError(f"max_order must be at least 2, got {max_order}")
        if f.size <= max_order:
            raise SignalError(f"LSCF: {f.size} frequency lines cannot support model order {max_order}")
        omega = 2 * np.pi * f
        dt = np.pi / omega[-1]
        z = np.exp(1j * omega * dt)
        X = z[:, None] ** np.arange(max_order + 1)[None, :]  # (n_f, n+1)
        scale = np.sqrt(np.mean(np.abs(H) ** 2, axis=1, keepdims=True))
        Hn = H / np.where(scale > 0, scale, 1.0)
        R = (X.conj().T @ X).real
        blocks = []
        for o in range(Hn.shape[0]):
            XH = X * Hn[o][:, None]
            S = -(X.conj().T @ XH).real
            T = (XH.conj().T @ XH).real
            blocks.append((S, T))
        orders, freqs, damps, stab, poles_by_order = [], [], [], [], []
        prev = None
        for n in range(2, max_order + 1, 2):
            m = n + 1
            Rm = R[:m, :m]
            M = np.zeros((m, m))
            for S, T in blocks:
                Sm, Tm = S[:m, :m], T[:m, :m]
                M += Tm - Sm.T @ np.linalg.solve(Rm, Sm)
            try:
                a = np.linalg.solve(M[:n, :n], -M[:n, n])
            except np.linalg.LinAlgError:
                a = np.linalg.lstsq(M[:n, :n], -M[:n, n], rcond=None)[0]
            roots = np.roots(np.r_[1.0, a[::-1]])
            lam = np.log(roots.astype(complex)) / dt
            keep = (lam.imag > 0) & (lam.real < 0)
            lam = lam[keep]
            fn, zeta = modal_from_poles(lam)
            inband = (fn >= f[0]) & (fn <= f[-1]) & (zeta < self.max_damping_ratio) & (zeta > 0)
            lam, fn, zeta = lam[inband], fn[inband], zeta[inband]
            order = np.argsort(fn)
            lam, fn, zeta = lam[order], fn[order], zeta[order]
            st = np.zeros(fn.size, bool)
            if prev is not None and prev[0].size:
                for i in range(fn.size):
                    j = int(np.argmin(np.abs(prev[0] - fn[i])))
                    st[i] = (abs(prev[0][j] - fn[i]) <= self.stability_frequency_tol * fn[i]
                             and abs(prev[1][j] - zeta[i]) <= self.stability_damping_tol * zeta[i])
            orders.append(n)
            freqs.append(fn)
            damps.append(zeta)
            stab.append(st)
            poles_by_order.append(lam)
            prev = (fn, zeta)
        self.stabilisation_ = StabilisationDiagram(tuple(orders), tuple(freqs), tuple(damps), tuple(stab))
        self._band = (f, H, frf_type)
        chosen = self._select(orders, freqs, damps, stab, poles_by_order)
        if chosen.size == 0:
            raise SignalError("LSCF: no stable poles found in the band; widen the band, raise max_order "
                              "or check the FRF (coherence, windows)")
        chosen = chosen[np.argsort(np.abs(chosen))]
        res, extra = lsfd(f, H, chosen, frf_type=frf_type, residuals=self.residuals)
        true_poles = chosen + sigma_w
        fn, zeta = modal_from_poles(true_poles)
        if sigma_w > 0 and np.any(zeta <= 0):
            warnings.warn("exponential window correction made some damping ratios ≤ 0: the window decay dominates "
                          "the structure's; use a weaker window (end value nearer 1)", VibrolabWarning, stacklevel=2)
        names = est.response_channels if est is not None else tuple(f"output{i}" for i in range(H.shape[0]))
        self.result_ = ModalFit(fn, zeta, true_poles, res, "LSCF", frf_type, (float(f[0]), float(f[-1])), sigma_w,
                                extra, tuple(names), est if est is not None else (f, H),
                                {"max_order": max_order, "stabilisation_": self.stabilisation_})
        self.natural_frequencies_hz_ = fn
        self.damping_ratios_ = zeta
        self.mode_shapes_ = self.result_.mode_shapes
        return self

    def _select(self, orders, freqs, damps, stab, poles_by_order):
        """Cluster stable poles across orders; keep the clusters seen at the most orders."""
        pts = []  # (frequency, damping, pole, order index)
        for i, (fn, zeta, st, lam) in enumerate(zip(freqs, damps, stab, poles_by_order)):
            for k in np.flatnonzero(st):
                pts.append((fn[k], zeta[k], lam[k], i))
        if not pts:
            return np.array([], complex)
        pts.sort(key=lambda p: p[0])
        clusters: list[list] = []
        for p in pts:
            for c in clusters:
                fc = np.median([q[0] for q in c])
                if abs(p[0] - fc) <= self.stability_frequency_tol * fc and all(q[3] != p[3] for q in c):
                    c.append(p)
                    break
            else:
                clusters.append([p])
        n_orders = len(orders)
        min_count = max(2, n_orders // 2) if self.n_modes is None else max(2, n_orders // 5)
        kept = [c for c in clusters if len(c) >= min_count]
        if self.n_modes is not None and len(kept) < self.n_modes:
            kept = sorted(clusters, key=len, reverse=True)[: max(self.n_modes, len(kept))]
        # representative pole: the member nearest the cluster's median frequency and damping
        reps = []
        for c in kept:
            fm = np.median([q[0] for q in c])
            zm = np.median([q[1] for q in c])
            reps.append(min(c, key=lambda q: abs(q[0] - fm) / fm + abs(q[1] - zm) / zm)[2])
        reps = np.array(reps, complex)
        if self.n_modes is not None and reps.size > self.n_modes:
            # rank by each mode's peak contribution |R| ω^p / σ to the FRF (after an LSFD with all)
            f, H, frf_type = self._band
            res, _ = lsfd(f, H, reps, frf_type=frf_type, residuals=self.residuals)
            power = {"receptance": 0, "mobility": 1, "accelerance": 2}[frf_type]
            peak = np.max(np.abs(res), axis=0) * np.abs(reps) ** power / np.abs(reps.real)
            reps = reps[np.argsort(peak)[::-1][: self.n_modes]]
        elif self.n_modes is not None and reps.size < self.n_modes:
            warnings.warn(f"LSCF: only {reps.size} stable mode(s) found, {self.n_modes} asked",
                          VibrolabWarning, stacklevel=3)
        return reps


@_fill_lscf
def lscf(frf, frequency_hz=None, *, n_modes=None, **options) -> ModalFit:
    """Identify modes from FRFs by LSCF in one call.

    %(frf_parameters)s
    n_modes : int, optional
        Number of modes (default: every stable cluster).
    **options
        As :class:`LSCF`.

    %(modal_fit_returns)s

    Raises
    ------
    SignalError
        No stable poles in the band, a bad FRF.

    Notes
    -----
    %(lscf_notes)s

    Examples
    --------
    %(modal_receptance_example)s
    >>> H = receptance(5.0, 0.02) + receptance(12.0, 0.03)
    >>> fit = vl.lscf(H, f, n_modes=2)
    >>> fit.natural_frequencies_hz.round(4).tolist(), fit.damping_ratios.round(4).tolist()
    ([5.0, 12.0], [0.02, 0.03])
    >>> wd = 2 * np.pi * 5.0 * np.sqrt(1 - 0.02 ** 2)
    >>> round(float(fit.residues[0, 0].imag), 5), round(float(-1 / (2 * wd)), 5)     # −i/(2 m ωd)
    (-0.01592, -0.01592)
    """
    return LSCF(n_modes, **options).fit(frf, frequency_hz).result_
