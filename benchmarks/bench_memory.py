"""Bounded memory of a long run: 200-dof chain × 1,000,000 steps, 3 dofs kept (issue #20).

    python benchmarks/bench_memory.py [n_steps]

Stored whole, the modal state of this run is 2 × 200 × 1e6 × 8 B = 3.2 GB (η and η');
``simulate(..., dofs=[…])`` runs the modal recurrence in chunks and keeps only the requested
rows, so the peak is the 3 kept dofs × 3 quantities × 1e6 × 8 B = 72 MB plus chunk buffers.
Runs in a subprocess; prints process CPU seconds and the child's peak RSS (ru_maxrss).
The machine is a shared 2-core VM; the load average is printed.
"""

import json
import os
import subprocess
import sys

CHILD = r"""
import json, resource, sys, time
import numpy as np
from vibrolab.analysis.time import simulate
from vibrolab.model.system import System
n, nt = 200, int(sys.argv[1]) + 1
k, m = 1e4, 1.0
K = np.diag(np.full(n, 2 * k)) - np.diag(np.full(n - 1, k), 1) - np.diag(np.full(n - 1, k), -1)
K[-1, -1] = k
M = np.eye(n) * m
s = System.from_matrices(M, K, 0.05 * M + 2e-4 * K, [f"m{i + 1}" for i in range(n)], name="chain")
t = np.arange(nt) * 1e-3
f = np.random.default_rng(1).standard_normal(nt)
simulate(s, t[:200], forces={"m200": f[:200]}, dofs=["m1"])  # compile first
rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
t0 = time.process_time()
r = simulate(s, t, forces={"m200": f}, dofs=["m1", "m100", "m200"])
cpu = time.process_time() - t0
print(json.dumps({"n_steps": nt - 1, "cpu_s": cpu, "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "rss_before_mib": rss0, "shape": list(r.displacement.shape),
                  "tip_rms_m": float(np.sqrt(np.mean(r.displacement[2] ** 2)))}))
"""

if __name__ == "__main__":
    steps = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    p = subprocess.run([sys.executable, "-c", CHILD, str(steps)], capture_output=True, text=True,
                       env={**os.environ, "OPENBLAS_NUM_THREADS": "1"})
    if p.returncode:
        sys.exit(p.stderr[-2000:])
    r = json.loads(p.stdout.strip().splitlines()[-1])
    print(f"200-dof chain, {r['n_steps']:,} steps, 3 dofs kept (d, v, a): {r['cpu_s']:.2f} s CPU, peak RSS "
          f"{r['peak_rss_mib']:.0f} MiB ({r['rss_before_mib']:.0f} MiB after imports and compile); "
          f"whole modal state would be 3,200 MB")
    print(f"load average after: {os.getloadavg()[0]:.2f}")
