"""Pedestals (support masses between bearings and ground) against closed forms.

A rigid disk m at the middle of a massless shaft (mid-span stiffness k_s = 48EI/L³, Euler–
Bernoulli) on two bearings k_b, each on a pedestal m_p with stiffness k_p to ground.  The
symmetric (translational) motion is a 2-mass chain per direction (Friswell et al. 2010, §5.6):

    m u'' + k₁(u − v) = 0,   2m_p v'' + k₁(v − u) + 2k_p v = 0,   1/k₁ = 1/k_s + 1/(2k_b)

(the journals are massless: k_s(u − w) = 2k_b(w − v)); in the antisymmetric motion the massless
shaft pivots freely about the disk (I_d = 0), so each pedestal rings alone at √(k_p/m_p).
The shaft's density is made tiny: its mass biases the frequencies by ≈ 0.25·m_shaft/m.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from vibrolab.exceptions import ModelError
from vibrolab.rotor.campbell import campbell, synchronous_critical_speeds
from vibrolab.rotor.model import Bearing, Disk, Pedestal, Rotor, ShaftElement
from vibrolab.rotor.modes import rotor_modes
from vibrolab.rotor.unbalance import unbalance_response

M_DISK, KB, M_PED = 20.0, 5e7, 8.0
L, D, E = 0.8, 0.06, 211e9
KS = 48 * E * (math.pi * D**4 / 64) / L**3
K1 = 1 / (1 / KS + 1 / (2 * KB))


def _rotor(rho, kpx, kpy, cp=0.0):
    shaft = [ShaftElement(L / 2, D, E=E, G=81.2e9, rho=rho, shear=False, rotary_inertia=False, gyroscopic=False)] * 2
    ped = Pedestal(M_PED, kpx, kpy, cxx=cp)
    return Rotor(shaft, [Disk(1, M_DISK, 0.0, 0.0)],
                 [Bearing(0, kxx=KB, pedestal=ped, name="de"), Bearing(2, kxx=KB, pedestal=ped, name="nde")])


def _chain(kp):
    """The 2×2 closed form: ω² of [[k₁, −k₁], [−k₁, k₁ + 2k_p]] against diag(m, 2m_p)."""
    w2 = scipy.linalg.eigh(np.array([[K1, -K1], [-K1, K1 + 2 * kp]]), np.diag([M_DISK, 2 * M_PED]), eigvals_only=True)
    return list(np.sqrt(w2))


def _exact(kpx, kpy):
    return np.sort(_chain(kpx) + _chain(kpy) + [math.sqrt(kpx / M_PED), math.sqrt(kpy / M_PED)])


@pytest.mark.parametrize("kpx, kpy", [(5e6, 5e6), (5e6, 2e6)])
def test_natural_frequencies_are_the_two_mass_chain(kpx, kpy):
    """Undamped, non-spinning: the synchronous pencil K φ = ω² M φ to 1e-9 (shaft mass bias 7e-14
    at ρ = 1e-8 kg/m³); the state-space modes to 1e-8 (ρ = 1e-4: bias 7e-10, plus the rounding of a
    state matrix whose shaft modes reach 10⁸ rad/s)."""
    exact = _exact(kpx, kpy)
    f = synchronous_critical_speeds(_rotor(1e-8, kpx, kpy), n_modes=6)
    assert f == pytest.approx(exact, rel=1e-9)
    modes = rotor_modes(_rotor(1e-4, kpx, kpy), 0.0, n_modes=6, method="full")
    assert np.sort(modes.natural_frequencies) == pytest.approx(exact, rel=1e-8)
    if kpx == kpy:  # isotropic: forward/backward circle pairs
        assert sorted(modes.whirl) == ["backward"] * 3 + ["forward"] * 3
    else:           # x and y chains apart: planar modes
        assert set(modes.whirl) == {"mixed"}


def test_pedestal_lowers_the_critical_speed():
    """The 1× critical of the isotropic rotor (no gyroscopics) is the first chain frequency —
    below √(k₁/m) of the same rotor on rigid supports."""
    rotor = _rotor(1e-4, 5e6, 5e6)
    w1 = _chain(5e6)[0]
    cd = campbell(rotor, np.linspace(0.0, 2 * w1, 41), n_modes=4, method="full")
    crit = [c.speed for c in cd.critical_speeds]
    assert crit[0] == pytest.approx(w1, rel=1e-8)
    assert w1 < 0.95 * math.sqrt(K1 / M_DISK)  # 196.2 against 208.7 rad/s on rigid supports
    rigid = Rotor(rotor.shaft, rotor.disks, (Bearing(0, kxx=KB), Bearing(2, kxx=KB)))
    assert synchronous_critical_speeds(rigid, n_modes=1)[0] == pytest.approx(math.sqrt(K1 / M_DISK), rel=1e-8)


def test_unbalance_response_with_pedestal_damping():
    """Disk response to U at the disk equals the damped chain [[k₁ − Ω²m, −k₁], [−k₁, k₁ + 2k_p
    + 2iΩc_p − 2Ω²m_p]] (u, v) = (UΩ², 0); the orbit is a forward circle (x = iy... |x| = |y|)."""
    kp, cp, U = 5e6, 4e3, 1e-4
    rotor = _rotor(1e-4, kp, kp, cp)
    speeds = np.array([50.0, 150.0, 196.0, 300.0, 1500.0])
    resp = unbalance_response(rotor, [(1, U, 0.0)], speeds, probe=1)
    for s, x, y in zip(speeds, resp.x, resp.y):
        Z = np.array([[K1 - s * s * M_DISK, -K1], [-K1, K1 + 2 * kp + 2j * s * cp - 2 * s * s * M_PED]])
        u = np.linalg.solve(Z, [U * s * s, 0.0])[0]
        assert x == pytest.approx(u, rel=1e-8)
        assert y == pytest.approx(-1j * u, rel=1e-8)


def test_reduced_basis_with_pedestals_converges_to_full_model():
    """A steel compressor-like rotor on pedestals: the reduced basis (bearings through their
    journal − pedestal rows) converges to the full state space at 9000 rpm as it grows."""
    from vibrolab.rotor.library import library_rotor
    from vibrolab.rotor.modes import ReducedBasis

    base = library_rotor("compressor")
    ped = Pedestal(300.0, 2e8, 1.5e8, cxx=2e4)
    bearings = tuple(Bearing(b.node, kxx=1e8, kyy=1.1e8, cxx=2.5e4, name=b.name, pedestal=ped if "bearing" in b.name else None)
                     for b in base.bearings)
    rotor = Rotor(base.shaft, base.disks, bearings, name="on pedestals")
    assert rotor.n_dof == base.n_dof + 4 and rotor.dofs[-1] == "pedestal12.y"
    speed = 9000 * 2 * math.pi / 60
    full = rotor_modes(rotor, speed, n_modes=6, method="full")
    errors = []
    for n_basis in (12, 24, 40):
        red = rotor_modes(rotor, speed, n_modes=6, method="reduced", basis=ReducedBasis(rotor, n_basis, (0.0, speed)))
        errors.append(np.max(np.abs(red.damped_natural_frequencies / full.damped_natural_frequencies - 1)))
        assert red.whirl == full.whirl
    assert errors[0] > errors[1] > errors[2] and errors[2] < 1e-5


def test_pedestal_in_the_rotor_file(tmp_path):
    from vibrolab.io.rotor_file import load_rotor

    text = """name = "fan on pedestals"
