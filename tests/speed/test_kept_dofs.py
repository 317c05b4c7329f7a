"""``simulate(..., dofs=[…])`` keeps only those dofs (issue #20): the same numbers as the
full solve, and memory that grows with the dofs kept, not with the model (peak RSS measured in
a subprocess per case).  No timing asserts."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from vibrolab.analysis.time import simulate
from vibrolab.model.system import System


def chain(n, m=1.0, k=1e4, alpha=0.05, beta=2e-4):
    """Fixed–free chain of n equal masses, Rayleigh damping C = αM + βK (proportional)."""
    K = np.diag(np.full(n, 2 * k)) - np.diag(np.full(n - 1, k), 1) - np.diag(np.full(n - 1, k), -1)
    K[-1, -1] = k
    M = np.eye(n) * m
    return System.from_matrices(M, K, alpha * M + beta * K, [f"m{i + 1}" for i in range(n)], name="chain")


@pytest.mark.parametrize("n_steps", [1000, 40_000])  # one chunk; several chunks (16,384 samples each)
def test_kept_dofs_equal_the_full_solve(n_steps):
    s = chain(80)
    t = np.arange(n_steps + 1) * 1e-3
    rng = np.random.default_rng(7)
    f = rng.standard_normal(t.size)
    q0 = {"m3": 1e-3}
    full = simulate(s, t, forces={"m80": f, "m40": np.sin(3 * t)}, initial_displacement=q0)
    keep = ["m80", "m1", "m41"]
    part = simulate(s, t, forces={"m80": f, "m40": np.sin(3 * t)}, initial_displacement=q0, dofs=keep)
    assert part.dofs == tuple(keep) and part.displacement.shape == (3, t.size)
    for q in ("displacement", "velocity", "acceleration"):
        ref = full.dof_response(keep, q)
        np.testing.assert_allclose(getattr(part, q), ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_kept_dofs_with_a_full_force_array_and_unknown_dof():
    s = chain(12)
    t = np.arange(5001) * 1e-3
    F = np.random.default_rng(3).standard_normal((12, t.size))
    full = simulate(s, t, forces=F)
    part = simulate(s, t, forces=F, dofs=["m12"])
    for q in ("displacement", "velocity", "acceleration"):
        ref = full.dof_response(["m12"], q)
        np.testing.assert_allclose(getattr(part, q), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    with pytest.raises(ValueError, match="dofs: unknown dof 'x'"):
        simulate(s, t, forces=F, dofs=["x"])


CHILD = r"""
import json, resource, sys
import numpy as np
sys.path.insert(0, {tests!r})
from test_kept_dofs import chain
from vibrolab.analysis.time import LinearSolver, simulate
n, nt, keep = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
s = chain(n)
t = np.arange(nt) * 1e-3
f = np.sin(7.0 * t)
simulate(s, t[:100], forces={{"m%d" % n: f[:100]}}, dofs=["m1"])  # compile and import first
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
r = LinearSolver(s, 1e-3, warn=False).solve(forces={{"m%d" % n: f}}, time=t, quantities=("displacement",),
                                            dofs=None if keep == "all" else ["m1", "m%d" % n])
d = r.displacement if keep != "all" else r.dof_response(["m1"])
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({{"grow_mib": (after - before) / 1024}}))
"""


def _grow(n, nt, keep):
    code = CHILD.format(tests=os.path.dirname(os.path.abspath(__file__)))
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    p = subprocess.run([sys.executable, "-c", code, str(n), str(nt), keep], capture_output=True, text=True, env=env,
                       timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    return json.loads(p.stdout.strip().splitlines()[-1])["grow_mib"]


def test_memory_scales_with_kept_dofs_not_model_size():
    """200 dofs × 200,000 samples: the stored modal displacement alone is 200 × 2e5 × 8 B =
    305 MiB; keeping 2 dofs needs their 2 × 2e5 × 8 B = 3 MiB plus chunk buffers (~25 MiB)."""
    nt = 200_000
    kept = _grow(200, nt, "two")
    full = _grow(200, nt, "all")
    assert kept < 50 and full > 150, (kept, full)  # 0 and 241 MiB of growth when written
