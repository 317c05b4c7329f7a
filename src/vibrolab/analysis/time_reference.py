"""The reference time solver: plain numpy, slow, used to test the fast paths of
:mod:`vibrolab.analysis.time` (which re-exports it)."""

from __future__ import annotations

import numpy as np

from ._inputs import build_loads, check_hold, check_time, end_weights
from ._outputs import output_rows, row_outputs as _row_outputs
from ._time_coefficients import _dense
from .time_response import TimeResponse


def reference_response(system, time, *, forces=None, base=None, initial_displacement=None,
                       initial_velocity=None, hold="linear", outputs=None) -> TimeResponse:
    """Plain numpy reference: state-space ``scipy.linalg.expm`` (Van Loan) and a Python loop
    over the steps.  Slow; the fast paths are tested against it."""
    import scipy.linalg as sla

    hold = check_hold(hold)
    t, dt = check_time(time)
    loads = build_loads(system, t, dt, hold, forces=forces, base=base,
                        initial_displacement=initial_displacement, initial_velocity=initial_velocity)
    n = system.n_dof
    M, K, C = _dense(system, "mass_matrix"), _dense(system, "stiffness_matrix"), _dense(system, "damping_matrix")
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    B = np.vstack([np.zeros((n, n)), Minv])
    order = 4
    size = 2 * n + order * n
    E = np.zeros((size, size))
    E[: 2 * n, : 2 * n] = A
    E[: 2 * n, 2 * n : 3 * n] = B
    for j in range(order - 1):
        r0 = 2 * n + j * n
        E[r0 : r0 + n, r0 + n : r0 + 2 * n] = np.eye(n)
    X = sla.expm(E * dt)
    Phi = X[: 2 * n, : 2 * n]
    Gam = [X[: 2 * n, 2 * n + j * n : 2 * n + (j + 1) * n] for j in range(order)]
    S = loads.signals
    terms = list(loads.terms)
    if loads.full_force is not None:
        k0 = S.shape[0]
        S = np.vstack([S, loads.full_force])
        fa, fb = loads.full_rule
        terms += [(k0 + d, np.eye(n)[d], fa, fb) for d in range(n)]
    nt = t.size
    Z = np.zeros((nt, 2 * n))
    F = np.zeros((nt, n))
    z = np.concatenate([loads.q0, loads.v0])
    w = end_weights(dt)
    for k in range(nt):
        Z[k] = z
        if k == nt - 1:
            for i, b, al, be in terms:
                F[k] += b * ((al @ w) * S[i, k - 1] + (be @ w) * S[i, k])
            break
        c = np.zeros((order, n))
        for i, b, al, be in terms:
            c += np.outer(al * S[i, k] + be * S[i, k + 1], b)
        F[k] = c[0]
        z = Phi @ z + sum(Gam[j] @ c[j] for j in range(order))
    Q, V = Z[:, :n].T.copy(), Z[:, n:].T.copy()
    Acc = Minv @ (F.T - C @ V - K @ Q)
    rows = output_rows(system, outputs)
    derived = _row_outputs(rows, n, nt, (("rq", Q), ("rv", V), ("ra", Acc)), loads, len(system.bases))
    return TimeResponse(time=t, dofs=system.dofs, displacement=Q, velocity=V, acceleration=Acc, outputs=derived,
                        output_units={r.name: r.unit for r in rows}, dof_kinds=system.dof_kinds,
                        method="reference", hold=hold, model=system.name)
