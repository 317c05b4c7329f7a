"""Exact solvers for the frequency-response equations, one per model structure.

Every path solves, for each circular frequency ω and each input column,

    Z(ω) x = b0 + iω b1,     Z(ω) = K − ω² M + iω C

(the Fourier transform of M q'' + C q' + K q = F + K_b u + C_b u'; Ewins, *Modal Testing*,
2nd ed., §2.3; Rao §6.14) and returns the outputs y = R x, shaped (n_out, n_in, n_f).
``b1`` is non-zero only for base inputs (the C_b u' term).

* :func:`solve_dense` — the reference: LAPACK ``zgesv`` (dense LU with partial pivoting)
  per frequency, Z(ω) assembled in place in one buffer.
* :func:`solve_tridiagonal` — chains: LAPACK ``zgtsv`` (tridiagonal elimination with
  partial pivoting, O(n) per frequency) with Z's diagonals built for all frequencies at once.
* :func:`solve_banded_loop` — LAPACK ``gbsv`` per frequency (``scipy.linalg.solve_banded``)
  for moderately wide bands.
* :func:`solve_sparse` — SuperLU (``scipy.sparse.linalg.splu``) per frequency.
* :func:`solve_modal` — modal superposition with all modes of a proportionally damped model,
  x = Φ diag(1/(ω_r² − ω² + iω d_r)) Φᵀ b (Ewins §2.3.3; Chopra §12.4), exact when every mode
  is kept.
* :func:`solve_modal_lowrank` — real modes plus a Woodbury correction for a few
  non-proportional dashpots C = C_p + G diag(c) Gᵀ:
  (Λ + U S Uᵀ)⁻¹ = Λ⁻¹ − Λ⁻¹ U (I + S Uᵀ Λ⁻¹ U)⁻¹ S Uᵀ Λ⁻¹ with U = Φᵀ G, S = iω diag(c)
  (Woodbury identity; Golub & Van Loan §2.1.4; Hager, *SIAM Review* 31 (1989) 221).
"""

from __future__ import annotations

import numpy as np

from ..exceptions import SolverError

#: Target size of the per-chunk work arrays (bytes).
CHUNK_BYTES = 64 * 2**20
#: Up to this many dofs the dense path solves a chunk of frequencies in one batched call.
BATCHED_MAX_DOFS = 16


