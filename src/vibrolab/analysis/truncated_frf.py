"""FRF by modal truncation, with the static (residual-flexibility) correction (issue #20).

With the lowest N mass-normalised modes Φ_N (ω_r, ζ_r; proportional damping) the receptance is

    H(ω) ≈ Σ_{r≤N} φ_r φ_rᵀ / (ω_r² − ω² + 2iζ_rω_rω)  +  G,   G = K⁻¹ − Σ_{r≤N} φ_r φ_rᵀ / ω_r²

where G, the residual flexibility, is the static contribution of the discarded modes: each
discarded mode responds quasi-statically, φ_rφ_rᵀ/ω_r², when ω ≪ ω_r (Craig & Kurdila,
*Fundamentals of Structural Dynamics*, 2nd ed., §14.3 "mode-acceleration method"; Ewins,
*Modal Testing*, 2nd ed., §2.10 "residual terms").  Without G the truncated receptance misses
the static flexibility of the discarded modes, an error that does not vanish as ω → 0; with it
the remaining error is of order (ω/ω_{N+1})² and the inertia/damping of the discarded modes.

Inputs (unit forces or unit base displacements, force K_b u + C_b u̇) and outputs (dofs,
points, element deformations) are those of :func:`vibrolab.analysis.frequency.frequency_response`.
K must be non-singular (no rigid-body mode) for the correction.
"""

from __future__ import annotations

import numpy as np

from ..exceptions import ModelError, ParameterError
from ..validation import require_int
from .eigen import real_modes
from .frequency import QUANTITIES, FrequencyResponse, _frequencies, _names, _resolve_inputs, _resolve_outputs, _response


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


def truncated_frequency_response(system, frequency_hz, *, n_modes, inputs=None, outputs=None,
                                 quantity: str = "receptance", static_correction: bool = True) -> FrequencyResponse:
    """FRF of ``system`` from its lowest ``n_modes`` modes, shaped (n_outputs, n_inputs, n_f).

    ``static_correction`` adds the residual flexibility of the discarded modes (see the module
    docstring).  Needs proportional damping (Φᵀ C Φ diagonal on the retained modes)."""
    if quantity not in QUANTITIES:
        raise ParameterError(f"quantity must be one of {list(QUANTITIES)}, got {quantity!r}")
    n_modes = require_int(n_modes, "n_modes", minimum=1, maximum=system.n_dof)
    f = _frequencies(frequency_hz)
    inputs = _names(inputs, system.dofs)
    outputs = _names(outputs, system.dofs)
    B0, B1, base_idx, in_units = _resolve_inputs(system, inputs)
    R, H, out_units = _resolve_outputs(system, outputs)
    w2, phi, _ = real_modes(system, n_modes)
    C = system.damping_matrix
    Cm = phi.T @ (C @ phi)
    diag = np.diag(Cm).copy()
    scale = max(float(np.max(np.abs(Cm))), 1e-300)
    if np.max(np.abs(Cm - np.diag(diag)), initial=0.0) > 1e-8 * scale:
        raise ModelError(f"model {system.name!r}: truncated FRF needs proportional damping "
                         "(C diagonal in the undamped modes)")
    omega = 2.0 * np.pi * f
    Rphi = np.asarray(R @ phi)  # (n_out, N)
    P0, P1 = phi.T @ B0, phi.T @ B1  # (N, n_in)
    den = w2[:, None] - omega[None, :] ** 2 + 1j * diag[:, None] * omega[None, :]  # (N, n_f)
    # Σ_r Rφ_r (φ_rᵀ B0 + iω φ_rᵀ B1) / den_r(ω)
    values = np.einsum("or,ri,rf->oif", Rphi, P0, 1.0 / den) + 1j * omega * np.einsum("or,ri,rf->oif", Rphi, P1,
                                                                                        1.0 / den)
    if static_correction:
        if np.any(w2 <= 0):
            raise ModelError("static_correction: the model has a rigid-body mode (singular stiffness)")
        K = system.stiffness_matrix
        G0 = np.asarray(R @ _static_solve(K, B0)) - Rphi @ (P0 / w2[:, None])
        G1 = np.asarray(R @ _static_solve(K, B1)) - Rphi @ (P1 / w2[:, None]) if np.any(B1) else None
        values = values + G0[:, :, None]
        if G1 is not None:
            values = values + 1j * omega[None, None, :] * G1[:, :, None]
    method = f"modal-truncated-{n_modes}" + ("+static" if static_correction else "")
    return _response(system, f, values, inputs, outputs, quantity, method, base_idx, H, in_units, out_units)

__all__ = ["truncated_frequency_response"]
