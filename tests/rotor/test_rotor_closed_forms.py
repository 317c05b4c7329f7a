"""Rotor physics against closed forms (REFERENCE §12; Childs 1993; Friswell et al. 2010).

Every oracle here is a formula written out in the test, never the rotor code's own output."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from vibrolab.analysis.state_space import complex_modes
from vibrolab.exceptions import ModelError
from vibrolab.rotor.campbell import campbell, synchronous_critical_speeds
from vibrolab.rotor.elements import disk_matrices, shaft_element_matrices
from vibrolab.rotor.jeffcott import JeffcottRotor
from vibrolab.rotor.model import Bearing, Disk, Rotor, ShaftElement
from vibrolab.rotor.modes import rotor_modes
from vibrolab.rotor.unbalance import unbalance_response


def test_jeffcott_closed_forms():
    j = JeffcottRotor(mass=10.0, shaft_stiffness=4e6, damping=200.0, bearing_stiffness=8e6)
    ke = 1 / (1 / 4e6 + 1 / 16e6)
    assert j.effective_stiffness == pytest.approx(ke, rel=1e-15)
    assert j.critical_speed == pytest.approx(math.sqrt(ke / 10), rel=1e-15)
    s = np.array([0.5, 1.0, 2.0])
    zeta = 200 / (2 * math.sqrt(ke * 10))
    r = 1e-4 * s**2 / np.sqrt((1 - s**2) ** 2 + (2 * zeta * s) ** 2)
    assert np.allclose(j.unbalance_amplitude(s * j.critical_speed, 1e-4), r, rtol=1e-12)
    assert float(j.unbalance_phase(j.critical_speed)) == pytest.approx(math.pi / 2, abs=1e-12)


def test_jeffcott_state_space_equals_closed_form_response():
    """The 2-dof fixed-frame model solved directly reproduces |r| = e s²/√((1−s²)² + (2ζs)²)."""
    j = JeffcottRotor(mass=5.0, shaft_stiffness=2e6, damping=300.0)
    e = 2e-5
    for speed in (0.3 * j.critical_speed, j.critical_speed, 2.5 * j.critical_speed):
        M, C, K = j.matrices(speed)
        F = j.mass * e * speed**2 * np.array([1, -1j])
        q = np.linalg.solve(K - speed**2 * M + 1j * speed * C, F)
        assert abs(q[0]) == pytest.approx(float(j.unbalance_amplitude(speed, e)), rel=1e-10)
        assert abs(q[1]) == pytest.approx(abs(q[0]), rel=1e-12)  # isotropic: a circular orbit


@pytest.mark.parametrize("c_e,c_i", [(100.0, 50.0), (40.0, 200.0)])
def test_internal_damping_onset(c_e, c_i):
    """Forward whirl goes unstable exactly at Ω = ω_n (1 + c_e/c_i)."""
    j = JeffcottRotor(mass=3.0, shaft_stiffness=1.2e6, damping=c_e, internal_damping=c_i)
    onset = j.critical_speed * (1 + c_e / c_i)
    assert j.internal_damping_onset == pytest.approx(onset, rel=1e-15)
    for factor, stable in ((0.999, True), (1.001, False)):
        modes = complex_modes(*j.matrices(factor * onset))
        assert modes.stable is stable


def test_cross_coupling_onset():
    """With k_xy = −k_yx = q the limit is q = c ω_n (the damped forward root reaches Re λ = 0)."""
    base = JeffcottRotor(mass=3.0, shaft_stiffness=1.2e6, damping=80.0)
    q_onset = base.damping * base.critical_speed
    for factor, stable in ((0.999, True), (1.001, False)):
        j = JeffcottRotor(mass=3.0, shaft_stiffness=1.2e6, damping=80.0, cross_coupling=factor * q_onset)
        assert complex_modes(*j.matrices(0.0)).stable is stable


def _disk_on_springs(Ip, Id, *, m=20.0, k=1e6, kt=1.6e5):
    """A rigid disk on translational springs k and tilt springs kθ (4 dof: x, y, sx, sy)."""
    M, G = disk_matrices(m, Ip, Id)
    return M, G, np.diag([k, k, kt, kt])


@pytest.mark.parametrize("speed", [0.0, 300.0, 1500.0])
def test_gyroscopic_splitting_of_a_rigid_disk(speed):
    """Translation ω = √(k/m) at every speed; tilt ω from Id ω² ∓ Ip Ω ω − kθ = 0 (REFERENCE §12)."""
    m, k, kt, Ip, Id = 20.0, 1e6, 1.6e5, 0.4, 0.3
    M, G, K = _disk_on_springs(Ip, Id, m=m, k=k, kt=kt)
    modes = complex_modes(M, speed * G, K)
    forward = (Ip * speed + math.sqrt((Ip * speed) ** 2 + 4 * Id * kt)) / (2 * Id)
    backward = (-Ip * speed + math.sqrt((Ip * speed) ** 2 + 4 * Id * kt)) / (2 * Id)
    translation = math.sqrt(k / m)
    expected = sorted([translation, translation, forward, backward])
    assert np.allclose(modes.damped_frequencies, expected, rtol=1e-12)
    if speed > 0:
        from vibrolab.rotor.modes import whirl_direction

        for lam, shape in zip(modes.eigenvalues, modes.right.T):
            if abs(lam.imag - forward) < 1e-9 * forward:
                assert whirl_direction(shape) == "forward"
            if abs(lam.imag - backward) < 1e-9 * backward:
                assert whirl_direction(shape) == "backward"


def test_forward_tilt_critical_only_when_id_exceeds_ip():
    from vibrolab.rotor.campbell import forward_synchronous_roots

    m, k, kt = 20.0, 1e6, 1.6e5
    crit = forward_synchronous_roots(*_disk_on_springs(0.2, 0.5, m=m, k=k, kt=kt), n_modes=4)
    expected = np.array([math.sqrt(k / m), math.sqrt(kt / (0.5 - 0.2))])
    near = np.abs(crit[:, None] - expected[None, :]) <= 1e-10 * expected
    assert near.any(axis=1).all() and near.any(axis=0).all()
    crit = forward_synchronous_roots(*_disk_on_springs(0.6, 0.3, m=m, k=k, kt=kt), n_modes=4)  # thin disk, Ip = 2 Id
    assert np.allclose(crit, math.sqrt(k / m), rtol=1e-12)  # only the translational critical remains


def _fe_rigid_rotor(Ip, Id, *, k=2e6, a=0.2, m=20.0):
    """A disk at the centre of a short, stiff (E ×100), light shaft on two soft bearings ±a from it."""
    shaft = [ShaftElement(a / 2, 0.15, E=2.11e13, G=8.12e12, rho=1e-2) for _ in range(4)]
    return Rotor(shaft, [Disk(2, m, Ip, Id)], [Bearing(0, kxx=k), Bearing(4, kxx=k)], name="rigid rotor")


def test_fe_rotor_on_soft_bearings_is_the_rigid_rotor():
    """The FE chain (shaft elements, disk, bearings, state space) reproduces the rigid-rotor
    closed forms up to the shaft's compliance and mass (bearings 2e6 N/m vs shaft ≈ 4e11 N/m)."""
    k, a, m, Ip, Id, speed = 2e6, 0.2, 20.0, 0.4, 0.3, 1200.0
    rotor = _fe_rigid_rotor(Ip, Id, k=k, a=a, m=m)
    modes = rotor_modes(rotor, speed, n_modes=4, method="full")
    kt = 2 * k * a**2
    forward = (Ip * speed + math.sqrt((Ip * speed) ** 2 + 4 * Id * kt)) / (2 * Id)
    backward = (-Ip * speed + math.sqrt((Ip * speed) ** 2 + 4 * Id * kt)) / (2 * Id)
    assert np.allclose(modes.damped_natural_frequencies, sorted([math.sqrt(2 * k / m)] * 2 + [forward, backward]), rtol=2e-5)
    cd = campbell(_fe_rigid_rotor(0.2, 0.5, k=k, a=a, m=m), np.linspace(0, 3000, 31), n_modes=4)
    found = [c.speed for c in cd.critical_speeds if c.whirl == "forward"]
    assert any(abs(s - math.sqrt(kt / 0.3)) < 2e-5 * s for s in found)
    assert any(abs(s - math.sqrt(2 * k / m)) < 2e-5 * s for s in found)


