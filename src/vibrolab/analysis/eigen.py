"""Real eigen-solvers of K φ = ω² M φ and the structure tests that pick one.

* ``"tridiagonal"`` — M diagonal and K tridiagonal (chains): the symmetric tridiagonal
  T = M^-1/2 K M^-1/2 with ``scipy.linalg.eigh_tridiagonal`` (φ = M^-1/2 v);
* ``"sparse"`` — sparse models when only a few modes are asked for: ``scipy.sparse.linalg.eigsh``
  in shift-invert mode about σ = 0 (a small negative σ when K is singular: rigid-body modes);
* ``"dense"`` — ``scipy.linalg.eigh(K, M)`` (LAPACK ``sygvd``).

Mode shapes are mass-normalised, φᵀ M φ = 1 (Rao, *Mechanical Vibrations*, 6th ed., §6.10,
§6.12); the complex (state-space) modes live in :mod:`vibrolab.analysis.modal`.
"""

from __future__ import annotations

import warnings

import numpy as np

from ..exceptions import ModelError, ParameterError, SolverError

#: Relative size (to the largest |ω²|) under which an eigenvalue counts as a rigid-body mode.
RIGID_TOLERANCE = 1e-13
METHODS = ("auto", "dense", "tridiagonal", "sparse", "state-space")
#: Largest mode-shape matrix (dofs × modes) solved for: 2**25 float64 = 256 MiB; every mode of
#: a 5,792-dof model.  Larger models ask for their lowest modes (the sparse solver).
MAX_MODE_SHAPE_VALUES = 2**25
#: Largest dense (LAPACK) eigensolution, O(n³) in time and 5 n² float64 in memory: measured on
#: the shared 2-core machine, all modes of a dense 2,000-dof model take 3.3 s of CPU and 408 MB,
#: 3,000 dofs 8.4 s and 785 MB, 5,792 dofs 53 s and 2.7 GB.  The cap sits at the old all-modes
#: ceiling of MAX_MODE_SHAPE_VALUES: it stops a dense model asking for a few modes from running
#: minutes (20,000 dofs: ~16 GB), not a minute-long solve somebody asked for.
MAX_DENSE_EIGEN_DOFS = 6000


# ---------------------------------------------------------------------------- structure helpers
def _is_sparse(a) -> bool:
    return hasattr(a, "tocsr") and not isinstance(a, np.ndarray)


def _dense(a) -> np.ndarray:
    return a.toarray() if _is_sparse(a) else np.asarray(a, dtype=float)


_INFO_CACHE: dict = {}


def _structure(a):
    """(lower bandwidth, upper bandwidth) of one matrix, cached per (read-only) array."""
    key = id(a)
    hit = _INFO_CACHE.get(key)
    if hit is not None and hit[0]() is a:
        return hit[1]
    if _is_sparse(a):
        c = a.tocoo()
        mask = c.data != 0
        d = c.col[mask].astype(np.int64) - c.row[mask].astype(np.int64)
        lo, up = (int(max(-d.min(), 0)), int(max(d.max(), 0))) if d.size else (0, 0)
    else:
        a = np.asarray(a)
        lo = up = None
        total = np.count_nonzero(a)  # one pass, no temporary
        n = a.shape[0]
        counts = {0: np.count_nonzero(np.diagonal(a))}
        for p in range(1, min(8, n - 1) + 1):  # narrow bands (chains) resolved from diagonals
            counts[p] = np.count_nonzero(np.diagonal(a, p))
            counts[-p] = np.count_nonzero(np.diagonal(a, -p))
            if sum(counts.values()) == total:
                lo = max([0] + [-k for k, c in counts.items() if k < 0 and c])
                up = max([0] + [k for k, c in counts.items() if k > 0 and c])
                break
        if n == 1 or (lo is None and total == counts[0]):
            lo = up = 0
        if lo is None:
            nz = a != 0
            rows = np.flatnonzero(nz.any(axis=1))
            first = nz[rows].argmax(axis=1)
            last = a.shape[1] - 1 - nz[rows, ::-1].argmax(axis=1)
            lo = int(max((rows - first).max(), 0))
            up = int(max((last - rows).max(), 0))
    try:
        import weakref

        if len(_INFO_CACHE) > 64:
            _INFO_CACHE.clear()
        _INFO_CACHE[key] = (weakref.ref(a), (lo, up))
    except TypeError:  # pragma: no cover - objects without weak references are not cached
        pass
    return lo, up


