"""Time response of a big model by modal superposition on its lowest N modes, formed only at
the output dofs asked for, with the mode-acceleration (static) correction (issue #20).

With mass-normalised modes Φ_N and proportional damping the retained modal coordinates obey
η_r'' + d_r η_r' + ω_r² η_r = φ_rᵀ f(t), solved exactly for piecewise-linear (or held) loads by
the modal recurrence of :class:`~vibrolab.analysis.time.LinearSolver` on the N-dof modal model
(diag(1), diag(d_r), diag(ω_r²)).  The displacement at output rows R is

    x(t) ≈ R Φ_N η(t) + G f(t),    G = R (K⁻¹ − Φ_N Λ_N⁻¹ Φ_Nᵀ) B

where G, the residual flexibility, is the quasi-static response of the discarded modes
(Craig & Kurdila, *Fundamentals of Structural Dynamics*, 2nd ed., §14.3, the
mode-acceleration method).  Velocity and acceleration are R Φ_N η' and R Φ_N η'' (the
correction applies to displacement; its velocity term G ḟ is left out).  Nothing of size
n_dof × n_time is formed: the work is N × n_time for the modes and n_out × N × n_time for
the outputs.
"""

from __future__ import annotations

import numpy as np

from ..exceptions import ModelError, ParameterError
from ._inputs import _sample, check_time
from .time_response import QUANTITIES, TimeResponse

__all__ = ["truncated_time_response"]


def _force_matrix(system, forces, t):
    """(input dof indices, (n_in, n_time) samples) from {dof: array | number | callable}."""
    if not forces:
        raise ParameterError("forces: give at least one {dof: force} (N or N·m)")
    if not isinstance(forces, dict):
        raise ParameterError(f"forces: expected a dict {{dof: array}}, got {type(forces).__name__}")
    index = {d: i for i, d in enumerate(system.dofs)}
    idx, rows = [], []
    for dof, value in forces.items():
        if dof not in index:
            raise ModelError(f"forces: unknown dof {dof!r} (model {system.name!r} has {system.n_dof} dofs)")
        idx.append(index[dof])
        rows.append(_sample(value, t, f"forces[{dof!r}]", n_time=t.size))
    return np.array(idx, dtype=int), np.vstack(rows)


def truncated_time_response(system, time, *, forces, outputs, n_modes=None, basis=None, hold: str = "linear",
                            quantities=("displacement",), static_correction: bool = True) -> TimeResponse:
    """Response at the output dofs ``outputs`` to ``forces`` {dof: samples (N)} on the uniform
    axis ``time`` (s), from the lowest ``n_modes`` modes (or a precomputed ``basis``, see
    :func:`~vibrolab.analysis.modal_basis.modal_basis`).  Zero initial state.  Returns a
    :class:`TimeResponse` whose dofs are the outputs; see the module docstring."""
    from ._kept_dofs import dof_indices
    from .modal_basis import resolve_basis
    from .time import LinearSolver
    from ..model.system import System

    t, dt = check_time(time)
    for q in quantities:
        if q not in QUANTITIES:
            raise ParameterError(f"quantities: unknown {q!r}; choose from {QUANTITIES}")
    basis = resolve_basis(system, n_modes, basis, "truncated time response")
    outputs, out_idx = dof_indices(system, outputs, "outputs")
    in_idx, F = _force_matrix(system, forces, t)
    N = basis.n_modes
    modal = System.from_matrices(np.eye(N), np.diag(basis.omega2), np.diag(basis.damping),
                                 [f"mode{r + 1}" for r in range(N)], name=f"{system.name} modes")
    solver = LinearSolver(modal, dt, hold=hold, path="modal", warn=False)
    eta = solver.solve(forces=basis.shapes[in_idx].T @ F, time=t, quantities=tuple(quantities))
    Pout = basis.shapes[out_idx]  # (n_out, N): the only rows of Φ used
    phys = {q: Pout @ getattr(eta, q) for q in quantities}
    if static_correction and "displacement" in phys:
        import scipy.sparse as sp

        n = system.n_dof
        B = np.zeros((n, in_idx.size))
        B[in_idx, np.arange(in_idx.size)] = 1.0
        R = sp.csr_matrix((np.ones(out_idx.size), (np.arange(out_idx.size), out_idx)), shape=(out_idx.size, n))
        phys["displacement"] = phys["displacement"] + basis.residual_flexibility(R, B) @ F
    kinds = tuple(system.dof_kinds[i] for i in out_idx)
    return TimeResponse(time=t, dofs=outputs, displacement=phys.get("displacement"), velocity=phys.get("velocity"),
                        acceleration=phys.get("acceleration"), dof_kinds=kinds,
                        method=f"modal-truncated-{N}" + ("+static" if static_correction else ""), hold=hold,
                        model=system.name, info={"n_modes": N, "static_correction": bool(static_correction)})
