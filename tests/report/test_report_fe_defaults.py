"""Defaults for finite-element models (issues #18, #20): the time step and band follow the modes
that matter, above 300 dofs the lowest 20 by the sparse solver; the truncated time response
with static correction against the full-order exact solution."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from vibrolab import library
from vibrolab.analysis.defaults import (KEPT_MODES, SAMPLES_PER_PERIOD, default_frequency_range_hz, modes_that_matter,
                                        time_grid)
from vibrolab.analysis.modal_reduction import reduced_time_response


@pytest.fixture(scope="module")
def cantilever():
    return library.load("cantilever-tip-mass")


def _all_hz(system):
    w2 = sla.eigh(system.dense("stiffness_matrix"), system.dense("mass_matrix"), eigvals_only=True)
    return np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)


def test_beam_model_keeps_the_lowest_modes(cantilever):
    f = _all_hz(cantilever)  # independent dense solve of K φ = ω² M φ
    sel = modes_that_matter(cantilever)
    assert sel.truncated and sel.n_kept == KEPT_MODES and not sel.sparse
    np.testing.assert_allclose(sel.frequencies_hz, f[:KEPT_MODES], rtol=1e-7)  # low modes of a stiff FE model: ~1e-8 between solvers
    g = time_grid(cantilever)
    dt_mode = 1.0 / (SAMPLES_PER_PERIOD * f[KEPT_MODES - 1])
    assert 0.999 * dt_mode <= g.time_step <= dt_mode  # shortened only to end on the duration
    assert g.time_step > 30 * 1.0 / (SAMPLES_PER_PERIOD * f[-1])  # not the highest FE mode's step (33× longer)
    lo, hi = default_frequency_range_hz(cantilever)
    assert lo == pytest.approx(f[0] / 10, rel=1e-7) and hi == pytest.approx(3 * f[KEPT_MODES - 1], rel=1e-7)
    assert "10 elastic mode(s)" in sel.note() and "20 higher mode(s)" in sel.note()


def test_excitation_reach_keeps_more_modes(cantilever):
    f = _all_hz(cantilever)
    f_exc = (f[12] + f[13]) / 2 / 3.0  # 3 × f_exc falls between modes 13 and 14
    sel = modes_that_matter(cantilever, excitation_frequency_hz=f_exc)
    assert sel.n_kept == 13


def test_lumped_model_keeps_every_mode():
    system = library.load("quarter-car-2dof")
    sel = modes_that_matter(system)
    assert not sel.truncated and sel.note() == ""
    np.testing.assert_allclose(sel.frequencies_hz, _all_hz(system), rtol=1e-9)


def test_above_300_dofs_the_lowest_20_by_the_sparse_solver():
    n = 400
    system = library.load("chain", n=n)
    sel = modes_that_matter(system)
    assert sel.sparse and sel.n_computed == 20 and sel.n_kept == KEPT_MODES
    assert "lowest 20 of 400 modes computed by the sparse solver" in sel.note()
    # fixed-free chain of equal masses/springs: ω_j = 2√(k/m) sin((2j−1)π/(2(2n+1))) (Rao §6.6)
    k, m = system.dense("stiffness_matrix")[n - 1, n - 1], system.dense("mass_matrix")[0, 0]
    j = np.arange(1, KEPT_MODES + 1)
    exact = 2 * np.sqrt(k / m) * np.sin((2 * j - 1) * np.pi / (2 * (2 * n + 1))) / (2 * np.pi)
    np.testing.assert_allclose(sel.frequencies_hz, exact, rtol=1e-8)


def test_truncated_time_response_with_static_correction(cantilever):
    from vibrolab.analysis.time import simulate

    sel = modes_that_matter(cantilever)
    t = np.arange(4000) * time_grid(cantilever, selection=sel).time_step
    force = 100 * np.sin(2 * np.pi * 0.8 * sel.frequencies_hz[0] * t)
    # oracle: the full-order exact solution on the same samples (exact for a piecewise-linear
    # force at any step), so the difference is the truncation error alone
    with pytest.warns(Warning):
        full = simulate(cantilever, t, forces={"tip.uy": force})
    dofs = ["tip.uy", "beam.5.uy"]
    ref = np.asarray(full.displacement)[[cantilever.dofs.index(d) for d in dofs]]
    err = {}
    for sc in (True, False):
        r = reduced_time_response(cantilever, t, n_modes=3, forces={"tip.uy": force}, dofs=dofs, static_correction=sc)
        err[sc] = np.abs(r.displacement - ref).max() / np.abs(ref).max()
    assert err[True] < 5e-6 and err[False] > 10 * err[True]  # measured 6.4e-7 and 3.5e-5
    r = reduced_time_response(cantilever, t, n_modes=10, forces={"tip.uy": force}, dofs=dofs)
    assert np.abs(r.displacement - ref).max() < 1e-7 * np.abs(ref).max()  # measured 1.1e-8
    assert r.info["static_correction"] and r.dofs == tuple(dofs)
