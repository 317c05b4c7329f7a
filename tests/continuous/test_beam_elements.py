"""Beam finite elements: convergence rates to the exact roots, Timoshenko against the
published closed form, frames in any orientation, space frames, support motion, assembly."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import eigh

from vibrolab.continuous import euler_bernoulli_beam
from vibrolab.continuous.timoshenko import timoshenko_beam, timoshenko_vs_euler_bernoulli
from vibrolab.exceptions import ModelError, ParameterError, VibrolabWarning
from vibrolab.model.beam import bending_matrices
from vibrolab.model.frame import Frame, elements_needed
from vibrolab.model.section import circle, parse_section, rectangle, tube

E, RHO = 210e9, 7850.0
SEC = rectangle(0.02, 0.005)


def _frequencies(system):
    w2 = eigh(system.dense("stiffness_matrix"), system.dense("mass_matrix"), eigvals_only=True)
    return np.sqrt(np.clip(w2, 0, None)) / (2 * math.pi)


def _span(n, *, bc=("clamped", None), mass="consistent", angle=0.0, theory="euler-bernoulli", length=1.0):
    f = Frame("span")
    f.add_node("a", (0.0, 0.0))
    f.add_node("b", (length * math.cos(angle), length * math.sin(angle)))
    f.add_beam("s", "a", "b", section=SEC, youngs_modulus=E, density=RHO, n_elements=n, mass=mass, theory=theory)
    f.support("a", bc[0])
    if bc[1]:
        f.support("b", bc[1])
    return f


def _bending(freqs, exact):
    """The FE frequency nearest each exact bending frequency (axial modes lie far above)."""
    return np.array([freqs[np.argmin(np.abs(freqs - x))] for x in exact])


@pytest.mark.parametrize("mass, rate", [("consistent", 4.0), ("lumped", 2.0)])
def test_convergence_rate(mass, rate):
    exact = euler_bernoulli_beam(1.0, E, SEC.second_moment, SEC.area, RHO, boundary="clamped-free",
                                 n_modes=2).natural_frequencies_hz
    sizes = np.array([4, 8, 16, 32])
    err = np.array([abs(_bending(_frequencies(_span(n, mass=mass).build()), exact)[1] / exact[1] - 1) for n in sizes])
    slope = np.polyfit(np.log(1.0 / sizes), np.log(err), 1)[0]
    assert slope == pytest.approx(rate, abs=0.25)


def test_elements_needed_meets_its_tolerance():
    exact = euler_bernoulli_beam(1.0, E, SEC.second_moment, SEC.area, RHO, boundary="pinned-pinned",
                                 n_modes=8).natural_frequencies_hz
    for n_modes in (2, 5, 8):
        n = elements_needed(n_modes)
        fe = _bending(_frequencies(_span(n, bc=("pinned", "roller")).build()), exact[:n_modes])
        assert abs(fe[-1] / exact[n_modes - 1] - 1) <= 0.01
        coarse = _bending(_frequencies(_span(max(1, n // 2), bc=("pinned", "roller")).build()), exact[:n_modes])
        assert abs(coarse[-1] / exact[n_modes - 1] - 1) > 0.01  # the count is not wastefully high


def test_coarse_mesh_warns_with_the_count():
    f = _span(3)
    with pytest.warns(VibrolabWarning, match=f"at least {elements_needed(10)} elements"):
        f.warn_if_coarse(10)


def test_orientation_does_not_change_frequencies():
    a = _frequencies(_span(6).build())
    b = _frequencies(_span(6, angle=0.7).build())
    assert np.allclose(a, b, rtol=1e-10)


def test_space_frame_cantilever_bending_and_torsion():
    sec = circle(0.02)
    f = Frame("rod3d", dimension=3)
    f.add_node("a", (0, 0, 0)), f.add_node("b", (1.0, 0.3, 0.2))
    f.add_beam("s", "a", "b", section=sec, youngs_modulus=E, density=RHO, n_elements=20, orientation=(0, 0, 1))
    f.support("a", "clamped")
    freqs = _frequencies(f.build())
    length = math.sqrt(1 + 0.09 + 0.04)
    bend = euler_bernoulli_beam(length, E, sec.second_moment, sec.area, RHO, boundary="clamped-free",
                                n_modes=2).natural_frequencies_hz
    g = E / 2.6
    torsion = math.sqrt(g / RHO) / (4 * length)  # fixed–free shaft (Rao §8.4), J_t = I_p for a circle
    assert np.sum(np.abs(freqs / bend[0] - 1) < 1e-5) == 2  # the two bending planes, same frequency
    assert np.min(np.abs(freqs / torsion - 1)) < 1e-3


def test_timoshenko_pinned_matches_published_closed_form():
    # code_aster validation SDLL v2.04.302 (reference: Robert, Samtech report 121, 1996):
    # Ω = ρAL⁴ω²/EI = [(g+j)λ² + 1 − √((g−j)²λ⁴ + 2(g+j)λ² + 1)] / (2gj), λ = nπ,
    # j = I/(AL²), g = EI/(κAGL²) — an independent closed form of the same equations
    L, g_mod, kappa = 2.0, E / 2.6, 5 / 6
    sec = rectangle(0.1, 0.2)
    r = timoshenko_beam(L, E, g_mod, sec.area, sec.second_moment, RHO, shear_coefficient=kappa, n_modes=4)
    lam = np.arange(1, 5) * np.pi
    j = sec.second_moment / (sec.area * L**2)
    g = E * sec.second_moment / (kappa * sec.area * g_mod * L**2)
    big = ((g + j) * lam**2 + 1 - np.sqrt((g - j) ** 2 * lam**4 + 2 * (g + j) * lam**2 + 1)) / (2 * g * j)
    expect = np.sqrt(big * E * sec.second_moment / (RHO * sec.area * L**4))
    assert np.allclose(r.natural_frequencies, expect, rtol=1e-12)
    assert r.second_spectrum_frequencies[0] == pytest.approx(math.sqrt(kappa * g_mod * sec.area / (RHO * sec.second_moment)))
    assert np.all(r.second_spectrum_frequencies[1:] > r.cutoff_frequency)


def test_timoshenko_element_converges_to_exact():
    exact = timoshenko_beam(1.0, E, E / 2.6, SEC.area, SEC.second_moment, RHO, n_modes=3)
    for n, tol in ((40, 2e-4), (80, 5e-5)):
        fe = _bending(_frequencies(_span(n, bc=("pinned", "roller"), theory="timoshenko").build()),
                      exact.natural_frequencies_hz)
        assert np.allclose(fe, exact.natural_frequencies_hz, rtol=tol)
    cf = timoshenko_beam(0.2, E, E / 2.6, SEC.area, SEC.second_moment, RHO, boundary="clamped-free", n_modes=2)
    assert cf.method.startswith("exact") and np.all(cf.ratios < 1)


@pytest.mark.parametrize("bc", ["clamped-free", "clamped-clamped", "free-free", "clamped-pinned", "pinned-sliding",
                                "clamped-sliding", "sliding-free"])
@pytest.mark.parametrize("slenderness", [5.0, 10.0, 30.0])
def test_timoshenko_exact_determinant_against_converged_elements(bc, slenderness):
    # independent: 100/200 Timoshenko elements, Richardson-extrapolated (h²), vs the exact
    # frequency determinant, both spectra; E/G = 2.6, κ = 5/6, unit section (L = L/r)
    from vibrolab.continuous.timoshenko import _fe_frequencies

    r = timoshenko_beam(slenderness, 2.6, 1.0, 1.0, 1.0, 1.0, boundary=bc, n_modes=4)
    fe = _fe_frequencies(slenderness, 2.6, 5 / 6, 1.0, 1.0, bc, 4)
    assert np.allclose(r.natural_frequencies, fe, rtol=2e-7)
    # the pinned–pinned determinant reproduces the closed form too (below the cut-off)
    if bc == "clamped-free":
        from vibrolab.continuous._timoshenko_exact import exact_frequencies

        pp = timoshenko_beam(slenderness, 2.6, 1.0, 1.0, 1.0, 1.0, n_modes=2)
        w = exact_frequencies(("pinned", "pinned"), slenderness, 2.6, 5 / 6, 1.0, 1.0, 1,
                              omega_scale=math.sqrt(2.6 / slenderness**4))
        assert w[0] == pytest.approx(pp.natural_frequencies[0], rel=1e-12)


def test_slenderness_limits_pinned():
    # Timoshenko's first-order correction ω_T/ω_EB ≈ 1 − ½ (nπ r/L)² (1 + E/(κG)) (Timoshenko
    # 1921; Rao §8.18) holds for slender beams; the exact ratio tends to it as L/r grows
    c = timoshenko_vs_euler_bernoulli([5, 10, 20, 50, 100], n_modes=2)
    approx = 1 - 0.5 * (np.pi / c.slenderness) ** 2 * (1 + 2.6 / (5 / 6))
    assert abs(c.ratios[-1, 0] - approx[-1]) < 1e-5
    assert np.all(np.diff(c.ratios[:, 0]) > 0) and c.ratios[0, 0] < 0.7
    assert 40 < c.departure_1_percent[0] < 60


def test_support_motion_is_rigid_at_zero_frequency():
    f = Frame("base")
    f.add_node("a", (0, 0)), f.add_node("b", (1, 0))
    f.add_beam("s", "a", "b", section=SEC, youngs_modulus=E, density=RHO, n_elements=4)
    f.support("a", "clamped", base="shaker")
    s = f.build()
    q = np.linalg.solve(s.dense("stiffness_matrix"), s.base_stiffness[:, 0])
    uy = [i for i, d in enumerate(s.dofs) if d.endswith(".uy")]
    others = [i for i in range(s.n_dof) if i not in uy]
    assert np.allclose(q[uy], 1.0) and np.allclose(q[others], 0.0, atol=1e-12)


def test_ten_thousand_elements_assemble_sparse():
    # its speed is measured in benchmarks/bench_scale.py ("assembly"), not here
    f = Frame("long")
    f.add_node("a", (0, 0)), f.add_node("b", (100, 0))
    f.add_beam("s", "a", "b", section=SEC, youngs_modulus=E, density=RHO, n_elements=10_000)
    f.support("a", "pinned"), f.support("b", "roller")
    s = f.build()
    assert s.is_sparse and s.stiffness_matrix.nnz < 40 * s.n_dof


def test_element_matrices_are_public_and_symmetric():
    k, m = bending_matrices([0.5, 1.0], 2.0, 3.0, shear_rigidity=10.0, rotary_inertia=0.1)
    assert k.shape == m.shape == (2, 4, 4)
    assert np.allclose(k, np.transpose(k, (0, 2, 1))) and np.all(np.linalg.eigvalsh(m) > 0)
    # rigid translation and rotation cost no strain energy
    rigid = np.array([[1, 0, 1, 0], [0, 1, 0.5, 1]], float).T
    assert np.allclose(k[0] @ rigid, 0, atol=1e-12)


@pytest.mark.parametrize("spec, match", [
    ("rect:b=0mm,h=5mm", "width b must be positive"), ("rect:b=-2mm,h=5mm", "must be positive"),
    ("tube:D=20mm,d=20mm", "inner diameter d must be smaller"), ("tube:D=20mm,d=30mm", "must be smaller"),
    ("hexagon:a=2mm", "shape must be one of"), ("rect:b=2mm", "needs b, h"), ("rect", "must look like"),
    ("rect:b=20mm,h=5mm,h=6mm", "h given twice")])
def test_bad_sections(spec, match):
    with pytest.raises(ParameterError, match=match):
        parse_section(spec)


def test_section_properties():
    s = parse_section("rect:b=20mm,h=5mm")
    assert s.area == pytest.approx(1e-4) and s.second_moment == pytest.approx(0.02 * 0.005**3 / 12)
    t = tube(0.06, 0.05)
    assert t.second_moment == pytest.approx(math.pi * (0.06**4 - 0.05**4) / 64)
    with pytest.raises(ModelError, match="unknown node"):
        Frame().add_beam("x", "a", "b", section=s, youngs_modulus=E, density=RHO)


@pytest.mark.parametrize("bc", ["pinned-pinned", "clamped-clamped", "free-free", "clamped-sliding"])
def test_convergence_study_rates(bc):
    from vibrolab.continuous.convergence import fe_convergence

    r = fe_convergence(bc, mode=2, n_elements=(4, 8, 16, 32))
    assert r.rates["consistent"] == pytest.approx(4.0, abs=0.15)
    assert r.rates["lumped"] == pytest.approx(2.0, abs=0.2)


def _inclined_frame(n):
    f = Frame("inclined")
    f.add_node("a", (0, 0)), f.add_node("b", (3.0, 1.0))
    f.add_beam("s", "a", "b", section=SEC, youngs_modulus=E, density=RHO, n_elements=n)
    f.support("a", "clamped", base="shaker"), f.support("b", "roller")
    f.add_mass("b", 3.0), f.add_spring("b.ux", 1e4)
    return f


def test_frame_through_the_builder_matches_the_vectorised_assembly():
    import scipy.sparse as sp

    from vibrolab.model.builder import Model

    f = _inclined_frame(12)
    direct = f.build()
    model = Model("via builder")
    f.add_to(model)
    built = model.build(sparse=True)
    assert built.dofs == direct.dofs
    for attr in ("stiffness_matrix", "mass_matrix"):
        a, b = sp.csr_matrix(getattr(direct, attr)), sp.csr_matrix(getattr(built, attr))
        assert abs(a - b).max() <= 1e-12 * abs(a).max()


def test_frame_base_stiffness_through_the_builder():
    from vibrolab.model.builder import Model

    f = _inclined_frame(3)
    model = Model("via builder")
    f.add_to(model)
    assert np.allclose(model.build().base_stiffness, f.build().base_stiffness, rtol=1e-12, atol=0)


def test_frame_combines_with_builder_parts():
    from vibrolab.analysis.modal import modal_analysis
    from vibrolab.model.builder import Model

    # a 1 kg mass on a 1 kN/m spring hung from the tip of a very stiff cantilever: ≈ √(k/m)
    f = Frame("stiff")
    f.add_node("root", (0, 0)), f.add_node("tip", (0.2, 0))
    f.add_beam("b", "root", "tip", section=rectangle(0.05, 0.05), youngs_modulus=E, density=RHO, n_elements=4)
    f.support("root", "clamped")
    model = Model("beam and mass")
    f.add_to(model)
    model.add_mass("bob", 1.0)
    model.add_spring("hanger", ("tip.uy", "bob"), 1e3)
    r = modal_analysis(model.build(), n_modes=1)
    assert r.natural_frequencies[0] == pytest.approx(math.sqrt(1e3), rel=1e-3)


def test_a_mesh_too_large_is_refused_before_allocating():
    f = Frame("huge")
    f.add_node("a", (0, 0)), f.add_node("b", (1, 0))
    f.add_beam("s", "a", "b", section=SEC, youngs_modulus=E, density=RHO, n_elements=5_000_000)
    f.support("a", "clamped")
    with pytest.raises(ModelError, match=r"asks for 180,000,000 matrix entries; the limit is 8,388,608 \(233,016 elements"):
        f.build()


def test_fe_check_mesh_lists_bending_modes_only():
    """A thick cantilever (L/h = 4).  The check mesh holds ux at both ends, so a free interior ux
    would add the modes of a fixed–fixed rod, the first at c/(2L), between bending modes 2 and 3.
    Every node's axial dof must be held, or that rod mode enters the bending list (round 4: with
    2 elements mode 3 read 14.26 kHz, an axial mode, 22 % under bending mode 3)."""
    from vibrolab.continuous.convergence import fe_beam_frequencies
    from vibrolab.continuous.beam import euler_bernoulli_beam

    length, e, rho, b, h = 0.2, 210e9, 7850.0, 0.02, 0.05
    i, a = b * h**3 / 12, b * h
    axial_hz = math.sqrt(e / rho) / (2 * length)  # fixed–fixed rod, f1 = c/(2L) (Rao, Mechanical Vibrations, Table 8.1)
    exact = euler_bernoulli_beam(length, e, i, a, rho, boundary="clamped-free", n_modes=4).natural_frequencies_hz
    assert exact[1] < axial_hz < exact[2]
    fe = fe_beam_frequencies(length, e, i, a, rho, boundary="clamped-free", n_elements=16, n_modes=4)
    np.testing.assert_allclose(fe, exact, rtol=1e-3)  # cubic elements (mode 4: 1.5e-4 at 16); no rod mode among them
