"""Coefficients of the exact linear time solver (:mod:`vibrolab.analysis.time`): the undamped
modes, the coarse-step warning and Van Loan's block-matrix exponential (C. F. Van Loan,
"Computing integrals involving the matrix exponential", IEEE Trans. Autom. Control 23(3), 1978)
for a mode or a dense state-space system.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..exceptions import ModelError, VibrolabWarning

#: dt > T_min / COARSE_FACTOR triggers the coarse-step warning.
COARSE_FACTOR = 10.0


def _dense(system, attr):
    return np.asarray(system.dense(attr), dtype=float)


def _undamped_modes(M, K, where="model"):
    import scipy.linalg as sla

    try:
        w2, phi = sla.eigh(K, M)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ModelError(f"{where}: the mass matrix must be symmetric positive definite ({exc})") from None
    scale = max(float(np.max(np.abs(w2))), 1e-300)
    w2 = np.where(np.abs(w2) < 1e-11 * scale, 0.0, w2)
    return w2, phi


def _warn_coarse(w2, dt, *, stacklevel=4):
    """VibrolabWarning when dt > T_min/10 for the highest mode (it stays exact for the held
    input, but the sampled input cannot describe motion at that mode's frequency)."""
    if w2.size == 0:
        return
    r = int(np.argmax(w2))
    if w2[r] <= 0:
        return
    omega = math.sqrt(w2[r])
    period = 2.0 * math.pi / omega
    if dt > period / COARSE_FACTOR:
        warnings.warn(
            f"time step dt = {dt:.4g} s is coarse for mode {r + 1} ({omega / (2 * math.pi):.4g} Hz, period "
            f"{period:.4g} s): the response is exact for the held input, but use dt <= {period / COARSE_FACTOR:.3g} s "
            f"(T/{COARSE_FACTOR:g}) to resolve that mode",
            VibrolabWarning,
            stacklevel=stacklevel,
        )


def _van_loan_modal(kr, cr, dt, order=4):
    """Per-mode transition block and input integrals from one batched expm (Van Loan 1978).

    Mode r: states (η, η'), A = [[0, 1], [−kr, −cr]], B = [0, 1]; input chain of ``order``
    integrators.  Returns (p00, p01, p10, p11, Gx (order, nm), Gv (order, nm))."""
    import scipy.linalg as sla

    nm = kr.size
    s = 2 + order
    E = np.zeros((nm, s, s))
    E[:, 0, 1] = 1.0
    E[:, 1, 0] = -kr
    E[:, 1, 1] = -cr
    E[:, 1, 2] = 1.0
    for j in range(order - 1):
        E[:, 2 + j, 3 + j] = 1.0
    X = sla.expm(E * dt)
    p = [np.ascontiguousarray(X[:, a, b]) for a, b in ((0, 0), (0, 1), (1, 0), (1, 1))]
    Gx = np.ascontiguousarray(X[:, 0, 2:].T)
    Gv = np.ascontiguousarray(X[:, 1, 2:].T)
    return (*p, Gx, Gv)


def _van_loan_dense(A, B, dt, order):
    """Φ = e^{A dt} and Γ_j (j < order) for input B·Σ c_j τ^j/j! (Van Loan 1978)."""
    import scipy.linalg as sla

    ns, ni = B.shape
    size = ns + order * ni
    E = np.zeros((size, size))
    E[:ns, :ns] = A
    E[:ns, ns : ns + ni] = B
    for j in range(order - 1):
        r0 = ns + j * ni
        E[r0 : r0 + ni, r0 + ni : r0 + 2 * ni] = np.eye(ni)
    X = sla.expm(E * dt)
    Phi = X[:ns, :ns].copy()
    Gam = [X[:ns, ns + j * ni : ns + (j + 1) * ni].copy() for j in range(order)]
    return Phi, Gam
