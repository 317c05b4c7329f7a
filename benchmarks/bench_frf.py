"""FRF speed: vibrolab against per-frequency solves, pyyeti and python-control, in one run.

Run:  OPENBLAS_NUM_THREADS=1 python benchmarks/bench_frf.py [--quick]

Case A (the issue's case): a 500-dof fixed–free chain (unequal masses and springs, Rayleigh
damping) with one extra non-proportional dashpot from the tip to ground, 2,000 frequencies,
one input column (a force on the tip), every dof as output (the whole FRF column).
Case B (a dense model): 300 dofs, full random SPD M, K and non-proportional C; vibrolab's
dense path must not be slower than a numpy loop.
Case C (round 5): a 3-dof chain, 3 × 3 FRFs at 100,000 frequencies — the per-frequency loop
against the batched small dense solve, and json.dumps(indent=2) against the CLI's writer.

Solvers are timed round-robin (one call each per round) so that they share the background
load of a shared machine.  Slow peers are timed on an evenly spread subset of the frequencies and scaled to the full
count (their cost per frequency is constant); the table says so.  Every vibrolab result is
checked against the dense numpy solve at the subset frequencies (max relative error over the
entries whose magnitude is above 1e-3 of their FRF's peak, i.e. away from antiresonances).
"""

from __future__ import annotations

import os
import platform
import statistics
import sys
import time

import numpy as np

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from vibrolab.analysis.frequency import frequency_response  # noqa: E402
from vibrolab.model.builder import Model  # noqa: E402
from vibrolab.model.system import System  # noqa: E402

QUICK = "--quick" in sys.argv
#: Process CPU time by default (BLAS is pinned to one thread, so it is the compute time of the
#: call); on the shared 2-core machine wall time swings 3–10× with other jobs.  --wall for wall.
CLOCK = time.perf_counter if "--wall" in sys.argv else time.process_time


def chain_system(n=500):
    m = Model("benchmark chain")
    for i in range(n):
        m.add_mass(f"m{i}", 1.0 + 0.1 * (i % 3))
    m.add_spring("k0", ("ground", "m0"), 1e4)
    for i in range(1, n):
        m.add_spring(f"k{i}", (f"m{i-1}", f"m{i}"), 1e4 * (1 + 0.05 * (i % 4)))
    m.set_rayleigh_damping(0.05, 2e-5)
    m.add_damper("tip_dashpot", (f"m{n-1}", "ground"), 20.0)
    return m.build(sparse=False)


def timeit(fn, repeats):
    times = []
    out = None
    for _ in range(repeats):
        t = CLOCK()
        out = fn()
        times.append(CLOCK() - t)
    return statistics.median(times), min(times), max(times), out


def round_robin(fns: dict, repeats: int) -> dict:
    """Time every solver once per round, ``repeats`` rounds (shared background load)."""
    times = {k: [] for k in fns}
    outs = {}
    for _ in range(repeats):
        for k, fn in fns.items():
            t = CLOCK()
            outs[k] = fn()
            times[k].append(CLOCK() - t)
    return {k: (statistics.median(v), min(v), max(v), outs[k]) for k, v in times.items()}


def rel_error(got, ref):
    mask = np.abs(ref) > 1e-3 * np.abs(ref).max(axis=-1, keepdims=True)
    return float(np.max(np.abs(got[mask] - ref[mask]) / np.abs(ref[mask])))


def loop_numpy(M, C, K, b, omega):
    X = np.empty((len(b), len(omega)), dtype=complex)
    for i, w in enumerate(omega):
        X[:, i] = np.linalg.solve(K - w * w * M + 1j * w * C, b)
    return X


def loop_scipy(M, C, K, b, omega):
    import scipy.linalg as sla

    X = np.empty((len(b), len(omega)), dtype=complex)
    for i, w in enumerate(omega):
        X[:, i] = sla.solve(K - w * w * M + 1j * w * C, b, check_finite=False)
    return X


def loop_banded(M, C, K, b, omega):
    import scipy.linalg as sla

    n = len(b)

    def band(A):
        ab = np.zeros((3, n))
        ab[0, 1:] = np.diag(A, 1)
        ab[1] = np.diag(A)
        ab[2, :-1] = np.diag(A, -1)
        return ab

    Mb, Cb, Kb = band(M), band(C), band(K)
    X = np.empty((n, len(omega)), dtype=complex)
    for i, w in enumerate(omega):
        X[:, i] = sla.solve_banded((1, 1), Kb - w * w * Mb + 1j * w * Cb, b + 0j)
    return X


def pyyeti_solve(M, C, K, b, f_hz):
    from pyyeti import ode

    ts = ode.SolveUnc(M, C, K)
    force = np.repeat(b[:, None], len(f_hz), axis=1)
    return ts.fsolve(force, f_hz).d