def test_fe_rotor_unbalance_equals_jeffcott():
    """A light shaft with a heavy centre disk behaves as a Jeffcott rotor with k = 48EI/L³."""
    E, d, L, m = 2e11, 0.02, 1.0, 25.0
    I = math.pi * d**4 / 64
    rho = 1e-6  # massless shaft
    shaft = [ShaftElement(L / 4, d, E=E, G=E / 2.6, rho=rho, shear=False) for _ in range(4)]
    rotor = Rotor(shaft, [Disk(2, m, 0.0, 0.0)], [Bearing(0, kxx=1e14), Bearing(4, kxx=1e14)])
    j = JeffcottRotor(mass=m, shaft_stiffness=48 * E * I / L**3, bearing_stiffness=1e14)
    speeds = np.linspace(0.23, 2.97, 15) * j.critical_speed  # undamped: keep off s = 1
    resp = unbalance_response(rotor, [(2, m * 1e-5, 0.0)], speeds, probe=2)
    assert np.allclose(resp.major_axis, j.unbalance_amplitude(speeds, 1e-5), rtol=1e-6)
    assert rotor_modes(rotor, 0.0, n_modes=1).natural_frequencies[0] == pytest.approx(j.critical_speed, rel=1e-6)


def test_peak_amplification_factor_is_q():
    """AF by the half-power method equals Q = 1/(2ζ) for a lightly damped Jeffcott rotor."""
    m, k, zeta = 10.0, 1e6, 0.02
    c = 2 * zeta * math.sqrt(k * m)
    rotor = Rotor([ShaftElement(0.1, 0.15, E=2.11e13, G=8.12e12, rho=1e-3)] * 2, [Disk(1, m, 0.0, 0.0)],
                  [Bearing(0, kxx=k / 2, cxx=c / 2), Bearing(2, kxx=k / 2, cxx=c / 2)])
    wn = math.sqrt(k / m)
    resp = unbalance_response(rotor, [(1, 1e-4, 0.0)], np.linspace(0.5, 1.5, 2001) * wn, probe=1)
    (peak,) = resp.peaks
    # unbalance peak sits at ω_n/√(1−2ζ²); half-power width of the s²-weighted curve ≈ 2ζω_n
    assert peak.speed == pytest.approx(wn / math.sqrt(1 - 2 * zeta**2), rel=1e-5)
    assert peak.amplification_factor == pytest.approx(1 / (2 * zeta), rel=0.01)  # shaft compliance 2e-4