def bandwidths(*matrices) -> tuple[int, int]:
    """(lower, upper) bandwidth of the union of the sparsity patterns of ``matrices``."""
    lo = up = 0
    for a in matrices:
        if a is None:
            continue
        l, u = _structure(a)
        lo, up = max(lo, l), max(up, u)
    return lo, up


def is_diagonal(a) -> bool:
    lo, up = bandwidths(a)
    return lo == 0 and up == 0


def is_symmetric(a, rtol: float = 1e-12) -> bool:
    key = (id(a), rtol)
    hit = _INFO_CACHE.get(key)
    if hit is not None and hit[0]() is a:
        return hit[1]
    result = _is_symmetric(a, rtol)
    try:
        import weakref

        if len(_INFO_CACHE) > 64:
            _INFO_CACHE.clear()
        _INFO_CACHE[key] = (weakref.ref(a), result)
    except TypeError:  # pragma: no cover
        pass
    return result


def _is_symmetric(a, rtol: float) -> bool:
    if _is_sparse(a):
        d = abs(a - a.T)
        scale = abs(a).max() if a.nnz else 0.0
        return (d.max() if d.nnz else 0.0) <= rtol * max(scale, 1e-300)
    a = np.asarray(a)
    lo, up = _structure(a)
    if lo != up:
        return False
    n = a.shape[0]
    if lo < n // 8:  # banded: compare the diagonals pairwise
        scale = max(max(np.abs(np.diagonal(a, k)).max(initial=0.0) for k in range(-lo, lo + 1)), 1e-300)
        return all(np.abs(np.diagonal(a, k) - np.diagonal(a, -k)).max(initial=0.0) <= rtol * scale for k in range(1, lo + 1))
    return bool(np.abs(a - a.T).max(initial=0.0) <= rtol * max(np.abs(a).max(initial=0.0), 1e-300))


# ---------------------------------------------------------------------------- real eigen-solvers
def _check_mass(system) -> None:
    M = system.mass_matrix
    diag = M.diagonal() if _is_sparse(M) else np.diag(M)
    if np.any(diag <= 0):
        i = int(np.flatnonzero(diag <= 0)[0])
        raise ModelError(
            f"model {system.name!r}: mass matrix must be positive definite; dof {system.dofs[i]!r} "
            f"has mass {diag[i]:g}"
        )


def _eig_tridiagonal(M, K, n_modes):
    """K tridiagonal, M diagonal: T = D^-1/2 K D^-1/2 stays tridiagonal (D = diag M)."""
    from scipy.linalg import eigh_tridiagonal

    if _is_sparse(K):
        diag_k = K.diagonal()
        off_k = K.diagonal(1)
    else:
        diag_k = np.diag(K).copy()
        off_k = np.diag(K, 1).copy()
    m = M.diagonal() if _is_sparse(M) else np.diag(M)
    s = 1.0 / np.sqrt(m)
    d = diag_k * s * s
    e = off_k * s[:-1] * s[1:]
    n = len(d)
    if n == 1:
        return np.array([d[0]]), np.array([[s[0]]])
    if n_modes is None or n_modes >= n:
        w2, v = eigh_tridiagonal(d, e)
    else:
        w2, v = eigh_tridiagonal(d, e, select="i", select_range=(0, n_modes - 1))
    v *= s[:, None]
    return w2, v


def _eig_dense(M, K, n_modes):
    from scipy.linalg import LinAlgError, eigh

    Md, Kd = _dense(M), _dense(K)
    n = Md.shape[0]
    try:
        if n_modes is None or n_modes >= n:
            return eigh(Kd, Md)
        return eigh(Kd, Md, subset_by_index=(0, n_modes - 1))
    except LinAlgError as exc:
        raise ModelError(f"mass matrix is not positive definite ({exc})") from None


def _symmetric_lu(A):
    """SuperLU factor of a symmetric sparse matrix with a symmetric fill-reducing ordering
    (minimum degree on A + Aᵀ, diagonal pivots): for FE stiffness matrices this
    has about 20–40 % less fill than the COLAMD column ordering eigsh uses by default, and each
    solve is cheaper (SuperLU Users' Guide, §2.5 "Permutations for sparsity")."""
    from scipy.sparse.linalg import splu

    return splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})