def control_solve(M, C, K, b, omega):
    import control

    n = len(b)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    B = np.concatenate([np.zeros(n), Minv @ b])[:, None]
    Cm = np.hstack([np.eye(n), np.zeros((n, n))])
    sys_ = control.ss(A, B, Cm, np.zeros((n, 1)))
    resp = control.frequency_response(sys_, omega)
    return np.asarray(resp.complex).reshape(n, len(omega))


def row(name, med, lo, hi, note, base, err=""):
    return f"| {name} | {med:.3f} | {lo:.3f}–{hi:.3f} | {base / med:.1f}× | {err} | {note} |"


def case_chain():
    n, n_f = 500, 2000
    s = chain_system(n)
    M, C, K = s.dense("mass_matrix"), s.dense("damping_matrix"), s.dense("stiffness_matrix")
    b = np.zeros(n)
    b[-1] = 1.0
    f = np.linspace(0.05, 40.0, n_f)
    omega = 2 * np.pi * f
    sub = np.arange(0, n_f, 20 if not QUICK else 100)  # 100 (or 20) frequencies for slow peers
    scale = n_f / len(sub)
    ref = loop_numpy(M, C, K, b, omega[sub])
    results = {}

    sub_c = sub[:: 25 if not QUICK else 5]  # python-control costs seconds per frequency here
    fast = {
        "banded": lambda: loop_banded(M, C, K, b, omega),
        "pyyeti": lambda: pyyeti_solve(M, C, K, b, f),
        "vib:auto": lambda: frequency_response(s, f, inputs=[s.dofs[-1]], method="auto"),
        "vib:modal-lowrank": lambda: frequency_response(s, f, inputs=[s.dofs[-1]], method="modal-lowrank"),
        "vib:banded-loop": lambda: frequency_response(s, f, inputs=[s.dofs[-1]], method="banded-loop"),
    }
    slow = {
        "numpy": lambda: loop_numpy(M, C, K, b, omega[sub]),
        "scipy": lambda: loop_scipy(M, C, K, b, omega[sub]),
    }
    t_fast = round_robin(fast, 2 if QUICK else 5)
    t_slow = round_robin(slow, 1 if QUICK else 2)
    t_control = round_robin({"control": lambda: control_solve(M, C, K, b, omega[sub_c])}, 1)
    note = f"subset of {len(sub)} frequencies ×{scale:g}"
    for k in ("numpy", "scipy"):
        med, lo, hi, _ = t_slow[k]
        results[k] = (med * scale, lo * scale, hi * scale, note)
    sc = n_f / len(sub_c)
    med, lo, hi, _ = t_control["control"]
    results["control"] = (med * sc, lo * sc, hi * sc, f"subset of {len(sub_c)} frequencies ×{sc:g}")
    med, lo, hi, X = t_fast["banded"]
    results["banded"] = (med, lo, hi, f"all {n_f} frequencies", rel_error(X[:, sub], ref))
    med, lo, hi, X = t_fast["pyyeti"]
    results["pyyeti"] = (med, lo, hi, f"all {n_f} frequencies (SolveUnc set-up + fsolve)", rel_error(X[:, sub], ref))
    vib = {}
    for method in ("auto", "modal-lowrank", "banded-loop"):
        med, lo, hi, r = t_fast[f"vib:{method}"]
        vib[method] = (med, lo, hi, r.method, rel_error(r.values[:, 0, sub], ref))
    base = results["numpy"][0]
    lines = [
        f"### A. 500-dof chain + 1 non-proportional dashpot, {n_f} frequencies, 1 input column, all {n} dofs out",
        "",
        "| solver | median [s] | min–max [s] | speed-up vs numpy loop | max rel. error vs dense solve | note |",
        "|---|---|---|---|---|---|",
    ]
    lines.append(row("numpy.linalg.solve per frequency", *results["numpy"][:3], results["numpy"][3], base, "reference"))
    lines.append(row("scipy.linalg.solve per frequency", *results["scipy"][:3], results["scipy"][3], base))
    lines.append(row("scipy.linalg.solve_banded per frequency", *results["banded"][:3], results["banded"][3], base, f"{results['banded'][4]:.1e}"))
    lines.append(row("pyyeti SolveUnc.fsolve", *results["pyyeti"][:3], results["pyyeti"][3], base, f"{results['pyyeti'][4]:.1e}"))
    lines.append(row("python-control frequency_response", *results["control"][:3], results["control"][3], base))
    for method, (med, lo, hi, used, err) in vib.items():
        label = "vibrolab frequency_response (auto)" if method == "auto" else f"vibrolab method='{method}'"
        lines.append(row(label, med, lo, hi, f"path: {used}", base, f"{err:.1e}"))
    auto = vib["auto"][0]
    lines += [
        "",
        f"vibrolab (auto, path `{vib['auto'][3]}`) is {base / auto:.0f}× faster than the numpy loop, "
        f"{results['scipy'][0] / auto:.0f}× faster than the scipy loop, {results['pyyeti'][0] / auto:.1f}× faster than pyyeti "
        f"and {results['control'][0] / auto:.0f}× faster than python-control.",
    ]
    return lines


