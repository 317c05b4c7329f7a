"""Time response of a large or finite-element model on its lowest modes, with the static
correction of the modes left out (the default time response of an FE model's report).

With the lowest N mass-normalised modes Φ (ω_r; proportional damping, 2ζ_rω_r = φ_rᵀCφ_r) the
modal coordinates obey q̈_r + 2ζ_rω_r q̇_r + ω_r² q_r = φ_rᵀ f(t) (Rao, *Mechanical Vibrations*,
6th ed., §6.14), solved exactly by :func:`vibrolab.analysis.time.simulate` on the diagonal
modal model.  Non-proportional damping keeps ΦᵀCΦ whole (the modal
equations coupled, solved in state space).  The discarded modes respond quasi-statically to the load, which the
mode-acceleration (static) correction restores:

    x(t) ≈ Φ q(t) + G f(t),   G = K⁻¹ − Φ Ω⁻² Φᵀ

(Craig & Kurdila, *Fundamentals of Structural Dynamics*, 2nd ed., §14.3; the same residual
flexibility as :mod:`vibrolab.analysis.truncated_frf`).  Base inputs load the model with
K_b u + C_b u̇; their stiffness part is corrected the same way (G K_b u).  Velocities and
accelerations are the modal parts Φ q̇, Φ q̈ (the correction's derivatives are left out and
``info["note"]`` says so).  Only the dofs asked for are formed, so a 100,000-dof model's
response at a few dofs costs N modal recurrences and a few rows of Φ.
"""

from __future__ import annotations

import numpy as np

from ..validation import require_int


def _modal_damping(system, phi) -> np.ndarray:
    """ΦᵀCΦ (N × N): diagonal 2ζ_rω_r for proportional damping; kept whole otherwise, so the
    modal model stays coupled by non-proportional dampers (solved in state space)."""
    Cm = np.asarray(phi.T @ (system.damping_matrix @ phi))
    return 0.5 * (Cm + Cm.T)


def reduced_time_response(system, time, *, n_modes, forces=None, base=None, initial_displacement=None,
                            dofs=None, static_correction: bool = True):
    """Displacement, velocity and acceleration at ``dofs`` (default: all) of ``system`` from its
    lowest ``n_modes`` modes (module docstring).  ``forces`` {dof: array (N)}, ``base``
    {base: displacement array (m)}, ``initial_displacement`` {dof: value}.  The static
    correction needs a restrained model (no rigid-body mode); it is skipped, and the note says
    so, when there is one.  Non-proportional damping
    couples the modal equations through ΦᵀCΦ; they are then solved in state space.  Returns a :class:`~vibrolab.analysis.time_response.TimeResponse`.

    The general case (base motion, initial displacement, non-proportional damping) of
    :func:`vibrolab.analysis.truncated_time.truncated_time_response`, on the same
    :class:`~vibrolab.analysis.modal_basis.ModalBasis` (modes and residual flexibility)."""
    from ..model.system import System
    from .time import simulate
    from .time_response import TimeResponse

    n_modes = require_int(n_modes, "n_modes", minimum=1, maximum=system.n_dof)
    t = np.asarray(time, dtype=float)
    index = {d: i for i, d in enumerate(system.dofs)}
    dofs = list(system.dofs if dofs is None else dofs)
    rows = np.array([index[d] for d in dofs], dtype=int)
    from .modal_basis import modal_basis

    basis = modal_basis(system, n_modes)
    w2, phi = np.clip(basis.omega2, 0.0, None), basis.shapes
    labels = [f"mode {r + 1}" for r in range(w2.size)]
    Kb = np.asarray(system.base_stiffness) if system.bases else None
    Cb = np.asarray(system.base_damping) if system.bases else None
    reduced = System.from_matrices(np.eye(w2.size), np.diag(w2), _modal_damping(system, phi), labels,
                                   name=system.name, bases=system.bases,
                                   base_stiffness=None if Kb is None else phi.T @ Kb,
                                   base_damping=None if Cb is None else phi.T @ Cb)
    forced = list(forces or {})
    F = np.array([np.broadcast_to(np.asarray(forces[d], dtype=float), t.shape) for d in forced]) if forced else None
    B = np.zeros((system.n_dof, len(forced)))
    for j, d in enumerate(forced):
        B[index[d], j] = 1.0
    q0 = None
    if initial_displacement:
        x0 = np.zeros(system.n_dof)
        for d, v in initial_displacement.items():
            x0[index[d]] = float(v)
        q0 = phi.T @ (system.mass_matrix @ x0)
    res = simulate(reduced, t, forces=None if F is None else phi.T @ B @ F, base=base, initial_displacement=q0)
    q, qd, qdd = (np.asarray(a) for a in (res.displacement, res.velocity, res.acceleration))
    P = phi[rows]
    disp = P @ q
    rigid = bool(np.any(w2 <= 1e-13 * max(float(w2.max()), 1e-300)))
    corrected = static_correction and not rigid and n_modes < system.n_dof and (F is not None or base)
    if corrected:
        import scipy.sparse as sp

        R = sp.csr_matrix((np.ones(rows.size), (np.arange(rows.size), rows)), shape=(rows.size, system.n_dof))
        if F is not None:
            disp = disp + basis.residual_flexibility(R, B) @ F
        if base:
            U = np.array([np.asarray(base[b], dtype=float) for b in system.bases])
            disp = disp + basis.residual_flexibility(R, Kb) @ U
    note = (f"{w2.size} of {system.n_dof} modes" + (", static correction of the rest" if corrected else
            ", no static correction (rigid-body mode)" if rigid and static_correction else ""))
    kinds = tuple(system.dof_kinds[i] for i in rows) if system.dof_kinds else ()
    return TimeResponse(time=t, dofs=tuple(dofs), displacement=disp, velocity=P @ qd, acceleration=P @ qdd,
                        dof_kinds=kinds, method="modal-truncated", model=system.name,
                        info={"n_modes": int(w2.size), "static_correction": bool(corrected), "note": note})


__all__ = ["reduced_time_response"]
