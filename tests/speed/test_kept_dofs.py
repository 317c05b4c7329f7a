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
from vibrolab.analysis.time import LinearSolver
n, nt = int(sys.argv[1]), int(sys.argv[2])
s = chain(n)
t = np.arange(nt) * 1e-3
f = np.sin(7.0 * t)
solver = LinearSolver(s, 1e-3, warn=False)

def peak():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def now():  # current resident set (MiB), Linux
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * resource.getpagesize() / 2**20

w = LinearSolver(chain(n), 1e-3, warn=False)  # load the compiled kernels first
w.solve(forces={{"m%d" % n: f[:300]}}, time=t[:300], quantities=("displacement",), dofs=["m1"])
w.solve(forces={{"m%d" % n: f[:300]}}, time=t[:300], quantities=("displacement",)).dof_response(["m1"])
p0, c0 = peak(), now()
if sys.argv[3] == "kept":
    r = solver.solve(forces={{"m%d" % n: f}}, time=t, quantities=("displacement",), dofs=["m1", "m%d" % n])
else:  # everything: the modal displacement (n × nt) is stored
    r = solver.solve(forces={{"m%d" % n: f}}, time=t, quantities=("displacement",))
    r.dof_response(["m1"])
print(json.dumps({{"peak_mib": peak() - p0, "held_mib": now() - c0}}))
"""


def _grow(n, nt, keep):
    code = CHILD.format(tests=os.path.dirname(os.path.abspath(__file__)))
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    p = subprocess.run([sys.executable, "-c", code, str(n), str(nt), keep], capture_output=True, text=True, env=env,
                       timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    return json.loads(p.stdout.strip().splitlines()[-1])


@pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="reads the resident set from /proc (Linux)")
def test_memory_scales_with_kept_dofs_not_model_size():
    """200 dofs × 150,000 samples, one subprocess per case, after a warm-up solve: keeping 2
    dofs, the peak RSS grows by at most their 2 × 1.5e5 × 8 B = 2.3 MiB plus two chunk buffers
    (2 × 200 × 16,385 × 8 B = 50 MiB); keeping all, the resident set holds the modal
    displacement, 200 × 1.5e5 × 8 B = 229 MiB (the peak can hide part of it behind the
    warm-up's, so the held memory is what is compared)."""
    _grow(20, 300, "kept")  # compile the kernels into numba's disk cache first
    kept, full = _grow(200, 150_000, "kept"), _grow(200, 150_000, "full")
    assert kept["peak_mib"] < 90 and kept["held_mib"] < 90, kept  # 9 and 53 MiB when written
    assert full["held_mib"] > 200 and full["held_mib"] - kept["held_mib"] > 150, full  # 232 MiB