def case_dense():
    rng = np.random.default_rng(1)
    n, n_f = 300, 400
    A = rng.normal(size=(n, n))
    M = A @ A.T / n + np.eye(n)
    B = rng.normal(size=(n, n))
    K = B @ B.T * 100.0 + np.eye(n)
    G = rng.normal(size=(n, n))
    C = G @ G.T * 0.01
    s = System.from_matrices(M, K, C, name="dense random")
    f = np.linspace(0.1, 20.0, n_f)
    omega = 2 * np.pi * f
    b = np.zeros(n)
    b[0] = 1.0
    sub = np.arange(0, n_f, 8)
    scale = n_f / len(sub)
    t = round_robin(
        {"numpy": lambda: loop_numpy(M, C, K, b, omega[sub]), "vibrolab": lambda: frequency_response(s, f, inputs=[s.dofs[0]])},
        1 if QUICK else 3,
    )
    med_np, lo_np, hi_np, ref = t["numpy"]
    med_v, lo_v, hi_v, r = t["vibrolab"]
    err = rel_error(r.values[:, 0, sub], ref)
    base = med_np * scale
    return [
        f"### B. dense 300-dof model (full M, K, non-proportional C), {n_f} frequencies, 1 input column",
        "",
        "| solver | median [s] | min–max [s] | speed-up vs numpy loop | max rel. error vs dense solve | note |",
        "|---|---|---|---|---|---|",
        row("numpy.linalg.solve per frequency", base, lo_np * scale, hi_np * scale, f"subset of {len(sub)} ×{scale:g}", base, "reference"),
        row("vibrolab frequency_response (auto)", med_v, lo_v, hi_v, f"path: {r.method}", base, f"{err:.1e}"),
    ]


def case_small_many():
    """C. The `vibrolab frf --points N --json` case of round 5: a 3-dof chain, 3 × 3 FRFs at many
    frequencies.  Before: a Python loop of zgesv per frequency and the pure-Python indenting JSON
    encoder; after: one batched solve per chunk and the C encoder per numeric list."""
    import json

    from vibrolab.analysis import _frf_paths as paths
    from vibrolab.cli._common import dumps_indented, jsonable
    from vibrolab.model.loading import load_model

    n_f = 20_000 if QUICK else 100_000
    s = load_model("chain", n=3)
    f = np.geomspace(0.2, 30.0, n_f)
    kw = {"inputs": list(s.dofs), "outputs": list(s.dofs)}
    batched = paths.BATCHED_MAX_DOFS

    def loop():
        paths.BATCHED_MAX_DOFS = 0  # the per-frequency zgesv loop (the path before round 5)
        try:
            return frequency_response(s, f, **kw)
        finally:
            paths.BATCHED_MAX_DOFS = batched

    t = round_robin({"loop": loop, "batched": lambda: frequency_response(s, f, **kw)}, 1 if QUICK else 3)
    d = jsonable(t["batched"][3].to_dict())
    j = round_robin({"dumps": lambda: json.dumps(d, indent=2, allow_nan=False), "fast": lambda: dumps_indented(d)},
                    1 if QUICK else 2)
    assert j["dumps"][3] == j["fast"][3]
    err = float(np.max(np.abs(t["batched"][3].values - t["loop"][3].values) / np.abs(t["loop"][3].values)))
    base, jbase = t["loop"][0], j["dumps"][0]
    return [
        f"### C. 3-dof chain, 3 × 3 FRFs at {n_f:,} frequencies (`frf --points {n_f} --json`)",
        "",
        "| step | median [s] | min–max [s] | speed-up | max rel. difference | note |",
        "|---|---|---|---|---|---|",
        row("solve: zgesv per frequency (before)", *t["loop"][:3], "path: direct", base, "reference"),
        row("solve: batched gesv per chunk (after)", *t["batched"][:3], "path: direct", base, f"{err:.1e}"),
        row("JSON text: json.dumps(indent=2) (before)", *j["dumps"][:3], f"{len(j['dumps'][3]) / 1e6:.0f} MB", jbase),
        row("JSON text: dumps_indented (after)", *j["fast"][:3], "byte-identical", jbase, "0"),
    ]


def main():
    import numpy
    import scipy

    print(f"# FRF benchmark ({platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')}, {'wall' if CLOCK is time.perf_counter else 'CPU'} time, numpy {numpy.__version__}, scipy {scipy.__version__})")
    print()
    for line in case_chain():
        print(line, flush=True)
    print()
    for line in case_dense():
        print(line, flush=True)
    print()
    for line in case_small_many():
        print(line, flush=True)


if __name__ == "__main__":
    main()
