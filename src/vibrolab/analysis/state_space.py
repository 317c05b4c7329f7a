"""Complex modes of any linear second-order system through the first-order (state-space) form.

For M q'' + C q' + K q = f with M symmetric positive definite and C, K of any structure —
gyroscopic (skew part of C), circulatory (skew part of K: cross-coupled bearings, follower
forces), non-proportional damping — the state x = (q, q') obeys x' = A x with

    A = [[0, I], [−M⁻¹K, −M⁻¹C]]

(Meirovitch, *Computational Methods in Structural Dynamics*, §6; Friswell et al., *Dynamics of
Rotating Machines*, §3.6).  Each oscillatory mode is a conjugate pair λ = −ζω_n ± iω_d; we keep
the member with Im λ > 0.  Left eigenvectors (yᴴA = λyᴴ) come with ``left=True`` for modal
forcing and sensitivity; an eigenvalue with Re λ > 0 marks an unstable system.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..exceptions import VibrolabWarning

#: eigenvalue condition number above which modes are reported as nearly coalescent
COALESCENCE_CONDITION = 1e8


def state_matrix(M, C, K) -> np.ndarray:
    """A = [[0, I], [−M⁻¹K, −M⁻¹C]] (M factorised once by Cholesky)."""
    M = np.asarray(M, dtype=float)
    n = M.shape[0]
    cho = scipy.linalg.cho_factor(M)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -scipy.linalg.cho_solve(cho, np.asarray(K, dtype=float))
    A[n:, n:] = -scipy.linalg.cho_solve(cho, np.asarray(C, dtype=float))
    return A


class EigenvalueQuantities:
    """ω_n, ζ and the log decrement of complex eigenvalues λ = −ζω_n ± iω_n√(1−ζ²) (Inman,
    *Engineering Vibration*, 4th ed., §4.9; API 684 for the log dec), for any class with an
    ``eigenvalues`` array (the state-space modes here, the rotor's modes at a speed)."""

    @property
    def natural_frequencies(self) -> np.ndarray:
        """ω_n = |λ| (rad/s)."""
        return np.abs(self.eigenvalues)

    @property
    def damping_ratios(self) -> np.ndarray:
        """ζ = −Re λ / |λ| (negative for an unstable mode)."""
        return -self.eigenvalues.real / np.abs(self.eigenvalues)

    @property
    def logarithmic_decrements(self) -> np.ndarray:
        """δ = −2π Re λ / Im λ = 2πζ/√(1−ζ²) (API 684's log dec)."""
        return -2 * np.pi * self.eigenvalues.real / self.eigenvalues.imag


@dataclass(frozen=True)
class StateSpaceModes(EigenvalueQuantities):
    """Oscillatory modes (Im λ > 0) sorted by natural frequency |λ|, and the real (overdamped) roots.

    ``eigenvalues`` (n,) complex, rad/s; ``right`` (n_dof, n) the displacement part of each right
    eigenvector (largest entry 1); ``left`` the same of the left eigenvectors or None;
    ``real_roots`` the non-oscillatory eigenvalues; ``stable`` False when any Re λ > 0.
    """

    eigenvalues: np.ndarray
    right: np.ndarray
    left: np.ndarray | None
    real_roots: np.ndarray
    stable: bool

    @property
    def damped_frequencies(self) -> np.ndarray:
        """ω_d = Im λ (rad/s)."""
        return self.eigenvalues.imag


def _normalise(V):
    idx = np.argmax(np.abs(V), axis=0)
    return V / V[idx, np.arange(V.shape[1])]


def complex_modes(M, C, K, *, left: bool = False, oscillation_tolerance: float = 1e-9) -> StateSpaceModes:
    """All complex modes of M q'' + C q' + K q = 0 by the dense state-space eigenproblem."""
    A = state_matrix(M, C, K)
    n = A.shape[0] // 2
    if left:
        lam, VL, VR = scipy.linalg.eig(A, left=True, right=True)
    else:
        lam, VR = scipy.linalg.eig(A)
        VL = None
    size = np.maximum(np.abs(lam), 1e-300)
    osc = lam.imag > oscillation_tolerance * size
    real = np.abs(lam.imag) <= oscillation_tolerance * size
    order = np.argsort(np.abs(lam[osc]))  # by natural frequency |λ| (heavily damped high modes last)
    lam_osc = lam[osc][order]
    right = _normalise(VR[:n, osc][:, order]) if lam_osc.size else np.zeros((n, 0), complex)
    left_q = None
    if VL is not None and lam_osc.size:
        left_q = _normalise(VL[:n, osc][:, order])
    if left_q is not None and lam_osc.size:
        # eigenvalue condition numbers 1/|yᴴx| (unit vectors): large where two modes coalesce
        xr = VR[:, osc][:, order]
        yl = VL[:, osc][:, order]
        s_i = np.abs(np.sum(np.conj(yl) * xr, axis=0)) / (np.linalg.norm(xr, axis=0) * np.linalg.norm(yl, axis=0))
        worst = float(1 / max(np.min(s_i), 1e-300))
        if worst > COALESCENCE_CONDITION:
            warnings.warn(f"an eigenvalue has condition number {worst:.2g}: two modes are close to coalescing "
                          "(flutter onset); frequencies there are sensitive", VibrolabWarning, stacklevel=2)
    stable = not bool(np.any(lam.real > oscillation_tolerance * size))
    return StateSpaceModes(lam_osc, right, left_q, np.sort(lam[real].real), stable)
