"""Beam models at size (issue #20): block assembly, the truncated modal basis, truncated FRF
and time response checked against independent solves (sparse direct LU, dense eigh, the
exact full-modal time solver).  No timing asserts (benchmarks/bench_scale.py has the figures)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from vibrolab.analysis.modal_basis import modal_basis
from vibrolab.analysis.time import simulate
from vibrolab.analysis.truncated_frf import truncated_frequency_response
from vibrolab.analysis.truncated_time import truncated_time_response
from vibrolab.exceptions import ModelError
from vibrolab.model.beam import space_frame_matrices
from vibrolab.model.frame import Frame
from vibrolab.model.section import rectangle


def cantilever(n_el=100, beta=1e-5):
    f = Frame("cantilever")
    f.add_node("root", (0.0, 0.0))
    f.add_node("tip", (1.0, 0.0))
    f.add_beam("beam", "root", "tip", section="rect:b=20mm,h=5mm", youngs_modulus=210e9, density=7850.0,
               n_elements=n_el)
    f.support("root", "clamped")
    f.set_rayleigh_damping(0.0, beta)
    return f.build()


def direct(system, f_hz, inp, outs):
    """Receptance by a sparse LU of K − ω²M + iωC per frequency (independent of the modes)."""
    K, M, C = (sp.csc_matrix(a) for a in (system.stiffness_matrix, system.mass_matrix, system.damping_matrix))
    b = np.zeros(system.n_dof, dtype=complex)
    b[system.dofs.index(inp)] = 1.0
    rows = [system.dofs.index(o) for o in outs]
    return np.array([splu((K - (2 * np.pi * f) ** 2 * M + 2j * np.pi * f * C).tocsc()).solve(b)[rows]
                     for f in f_hz]).T


def test_block_assembly_matches_element_by_element_sum():
    """A small space frame (two beams at an angle, orientations differ, one clamped node)
    against K, M summed element by element with a plain loop from the element matrices."""
    f = Frame("bent", dimension=3)
    f.add_node("a", (0.0, 0.0, 0.0)); f.add_node("b", (1.0, 0.0, 0.0)); f.add_node("c", (1.0, 0.8, 0.3))
    f.add_beam("ab", "a", "b", section="tube:D=30mm,d=24mm", youngs_modulus=210e9, density=7850.0, n_elements=3)
    f.add_beam("bc", "b", "c", section="rect:b=20mm,h=10mm", youngs_modulus=70e9, density=2700.0, n_elements=2,
               orientation=(1.0, 0.0, 0.0))
    f.support("a", "clamped")
    s = f.build()
    names = ["a", "b", "c", "ab.1", "ab.2", "bc.1"]
    pos = {"a": np.zeros(3), "b": np.array([1.0, 0, 0]), "c": np.array([1.0, 0.8, 0.3])}
    for i in (1, 2):
        pos[f"ab.{i}"] = pos["a"] + (pos["b"] - pos["a"]) * i / 3
    pos["bc.1"] = pos["b"] + (pos["c"] - pos["b"]) / 2
    n = 6 * len(names)
    K, M = np.zeros((n, n)), np.zeros((n, n))
    for beam, chain in ((f.beams[0], ["a", "ab.1", "ab.2", "b"]), (f.beams[1], ["b", "bc.1", "c"])):
        sec = beam.section
        for p, q in zip(chain[:-1], chain[1:]):
            ke, me = space_frame_matrices(pos[p], pos[q], area=sec.area, second_moment_y=sec.second_moment_y,
                                          second_moment_z=sec.second_moment, torsion_constant=sec.torsion_constant,
                                          youngs_modulus=beam.youngs_modulus, shear_modulus=beam.shear_modulus,
                                          density=beam.density, orientation=beam.orientation)
            g = [6 * names.index(p) + k for k in range(6)] + [6 * names.index(q) + k for k in range(6)]
            K[np.ix_(g, g)] += ke[0]
            M[np.ix_(g, g)] += me[0]
    labels = [f"{nm}.{d}" for nm in names for d in ("ux", "uy", "uz", "rx", "ry", "rz")]
    idx = [labels.index(d) for d in s.dofs]
    assert len(idx) == n - 6
    np.testing.assert_allclose(s.stiffness_matrix.toarray(), K[np.ix_(idx, idx)], rtol=0, atol=1e-12 * np.abs(K).max())
    np.testing.assert_allclose(s.mass_matrix.toarray(), M[np.ix_(idx, idx)], rtol=0, atol=1e-12 * np.abs(M).max())


def test_sparse_basis_matches_dense_eigh_and_keeps_the_factor():
    s = cantilever()
    basis = modal_basis(s, 10)
    assert basis.method == "sparse" and basis._solve is not None and basis.proportional
    # oracle: the Euler–Bernoulli closed form ω_n = (β_nL)² √(EI/(ρA L⁴)) (Blevins, Formulas for
    # Natural Frequency and Mode Shape, table 8-1); 100 cubic elements are within 0.0624 (n/N)⁴
    # of it (frame.elements_needed), 1.6e-7 at n = 4 — below the 6e-7 a dense eigh loses here
    # (its ω² error ≈ ε·ω²_max, Weyl), which is why dense eigh is not the oracle
    sec = rectangle(0.02, 0.005)
    beta_l = np.array([1.875104068711961, 4.694091132974175, 7.854757438237613, 10.99554073487547])
    w_exact = beta_l**2 * np.sqrt(210e9 * sec.second_moment / (7850.0 * sec.area))
    np.testing.assert_allclose(np.sqrt(basis.omega2[:4]), w_exact, rtol=0.0624 * (4 / 100) ** 4)
    mm = basis.shapes.T @ (s.mass_matrix @ basis.shapes)
    np.testing.assert_allclose(mm, np.eye(10), atol=1e-9)
    b = np.zeros(s.n_dof); b[s.dofs.index("tip.uy")] = 1.0
    np.testing.assert_allclose(s.stiffness_matrix @ basis.static_solve(b), b, atol=1e-9)


def test_truncated_frf_against_sparse_direct_solve():
    """10 of 300 modes: with the static correction the error below mode 10 is orders smaller
    than without; both against the independent direct solve."""
    s = cantilever()
    basis = modal_basis(s, 10)
    fn = basis.natural_frequencies_hz
    check = np.array([0.2 * fn[0], 0.5 * (fn[2] + fn[3]), 0.5 * (fn[7] + fn[8])])
    outs = ["tip.uy", "beam.50.uy", "beam.50.rz"]
    ref = direct(s, check, "tip.uy", outs)
    err = {}
    for corr in (True, False):
        h = truncated_frequency_response(s, check, basis=basis, inputs="tip.uy", outputs=outs,
                                         static_correction=corr).values[:, 0, :]
        err[corr] = np.max(np.abs(h - ref) / np.max(np.abs(ref), axis=0), axis=0)
    # well below the retained modes the correction removes the missing static flexibility
    # (errors 1e-4 and 1e-2 without it); near mode 9 of 10 the discarded modes' inertia remains
    assert err[True][0] < 1e-7 and err[True][1] < 1e-3, err
    assert err[False][0] > 1e-5 and err[False][1] > 1e-3, err
    assert np.all(err[True] < 0.5 * err[False]), err
    # the same numbers without a precomputed basis
    h2 = truncated_frequency_response(s, check, n_modes=10, inputs="tip.uy", outputs=outs)
    np.testing.assert_allclose(h2.values[:, 0, :], ref, rtol=1e-4 * 10, atol=1e-4 * np.abs(ref).max())


@pytest.mark.filterwarnings("ignore:time step dt")
def test_truncated_time_response_against_exact_full_solver():
    """A slow half-sine knock at the tip: 8 modes + static correction against the exact
    all-mode recurrence (``simulate``); without the correction the error is much larger."""
    s = cantilever(60)
    basis = modal_basis(s, 8)
    dt = 1.0 / (20 * basis.natural_frequencies_hz[-1])
    t = np.arange(3001) * dt
    width = 3.0 / basis.natural_frequencies_hz[0]
    force = np.where(t < width, np.sin(np.pi * t / width), 0.0)
    outs = ["tip.uy", "beam.30.uy"]
    exact = simulate(s, t, forces={"tip.uy": force}).dof_response(outs)
    scale = np.abs(exact).max()
    err = {}
    for corr in (True, False):
        r = truncated_time_response(s, t, forces={"tip.uy": force}, outputs=outs, basis=basis,
                                    quantities=("displacement", "velocity"), static_correction=corr)
        assert r.displacement.shape == (2, t.size) and r.dofs == tuple(outs)
        err[corr] = np.abs(r.displacement - exact).max() / scale
    assert err[True] < 0.02 * err[False], err  # 2.7e-7 vs 7.1e-5 when written
    assert err[True] < 1e-6, err


def test_rigid_body_model_has_no_static_correction():
    f = Frame("free")
    f.add_node("a", (0.0, 0.0)); f.add_node("b", (1.0, 0.0))
    f.add_beam("ab", "a", "b", section="rect:b=20mm,h=5mm", youngs_modulus=210e9, density=7850.0, n_elements=80)
    s = f.build()
    basis = modal_basis(s, 8)
    assert np.sum(basis.omega2 < 1e-6 * basis.omega2.max()) == 3  # two translations and a rotation
    with pytest.raises(ModelError, match="rigid-body"):
        truncated_frequency_response(s, [1.0], basis=basis, inputs="b.uy", outputs="b.uy")