[[shaft]]
length = "0.8 m"
outer_diameter = "30 mm"
elements = 4
[[disks]]
node = 2
mass = "20 kg"
[[bearings]]
node = 0
kxx = "50 MN/m"
[bearings.pedestal]
mass = "8000 g"
kxx = "30 MN/m"
kyy = "12 MN/m"
cxx = "4 kN*s/m"
[[bearings]]
node = 4
kxx = "50 MN/m"
"""
    path = tmp_path / "r.toml"
    path.write_text(text)
    rotor = load_rotor(path)
    ped = rotor.bearings[0].pedestal
    assert (ped.mass, ped.kxx, ped.kyy, ped.cxx, ped.cyy) == (8.0, 3e7, 1.2e7, 4e3, 4e3)
    assert rotor.bearings[1].pedestal is None and rotor.n_dof == 4 * 5 + 2
    path.write_text(text.replace('mass = "8000 g"', 'mass = "0 kg"'))
    with pytest.raises(ModelError, match=r"bearings\[1\]: pedestal: mass must be positive"):
        load_rotor(path)
    path.write_text(text.replace('cxx = "4 kN*s/m"', 'c = "4 kN*s/m"'))
    with pytest.raises(ModelError, match=r"pedestal: unknown field 'c'"):
        load_rotor(path)
    with pytest.raises(ValueError, match="kyy must be non-negative"):
        Pedestal(1.0, 1e6, -1.0)
