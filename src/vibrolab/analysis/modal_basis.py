"""A truncated modal basis for large models: the lowest N modes, their modal damping and a
reusable static solve x = K⁻¹ b (issue #20).

Truncated responses of a big sparse model (:func:`~vibrolab.analysis.truncated_frf.truncated_frequency_response`,
:func:`~vibrolab.analysis.truncated_time.truncated_time_response`) all start from the same
three things: Φ_N, ω_r² and d_r = φ_rᵀ C φ_r = 2ζ_rω_r (proportional damping: Φᵀ C Φ diagonal,
Caughey & O'Kelly 1965), and, for the static (residual-flexibility) correction, solves with K.
The sparse shift-invert eigen-solver factors K anyway (σ = 0), so the basis keeps that factor
and the correction costs a back-substitution, not a second factorisation.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..exceptions import ModelError
from ..validation import require_int

__all__ = ["ModalBasis", "modal_basis", "resolve_basis"]


@dataclass(frozen=True)
class ModalBasis:
    """The lowest ``n_modes`` real modes of ``system``: ``omega2`` (rad²/s²), mass-normalised
    ``shapes`` (n_dof, n_modes), ``damping`` d_r = φ_rᵀ C φ_r (1/s), the eigen-solver used."""

    system: object
    omega2: np.ndarray
    shapes: np.ndarray
    damping: np.ndarray
    proportional: bool
    method: str
    _solve: object = field(default=None, repr=False, compare=False)

    @property
    def n_modes(self) -> int:
        return int(self.omega2.size)

    @property
    def natural_frequencies_hz(self) -> np.ndarray:
        return np.sqrt(np.clip(self.omega2, 0.0, None)) / (2 * np.pi)

    def require_proportional(self, what: str) -> None:
        if not self.proportional:
            raise ModelError(f"model {self.system.name!r}: {what} needs proportional damping "
                             "(C diagonal in the undamped modes)")

    def static_solve(self, B) -> np.ndarray:
        """K⁻¹ B (B: (n_dof,) or (n_dof, m)), from the eigen-solver's factor when it kept one."""
        B = np.asarray(B, dtype=float)
        if np.any(self.omega2 <= 0):
            raise ModelError("static_correction: the model has a rigid-body mode (singular stiffness)")
        if self._solve is None:
            return _static_solve(self.system.stiffness_matrix, B)
        if B.ndim == 1:
            return self._solve(B)
        return np.column_stack([self._solve(np.ascontiguousarray(B[:, j])) for j in range(B.shape[1])]) \
            if B.shape[1] else np.zeros_like(B)

    def residual_flexibility(self, rows, B) -> np.ndarray:
        """G = R (K⁻¹ − Φ Λ⁻¹ Φᵀ) B for output rows R (sparse or dense, n_out × n_dof) and
        inputs B (n_dof × n_in): the static contribution of the discarded modes (Craig &
        Kurdila, *Fundamentals of Structural Dynamics*, 2nd ed., §14.3)."""
        B = np.asarray(B, dtype=float)
        RP = np.asarray(rows @ self.shapes)
        return np.asarray(rows @ self.static_solve(B)) - RP @ ((self.shapes.T @ B) / self.omega2[:, None])


def _static_solve(K, B):
    """K⁻¹ B for dense or sparse K (a singular K raises ModelError)."""
    import scipy.linalg as sla
    import scipy.sparse as sp

    try:
        if sp.issparse(K):
            from scipy.sparse.linalg import splu

            X = splu(sp.csc_matrix(K)).solve(np.asarray(B, dtype=float))
        else:
            X = sla.solve(np.asarray(K, dtype=float), B, assume_a="sym")
    except (np.linalg.LinAlgError, RuntimeError) as exc:
        raise ModelError(f"static_correction: the stiffness matrix is singular (a rigid-body mode?): {exc}") from None
    if not np.all(np.isfinite(X)):
        raise ModelError("static_correction: the stiffness matrix is singular (a rigid-body mode?)")
    return X


def modal_basis(system, n_modes, *, method: str = "auto") -> ModalBasis:
    """The lowest ``n_modes`` modes of ``system`` as a :class:`ModalBasis` (sparse shift-invert
    for big sparse models, keeping the factor of K; otherwise
    :func:`~vibrolab.analysis.eigen.real_modes`)."""
    from .eigen import _check_mass, _eig_sparse, _sign_normalise, choose_method, is_symmetric, real_modes

    n_modes = require_int(n_modes, "n_modes", minimum=1, maximum=system.n_dof)
    solve = None
    chosen = choose_method(system, n_modes) if method == "auto" else method
    if chosen == "sparse" and n_modes < system.n_dof - 1:
        _check_mass(system)
        M, K = system.mass_matrix, system.stiffness_matrix
        if not is_symmetric(M) or not is_symmetric(K):
            raise ModelError(f"model {system.name!r}: mass and stiffness matrices must be symmetric")
        w2, phi, solve = _eig_sparse(M, K, n_modes, keep_factor=True)
        phi = _sign_normalise(np.asarray(phi, dtype=float))
    else:
        w2, phi, chosen = real_modes(system, n_modes, method=method)
    w2 = np.asarray(w2, dtype=float)
    d, proportional = _retained_damping(system, phi)
    return ModalBasis(system, w2, phi, d, proportional, chosen, solve)


def resolve_basis(system, n_modes, basis, what: str) -> ModalBasis:
    """``basis`` checked against ``system`` (or computed from ``n_modes``), with proportional
    damping required for ``what``."""
    from ..exceptions import ParameterError

    if basis is None:
        if n_modes is None:
            raise ParameterError("n_modes: required (the number of modes kept) unless a basis is given")
        basis = modal_basis(system, n_modes)
    elif basis.system is not system:
        raise ParameterError("basis: computed for another model; build it from this system")
    basis.require_proportional(what)
    return basis


def _retained_damping(system, phi):
    """(diag Φᵀ C Φ, whether Φᵀ C Φ is diagonal to 1e-8 of its largest entry): the retained
    modal equations decouple exactly when it is (Caughey & O'Kelly 1965)."""
    from .eigen import operator

    Cm = phi.T @ np.asarray(operator(system.damping_matrix) @ phi)
    d = np.diag(Cm).copy()
    scale = max(float(np.max(np.abs(Cm), initial=0.0)), 1e-300)
    return d, bool(np.max(np.abs(Cm - np.diag(d)), initial=0.0) <= 1e-8 * scale)