def _chunks(n_f: int, bytes_per_frequency: int):
    step = max(1, min(n_f, CHUNK_BYTES // max(bytes_per_frequency, 1)))
    for start in range(0, n_f, step):
        yield slice(start, min(n_f, start + step))


def _apply_outputs(R, X):
    """R (n_out, n) sparse or dense applied to X (n, n_f, n_in) → (n_out, n_in, n_f).
    Plain dof outputs (rows of R that pick one dof) are gathered instead of multiplied."""
    n, n_f, n_in = X.shape
    if hasattr(R, "indptr") and R.nnz == R.shape[0] and np.all(np.diff(R.indptr) == 1) and np.all(R.data == 1.0):
        return X[R.indices].transpose(0, 2, 1)
    Y = R @ X.reshape(n, n_f * n_in)
    return np.asarray(Y).reshape(-1, n_f, n_in).transpose(0, 2, 1)


def _singular(omega, bad, why=""):
    f = float(omega[bad][0]) / (2 * np.pi)
    raise SolverError(
        f"frequency {f:g} Hz: the dynamic stiffness K − ω²M + iωC is singular "
        f"(an undamped resonance or a rigid-body mode at 0 Hz){why}; move the frequency or add damping"
    )


# ---------------------------------------------------------------------------- dense reference
def solve_dense(M, C, K, B0, B1, R, omega):
    """Reference path: LAPACK ``zgesv`` (LU with partial pivoting) per frequency on the dense
    Z(ω), assembled in place into one preallocated Fortran-ordered buffer (no n×n temporaries
    per frequency)."""
    from scipy.linalg.lapack import zgesv

    M, C, K = (np.asarray(a.toarray() if hasattr(a, "toarray") else a, dtype=float) for a in (M, C, K))
    n = M.shape[0]
    n_in = B0.shape[1]
    if n <= BATCHED_MAX_DOFS:
        return _apply_outputs(R, _solve_dense_batched(M, C, K, B0, B1, omega))
    Mt, Ct, Kt = (np.ascontiguousarray(a.T) for a in (M, C, K))
    Zt = np.empty((n, n), dtype=complex)  # C-ordered Zᵀ = Fortran-ordered Z
    Zr, Zi = Zt.real, Zt.imag
    tmp = np.empty((n, n))
    has_b1 = bool(np.any(B1))
    X = np.empty((n, len(omega), n_in), dtype=complex)
    for i, w in enumerate(omega):
        np.multiply(Mt, -w * w, out=tmp)
        tmp += Kt
        Zr[...] = tmp
        np.multiply(Ct, w, out=Zi)
        rhs = (B0 + 1j * w * B1) if has_b1 else B0.astype(complex)
        _, _, x, info = zgesv(Zt.T, rhs, overwrite_a=1, overwrite_b=1)
        if info != 0:
            _singular(omega, np.arange(len(omega)) == i)
        X[:, i, :] = x
    return _apply_outputs(R, X)


def _solve_dense_batched(M, C, K, B0, B1, omega):
    """X (n, n_f, n_in) for a small model: Z(ω) for a chunk of frequencies at once and one
    batched LAPACK ``gesv`` call over the chunk (``numpy.linalg.solve``), instead of a Python
    loop per frequency (7 µs each: a million frequencies took 7 s).  A singular chunk is
    solved again one frequency at a time to name the first singular frequency."""
    n, n_in = B0.shape
    X = np.empty((n, len(omega), n_in), dtype=complex)
    for sl in _chunks(len(omega), 16 * n * (n + 2 * n_in)):
        w = omega[sl][:, None, None]
        Z = K - w * w * M + 1j * w * C
        rhs = B0 + 1j * w * B1
        try:
            X[:, sl, :] = np.linalg.solve(Z, rhs).transpose(1, 0, 2)
        except np.linalg.LinAlgError:
            for i in range(Z.shape[0]):
                try:
                    X[:, sl.start + i, :] = np.linalg.solve(Z[i], rhs[i])
                except np.linalg.LinAlgError:
                    _singular(omega, np.arange(len(omega)) == sl.start + i)
    return X


# ---------------------------------------------------------------------------- banded storage
def band_rows(A, kl: int, ku: int) -> np.ndarray:
    """Row storage S[r, t] = A[r, r − kl + t], t = 0..kl+ku (zero outside the matrix)."""
    n = A.shape[0]
    S = np.zeros((n, kl + ku + 1))
    if hasattr(A, "tocoo"):
        c = A.tocoo()
        t = c.col - c.row + kl
        ok = (t >= 0) & (t <= kl + ku)
        np.add.at(S, (c.row[ok], t[ok]), c.data[ok])
        return S
    A = np.asarray(A, dtype=float)
    for off in range(-kl, ku + 1):
        d = np.diagonal(A, off)
        if off >= 0:
            S[: n - off, kl + off] = d
        else:
            S[-off:, kl + off] = d
    return S


def solve_tridiagonal(M, C, K, B0, B1, R, omega):
    """Tridiagonal Z(ω): LAPACK ``zgtsv`` (Gaussian elimination with partial pivoting, O(n)
    per frequency; Anderson et al., *LAPACK Users' Guide*, 3rd ed.) called directly and in
    place, with the three diagonals of Z for every frequency built in one vectorised step."""
    from scipy.linalg.lapack import zgtsv

    n = K.shape[0]
    if n == 1:  # zgtsv needs off-diagonals; one dof is a scalar division (issue 14 campaign find)
        return solve_dense(M, C, K, B0, B1, R, omega)
    Mr, Cr, Kr = band_rows(M, 1, 1), band_rows(C, 1, 1), band_rows(K, 1, 1)
    n_in = B0.shape[1]
    has_b1 = bool(np.any(B1))
    out = np.empty((R.shape[0], n_in, len(omega)), dtype=complex)

    def diagonal(t, rows, w2, iw):  # Z[r, r − 1 + t] for all frequencies: (F, len(rows))
        k, m, c = Kr[rows, t], Mr[rows, t], Cr[rows, t]
        zf = np.empty((len(w2), len(k), 2))  # real/imag interleaved, viewed as complex below
        if np.any(m):
            np.subtract(k[None, :], w2[:, None] * m[None, :], out=zf[..., 0])
        else:
            zf[..., 0] = k[None, :]
        if np.any(c):
            np.multiply(iw.imag[:, None], c[None, :], out=zf[..., 1])
        else:
            zf[..., 1] = 0.0
        return zf.view(complex)[..., 0]

    for sl in _chunks(len(omega), 16 * n * (4 + 2 * n_in)):
        w = omega[sl]
        F = len(w)
        iw = 1j * w
        w2 = w**2
        d = diagonal(1, slice(0, n), w2, iw)
        dl = diagonal(0, slice(1, n), w2, iw)
        du = diagonal(2, slice(0, n - 1), w2, iw)
        X = np.empty((F, n_in, n), dtype=complex)  # X[i].T is a Fortran-ordered (n, n_in) block
        X[:] = B0.T[None]
        if has_b1:
            X += iw[:, None, None] * B1.T[None]
        for i in range(F):
            info = zgtsv(dl[i], d[i], du[i], X[i].T, 1, 1, 1, 1)[-1]  # solves in place in X[i]
            if info != 0:
                _singular(w, np.arange(F) == i)
        out[:, :, sl] = _apply_outputs(R, X.transpose(2, 0, 1))
    if not np.all(np.isfinite(out)):
        _singular(omega, ~np.isfinite(out).all(axis=(0, 1)))
    return out


def solve_banded_loop(M, C, K, kl, ku, B0, B1, R, omega):
    """LAPACK ``gbsv`` per frequency (``scipy.linalg.solve_banded``)."""
    from scipy.linalg import LinAlgError, solve_banded

    n = K.shape[0]

    def lapack_band(A):  # ab[ku + i − j, j] = A[i, j]
        S = band_rows(A, kl, ku)  # S[r, t] = A[r, r − kl + t]
        ab = np.zeros((kl + ku + 1, n))
        for t in range(kl + ku + 1):
            off = t - kl  # column = row + off
            rows = np.arange(max(0, -off), min(n, n - off))
            ab[ku - off, rows + off] = S[rows, t]
        return ab

    Mb, Cb, Kb = lapack_band(M), lapack_band(C), lapack_band(K)
    n_in = B0.shape[1]
    X = np.empty((n, len(omega), n_in), dtype=complex)
    for i, w in enumerate(omega):
        ab = Kb - w * w * Mb + 1j * w * Cb
        b = B0 + 1j * w * B1
        try:
            X[:, i, :] = solve_banded((kl, ku), ab, b, check_finite=False)
        except (LinAlgError, ValueError):
            _singular(omega, np.arange(len(omega)) == i)
    return _apply_outputs(R, X)


# ---------------------------------------------------------------------------- sparse
def solve_sparse(M, C, K, B0, B1, R, omega):
    """SuperLU factorisation per frequency."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import splu

    M, C, K = (sp.csc_matrix(a) for a in (M, C, K))
    n = K.shape[0]
    X = np.empty((n, len(omega), B0.shape[1]), dtype=complex)
    for i, w in enumerate(omega):
        Z = (K - (w * w) * M + (1j * w) * C).tocsc()
        try:
            X[:, i, :] = splu(Z).solve(B0 + 1j * w * B1)
        except RuntimeError:
            _singular(omega, np.arange(len(omega)) == i)
    return _apply_outputs(R, X)


# ---------------------------------------------------------------------------- modal paths
def _real_times_complex(A, G):
    """A (real, p×m) @ G (complex, m×f) with two real GEMMs instead of one complex one."""
    G = np.ascontiguousarray(G)
    return (A @ G.view(np.float64).reshape(G.shape[0], -1)).view(np.complex128).reshape(A.shape[0], G.shape[1])


def _modal_denominators(w2, d, omega):
    lam = w2[:, None] - (omega**2)[None, :] + 1j * omega[None, :] * d[:, None]
    bad = lam == 0
    if bad.any():
        _singular(omega, bad.any(axis=0))
    return 1.0 / lam


def solve_modal(phi, w2, d, B0, B1, R, omega):
    """Modal superposition with all (mass-normalised) modes; ``d`` = diag(Φᵀ C Φ)."""
    A = np.asarray(R @ phi)  # (n_out, n_m)
    b0 = phi.T @ B0
    b1 = phi.T @ B1
    G = _modal_denominators(w2, d, omega)  # (n_m, n_f)
    n_in = B0.shape[1]
    out = np.empty((A.shape[0], n_in, len(omega)), dtype=complex)
    Giw = None
    for i in range(n_in):
        out[:, i, :] = _real_times_complex(A * b0[:, i], G)
        if np.any(b1[:, i]):
            if Giw is None:
                Giw = G * (1j * omega)[None, :]
            out[:, i, :] += _real_times_complex(A * b1[:, i], Giw)
    return out


def solve_modal_lowrank(phi, w2, d, Gd, cvals, B0, B1, R, omega):
    """Real modes of (K, M, C_p) plus a Woodbury correction for C − C_p = Gd diag(c) Gdᵀ."""
    A = np.asarray(R @ phi)
    U = phi.T @ Gd  # (n_m, r)
    r = U.shape[1]
    b0 = phi.T @ B0
    b1 = phi.T @ B1
    n_in = B0.shape[1]
    G = _modal_denominators(w2, d, omega)  # (n_m, n_f)
    iw = 1j * omega
    # P(ω) = Uᵀ Λ⁻¹ U  → (n_f, r, r)
    UU = (U[:, :, None] * U[:, None, :]).reshape(U.shape[0], r * r)
    P = _real_times_complex(UU.T, G).T.reshape(len(omega), r, r)
    Mw = np.eye(r)[None] + (iw[:, None, None] * cvals[None, :, None]) * P  # I + S P
    out = np.empty((A.shape[0], n_in, len(omega)), dtype=complex)
    for i in range(n_in):
        bt = b0[:, i][:, None] + (iw[None, :] * b1[:, i][:, None] if np.any(b1[:, i]) else 0.0)
        wv = G * bt  # Λ⁻¹ b  (n_m, n_f)
        s = (U.T @ wv).T  # (n_f, r)
        rhs = (iw[:, None] * cvals[None, :]) * s  # S s
        try:
            z = np.linalg.solve(Mw, rhs[:, :, None])[:, :, 0]  # (n_f, r)
        except np.linalg.LinAlgError:
            _singular(omega, np.ones(len(omega), bool), " (low-rank correction)")
        qm = wv - G * (U @ z.T)
        out[:, i, :] = _real_times_complex(A, qm)
    return out


# ---------------------------------------------------------------------------- state-space modes
def solve_state_space(M, C, K, B0, B1, R, omega):
    """Complex-mode superposition for any (non-proportional, non-symmetric) damping.

    With M = L Lᵀ and q = L⁻ᵀ p, the first-order form y' = A y + [0; L⁻¹ f] with
    A = [[0, I], [−L⁻¹KL⁻ᵀ, −L⁻¹CL⁻ᵀ]] is diagonalised once, A = V Λ V⁻¹, so that
    (iωI − A)⁻¹ = V diag(1/(iω − λ_r)) V⁻¹ at every frequency (Meirovitch, *Fundamentals of
    Vibrations*, §7.16; Ewins §2.5 for the non-proportional FRF).  Exact when A is
    diagonalisable; the caller checks it against the dense solve at a few frequencies."""
    from scipy.linalg import eig, lu_factor, lu_solve, solve_triangular

    from .eigen import symmetric_state_matrix

    M, C, K = (np.asarray(a.toarray() if hasattr(a, "toarray") else a, dtype=float) for a in (M, C, K))
    n = M.shape[0]
    A, L = symmetric_state_matrix(M, K, C)
    lam, V = eig(A, overwrite_a=True, check_finite=False)
    lu = lu_factor(V, check_finite=False)
    top = solve_triangular(L, V[:n], lower=True, trans="T")  # q = L⁻ᵀ p
    A_out = np.asarray(R @ top)  # (n_out, 2n)
    forcing = np.zeros((2 * n, B0.shape[1]))

    def modal_force(B):
        forcing[n:] = solve_triangular(L, B, lower=True)
        return lu_solve(lu, forcing.astype(complex), check_finite=False)  # V⁻¹ [0; L⁻¹ B]

    G0 = modal_force(B0)
    G1 = modal_force(B1) if np.any(B1) else None
    iw = 1j * omega
    D = 1.0 / (iw[None, :] - lam[:, None])  # (2n, n_f)
    if not np.all(np.isfinite(D)):
        _singular(omega, ~np.isfinite(D).all(axis=0))
    out = np.empty((A_out.shape[0], B0.shape[1], len(omega)), dtype=complex)
    for i in range(B0.shape[1]):
        out[:, i, :] = (A_out * G0[:, i]) @ D
        if G1 is not None and np.any(G1[:, i]):
            out[:, i, :] += (A_out * G1[:, i]) @ (D * iw[None, :])
    return out