def test_element_matrices_are_consistent():
    M, K, G = shaft_element_matrices(0.3, 0.06, 0.02, E=2e11, G=8e10, rho=7800)
    assert np.allclose(M, M.T) and np.allclose(K, K.T) and np.allclose(G, -G.T)
    # rigid translation carries the element's mass and no strain energy
    t = np.array([1, 0, 0, 0, 1, 0, 0, 0.0])
    assert t @ M @ t == pytest.approx(7800 * math.pi * (0.06**2 - 0.02**2) / 4 * 0.3, rel=1e-12)
    assert np.allclose(K @ t, 0, atol=1e-6 * np.abs(K).max())
    # rigid rotation about the element's centre (x = (z − L/2)θ, slope θ): no strain energy either
    r = np.array([-0.15, 0, 1, 0, 0.15, 0, 1, 0.0])
    assert np.allclose(K @ r, 0, atol=1e-6 * np.abs(K).max())
    assert np.all(scipy.linalg.eigvalsh(M) > 0)


def test_bad_input_is_refused_with_the_place():
    shaft = [ShaftElement(0.25, 0.05) for _ in range(3)]
    with pytest.raises(ModelError, match=r"bearing .*node 7.*no such node"):
        Rotor(shaft, [], [Bearing(7, kxx=1e6)])
    with pytest.raises(ValueError, match="polar inertia .* exceeds twice the diametral"):
        disk_matrices(10.0, 2.5, 1.0)
    with pytest.raises(ValueError, match="non-negative"):
        disk_matrices(10.0, -1.0, 1.0)
    with pytest.raises(ValueError, match="inner diameter .* smaller than the outer"):
        shaft_element_matrices(0.2, 0.05, 0.06, E=2e11, G=8e10, rho=7800)
    rotor = Rotor(shaft, [], [Bearing(0, kxx=1e6), Bearing(3, kxx=1e6)])
    with pytest.raises(ModelError, match="descending range is refused"):
        campbell(rotor, [300.0, 200.0, 100.0])
    cd = campbell(rotor, [100.0, 200.0, 300.0], n_modes=2)  # a range that excludes 0 is fine
    assert cd.damped_natural_frequencies.shape == (3, 2)
    with pytest.raises(ModelError, match="no node"):
        unbalance_response(rotor, [(9, 1e-4, 0.0)], [100.0], probe=1)


def test_stability_screen_threshold_is_c_omega_n():
    """A Jeffcott-like FE rotor: the screen's Q₀ (δ = 0) equals c·ω_n of the closed form."""
    from vibrolab.rotor.stability import stability_screen

    m, k, c = 10.0, 1e6, 400.0
    rotor = Rotor([ShaftElement(0.1, 0.15, E=2.11e13, G=8.12e12, rho=1e-3)] * 2, [Disk(1, m, 0.0, 0.0)],
                  [Bearing(0, kxx=k / 2, cxx=c / 2), Bearing(2, kxx=k / 2, cxx=c / 2)])
    screen = stability_screen(rotor, 0.0, node=1, max_cross_coupling=2 * c * math.sqrt(k / m), points=41)
    assert screen.threshold == pytest.approx(c * math.sqrt(k / m), rel=2e-5)  # refined root; shaft flexibility 6e-6
    assert screen.logarithmic_decrements[0] == pytest.approx(2 * math.pi * c / (2 * math.sqrt(k * m)) /
                                                             math.sqrt(1 - (c / (2 * math.sqrt(k * m))) ** 2), rel=1e-4)
