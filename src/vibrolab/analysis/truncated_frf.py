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

from ..exceptions import ParameterError
from .frequency import (QUANTITIES, FrequencyResponse, _frequencies, _names, _resolve_inputs, _resolve_outputs,
                        _response, require_result_size)


def truncated_frequency_response(system, frequency_hz, *, n_modes=None, inputs=None, outputs=None,
                                 quantity: str = "receptance", static_correction: bool = True,
                                 basis=None) -> FrequencyResponse:
    """FRF of ``system`` by modal superposition on its lowest ``n_modes`` modes, with the static
    (residual-flexibility) correction for the modes left out.

    Parameters
    ----------
    system : System
        A model with proportional damping (Φᵀ C Φ diagonal on the retained modes) and, for the
        correction, a non-singular stiffness matrix (no rigid-body mode).  Dense or sparse.
    frequency_hz : array_like
        Frequencies (Hz), shape (n_f,).
    n_modes : int, optional
        Number of modes kept (1 … n_dof).  Needed unless ``basis`` is given.
    inputs, outputs : str or sequence of str, optional
        Input dofs (unit forces) or base inputs (unit base displacement, force K_b u + C_b u̇),
        and output dofs, points or element deformations, as in
        :func:`vibrolab.frequency_response`.  Default: every dof.  Only the output rows are
        formed (R Φ, n_out × N), so 10 outputs of a 100,000-dof model cost 10 × N numbers.
    quantity : {"receptance", "mobility", "accelerance"}
        Displacement, velocity or acceleration per input (×(iω)⁰, ¹, ²).
    static_correction : bool
        Add the residual flexibility G of the discarded modes (default True).
    basis : ModalBasis, optional
        Modes computed once by :func:`vibrolab.analysis.modal_basis.modal_basis` (and the
        factor of K they kept), for many FRFs of one big model.

    Returns
    -------
    FrequencyResponse
        ``values`` shaped (n_outputs, n_inputs, n_f); ``method`` is
        ``"modal-truncated-N"`` or ``"modal-truncated-N+static"``.

    Notes
    -----
    With the lowest N mass-normalised modes φ_r, ω_r and d_r = φ_rᵀCφ_r = 2ζ_rω_r, the
    receptance between output rows R and input forces B is

        H(ω) ≈ Σ_{r≤N} Rφ_r φ_rᵀB / (ω_r² − ω² + iωd_r)  +  G,    G = R (K⁻¹ − Σ_{r≤N} φ_rφ_rᵀ/ω_r²) B

    (Craig & Kurdila, *Fundamentals of Structural Dynamics*, 2nd ed., §14.3, the
    mode-acceleration method; Ewins, *Modal Testing*, 2nd ed., §2.10, residual terms).  G is
    the quasi-static response of the discarded modes (exact as ω → 0); without it the
    truncated FRF misses their static flexibility at every frequency, with it the remaining
    error is of order (ω/ω_{N+1})² and the discarded modes' damping.  Base inputs add
    iω(…)C_b terms the same way.

    Examples
    --------
    A clamped beam of 40 elements, the tip receptance from 4 modes against the full solve:

    >>> import numpy as np
    >>> from vibrolab.model.frame import Frame
    >>> from vibrolab.analysis.frequency import frequency_response
    >>> f = Frame("cantilever")
    >>> f.add_node("root", (0.0, 0.0)); f.add_node("tip", (1.0, 0.0))
    'root'
    'tip'
    >>> f.add_beam("beam", "root", "tip", section="rect:b=20mm,h=5mm", youngs_modulus=210e9,
    ...            density=7850.0, n_elements=40)
    'beam'
    >>> f.support("root", "clamped"); f.set_rayleigh_damping(0.0, 1e-5)
    >>> beam = f.build()
    >>> hz = np.array([1.0, 5.0, 20.0])
    >>> full = frequency_response(beam, hz, inputs="tip.uy", outputs="tip.uy").values[0, 0]
    >>> for corr in (False, True):
    ...     h = vibrolab.truncated_frequency_response(beam, hz, n_modes=4, inputs="tip.uy",
    ...                                               outputs="tip.uy", static_correction=corr)
    ...     print(corr, f"{np.max(np.abs(h.values[0, 0] / full - 1)):.1e}")
    False 3.1e-02
    True 1.5e-04
    """
    if quantity not in QUANTITIES:
        raise ParameterError(f"quantity must be one of {list(QUANTITIES)}, got {quantity!r}")
    from .modal_basis import resolve_basis

    basis = resolve_basis(system, n_modes, basis, "truncated FRF")
    f = _frequencies(frequency_hz)
    inputs = _names(inputs, system.dofs, "inputs", "truncated FRF")
    outputs = _names(outputs, system.dofs, "outputs", "truncated FRF")
    require_result_size(system, f, inputs, outputs, "truncated FRF")
    B0, B1, base_idx, in_units = _resolve_inputs(system, inputs)
    R, H, out_units = _resolve_outputs(system, outputs)
    w2, phi, diag = basis.omega2, basis.shapes, basis.damping
    omega = 2.0 * np.pi * f
    Rphi = np.asarray(R @ phi)  # (n_out, N): only the requested rows
    P0, P1 = phi.T @ B0, phi.T @ B1  # (N, n_in)
    inv = 1.0 / (w2[:, None] - omega[None, :] ** 2 + 1j * diag[:, None] * omega[None, :])  # (N, n_f)
    # Σ_r Rφ_r (φ_rᵀ B0 + iω φ_rᵀ B1) / den_r(ω)
    values = np.einsum("or,ri,rf->oif", Rphi, P0, inv, optimize=True)
    if np.any(P1):
        values = values + 1j * omega * np.einsum("or,ri,rf->oif", Rphi, P1, inv, optimize=True)
    if static_correction:
        values = values + basis.residual_flexibility(R, B0)[:, :, None]
        if np.any(B1):
            values = values + 1j * omega[None, None, :] * basis.residual_flexibility(R, B1)[:, :, None]
    method = f"modal-truncated-{basis.n_modes}" + ("+static" if static_correction else "")
    return _response(system, f, values, inputs, outputs, quantity, method, base_idx, H, in_units, out_units)


__all__ = ["truncated_frequency_response"]