def _eig_sparse(M, K, n_modes, *, keep_factor=False):
    """First ``n_modes`` modes by ARPACK shift-invert about σ = 0 (Lehoucq, Sorensen & Yang,
    *ARPACK Users' Guide*, SIAM 1998, §3.3); σ < 0 when K is singular (rigid-body modes).
    With ``keep_factor`` also returns the solve x = K⁻¹ b of the σ = 0 factor (None when K is
    singular), which the static correction of truncated responses reuses."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import LinearOperator, eigsh

    Ks = sp.csc_matrix(K)
    Ms = sp.csc_matrix(M)
    n = Ks.shape[0]
    k = min(n_modes, n - 1)
    scale = float(np.max(np.abs(Ks.diagonal() / Ms.diagonal())))
    v0 = np.random.default_rng(12345).standard_normal(n)  # reproducible start vector
    solve = None
    try:
        lu = _symmetric_lu(Ks)
        x = lu.solve(v0)
        # normwise backward error (Higham, *Accuracy and Stability*, 2nd ed., §7.1): diagonal
        # pivoting is stable for a positive-definite K; anything else falls back to eigsh's own
        r = np.abs(Ks @ x - v0).max()
        if np.all(np.isfinite(x)) and r <= 1e-10 * (abs(Ks).sum(axis=1).max() * np.abs(x).max() + np.abs(v0).max()):
            solve = lu.solve
    except RuntimeError:  # exactly singular: rigid-body modes
        pass
    w2 = None
    if solve is not None:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                w2, v = eigsh(Ks, k=k, M=Ms, sigma=0.0, which="LM", v0=v0,
                              OPinv=LinearOperator(Ks.shape, matvec=solve, dtype=float))
        except RuntimeError:  # pragma: no cover - ARPACK did not converge: the plain path below
            solve = None
    if w2 is None:
        for sigma in (0.0, -1e-9 * scale, -1e-6 * scale):
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    w2, v = eigsh(Ks, k=k, M=Ms, sigma=sigma, which="LM", v0=v0)
                break
            except RuntimeError:  # "Factor is exactly singular": rigid-body modes, shift below 0
                continue
        else:  # pragma: no cover - a positive-definite M always works with a negative shift
            raise SolverError("eigsh shift-invert failed for every shift tried")
    order = np.argsort(w2)
    w2, v = w2[order], v[:, order]
    # ARPACK returns M-orthonormal vectors for the generalised problem; renormalise to be exact.
    mm = np.einsum("ij,ij->j", v, Ms @ v)
    if keep_factor:
        return w2, v / np.sqrt(mm), solve
    return w2, v / np.sqrt(mm)


def choose_method(system, n_modes=None) -> str:
    """The fastest exact real eigen-solver for the model's structure."""
    M, K = system.mass_matrix, system.stiffness_matrix
    n = system.n_dof
    if n > 2 and is_diagonal(M):
        lo, up = bandwidths(K)
        if lo <= 1 and up <= 1 and is_symmetric(K):
            if n_modes is None or not _is_sparse(K) or n_modes > n // 50:
                return "tridiagonal"
            return "sparse"
    if _is_sparse(K) and n_modes is not None and n_modes < n // 10 and n > 200:
        return "sparse"
    return "dense"


def real_modes(system, n_modes=None, method="auto", *, return_peak=False):
    """(ω² (n_modes,), mass-normalised Φ (n_dof, n_modes), method used); ascending ω².
    ``return_peak`` appends max|φ| per mode."""
    _check_mass(system)
    from ..validation import require_size

    n = system.n_dof
    count = n * (n if n_modes is None else min(int(n_modes), n))
    require_size(count, "n_modes", MAX_MODE_SHAPE_VALUES, where=f"model {system.name!r} ({n:,} dofs)",
                 what=f"mode-shape values ({'all' if n_modes is None else n_modes} modes × {n:,} dofs)")
    M, K = system.mass_matrix, system.stiffness_matrix
    if not is_symmetric(M) or not is_symmetric(K):
        raise ModelError(f"model {system.name!r}: mass and stiffness matrices must be symmetric")
    if method == "auto":
        method = choose_method(system, n_modes)
    if method == "tridiagonal":
        if not is_diagonal(M) or max(bandwidths(K)) > 1:
            raise ParameterError(f"method='tridiagonal' needs a diagonal M and tridiagonal K (model {system.name!r})")
        w2, phi = _eig_tridiagonal(M, K, n_modes)
    elif method == "sparse":
        if n_modes is None or n_modes >= system.n_dof - 1:
            raise ParameterError(f"method='sparse' needs n_modes < n_dof - 1, got n_modes={n_modes}")
        w2, phi = _eig_sparse(M, K, n_modes)
    elif method in ("dense", "state-space"):
        require_size(n, "a dense eigensolution", MAX_DENSE_EIGEN_DOFS, what="dofs", where=f"model {system.name!r}",
                     cost=f"{MAX_DENSE_EIGEN_DOFS:,} dofs take ~1 min and ~3 GB; a sparse model asking for fewer "
                          "than n/10 modes uses the sparse solver")
        w2, phi = _eig_dense(M, K, n_modes)
        method = "dense"
    else:
        raise ParameterError(f"method must be one of {METHODS}, got {method!r}")
    from ._conditioning import refine_low_modes  # stiff/soft contrasts (issue #15 item 10)

    w2, phi = refine_low_modes(M, K, w2, phi, system.name)
    phi, peak = _sign_normalise(np.asarray(phi, dtype=float), return_peak=True)
    if return_peak:
        return np.asarray(w2, dtype=float), phi, method, peak
    return np.asarray(w2, dtype=float), phi, method


def _sign_normalise(phi, return_peak=False):
    """Make the largest-magnitude component of each column positive (deterministic signs;
    a tie between +a and −a keeps +a), in place, without temporary n×n arrays.  With
    ``return_peak`` also return max|φ| per column."""
    if phi.size == 0:
        return (phi, np.ones(phi.shape[1])) if return_peak else phi
    mx, mn = phi.max(axis=0), phi.min(axis=0)
    flip = -mn > mx
    phi *= np.where(flip, -1.0, 1.0)
    if return_peak:
        return phi, np.where(flip, -mn, mx)
    return phi


def _rigid_threshold(system, w2) -> float:
    M, K = system.mass_matrix, system.stiffness_matrix
    dk = np.abs(K.diagonal() if _is_sparse(K) else np.diag(K))
    dm = np.abs(M.diagonal() if _is_sparse(M) else np.diag(M))
    scale = max(float(np.max(dk / dm)), float(np.max(np.abs(w2))) if len(w2) else 0.0, 1e-300)
    return RIGID_TOLERANCE * scale


def operator(a):
    """``a`` for matrix products: CSR when sparse or narrowly banded (chains, lumped masses)."""
    if _is_sparse(a):
        return a.tocsr()
    a = np.asarray(a, dtype=float)
    n = a.shape[0]
    lo, up = _structure(a)
    if n > 20 and lo + up + 1 < n // 10:
        import scipy.sparse as sp

        offsets = list(range(-lo, up + 1))
        return sp.diags([np.diagonal(a, k) for k in offsets], offsets, shape=a.shape, format="csr")
    return a


def modal_damping(system, phi, *, M=None, C=None):
    """(d, proportional): d_r = φ_rᵀ C φ_r and whether C φ_r = d_r M φ_r for every mode given
    (then Φᵀ C Φ = diag(d) = diag(2 ζ_r ω_r) for mass-normalised Φ: the damping is diagonal in
    the real modes, Caughey & O'Kelly 1965).  The residual test costs O(nnz(C) · n_modes)."""
    C = operator(system.damping_matrix) if C is None else C
    n_m = phi.shape[1]
    if (_is_sparse(C) and C.nnz == 0) or (not _is_sparse(C) and not np.any(C)):
        return np.zeros(n_m), True
    if not is_symmetric(C, rtol=1e-10):
        return np.zeros(n_m), False
    M = operator(system.mass_matrix) if M is None else M
    CP = np.asarray(C @ phi)
    d = np.einsum("ij,ij->j", phi, CP)
    resid = CP - np.asarray(M @ phi) * d
    scale = max(np.abs(CP).max(initial=0.0), 1e-300)
    return d, bool(np.abs(resid).max(initial=0.0) <= 1e-8 * scale)


# ---------------------------------------------------------------------------- state-space form
def symmetric_state_matrix(M, K, C):
    """(A, L) with M = L Lᵀ and A = [[0, I], [−L⁻¹KL⁻ᵀ, −L⁻¹CL⁻ᵀ]], the first-order form in
    p = Lᵀ q (Meirovitch, *Fundamentals of Vibrations*, §7.16).  The scaling keeps the standard
    eigenproblem well conditioned (LAPACK geev, about 3× faster than QZ on the pencil); a
    displacement shape is recovered as q = L⁻ᵀ p.  Raises numpy's LinAlgError when M is not
    positive definite."""
    from scipy.linalg import cholesky, solve_triangular

    n = M.shape[0]
    L = cholesky(M, lower=True)

    def sym(X):  # L⁻¹ X L⁻ᵀ
        return solve_triangular(L, solve_triangular(L, X, lower=True).T, lower=True).T

    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -sym(K)
    A[n:, n:] = -sym(C)
    return A, L
