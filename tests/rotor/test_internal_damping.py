"""Shaft internal (rotating) damping in the finite-element rotor against the Jeffcott closed form.

A disk m at the middle of a nearly massless Euler–Bernoulli shaft (mid-span stiffness
k_s = 48EI/L³) on nearly rigid bearings, an external damper c_e at the disk and internal viscous
damping C_r = η K_e in every shaft element.  The shaft is a spring k_s(1 + η(d/dt − iΩ)) at the
disk (the operator is a scalar times K on z = x + iy, so condensing the massless dofs keeps it),
i.e. the Jeffcott rotor with c_i = η k_s, whose forward whirl goes unstable at
Ω = ω_n (1 + c_e/c_i), ω_n = √(k_s/m) (Genta 2005, §4.5; Friswell et al. 2010, §3.8 ⚑).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vibrolab.analysis.state_space import complex_modes
from vibrolab.rotor.jeffcott import JeffcottRotor
from vibrolab.rotor.model import Bearing, Disk, Rotor, ShaftElement
from vibrolab.rotor.modes import rotor_modes
from vibrolab.rotor.unbalance import unbalance_response

M, L, D, E = 20.0, 0.8, 0.03, 211e9
KS = 48 * E * (math.pi * D**4 / 64) / L**3


def _rotor(eta, c_e, elements=2):
    shaft = [ShaftElement(L / elements, D, E=E, G=81.2e9, rho=1e-3, shear=False, rotary_inertia=False, gyroscopic=False,
                          internal_damping=eta)] * elements
    mid = elements // 2
    return Rotor(shaft, [Disk(mid, M, 0.0, 0.0)],
                 [Bearing(0, kxx=1e6 * KS), Bearing(elements, kxx=1e6 * KS), Bearing(mid, kxx=0.0, cxx=c_e, name="damper")])


def _max_growth(rotor, speed):
    return float(np.max(complex_modes(*rotor.matrices(speed)).eigenvalues.real))


@pytest.mark.parametrize("eta, c_e", [(2e-4, 100.0), (1e-3, 40.0)])
def test_onset_of_internal_damping_instability(eta, c_e):
    c_i = eta * KS
    wn = math.sqrt(KS / M)
    onset = wn * (1 + c_e / c_i)
    rotor = _rotor(eta, c_e, elements=4)
    assert rotor_modes(rotor, 0.99 * onset, n_modes=2, method="full").stable
    unstable = rotor_modes(rotor, 1.01 * onset, n_modes=2, method="full")
    assert not unstable.stable
    grow = int(np.argmax(unstable.eigenvalues.real))
    assert unstable.eigenvalues[grow].real > 0 and unstable.whirl[grow] == "forward"
    lo, hi = 0.99 * onset, 1.01 * onset  # bisection on the largest growth rate
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _max_growth(rotor, mid) < 0 else (lo, mid)
    assert 0.5 * (lo + hi) == pytest.approx(onset, rel=2e-4)


def test_internal_damping_equals_the_jeffcott_model():
    """Eigenvalues at a speed and the unbalance response of the FE rotor are those of the 2-dof
    Jeffcott model with c_i = η k_s (rigid supports), to the shaft-mass and bearing-compliance bias."""
    eta, c_e = 5e-4, 60.0
    rotor = _rotor(eta, c_e)
    jeff = JeffcottRotor(mass=M, shaft_stiffness=KS, damping=c_e, internal_damping=eta * KS)
    for speed in (0.0, 150.0, 400.0):
        fe = rotor_modes(rotor, speed, n_modes=2, method="full").eigenvalues
        ref = complex_modes(*jeff.matrices(speed)).eigenvalues
        assert np.sort_complex(fe) == pytest.approx(np.sort_complex(ref), rel=1e-5)
    speeds = np.array([100.0, jeff.critical_speed, 300.0])
    resp = unbalance_response(rotor, [(1, 1e-4, 0.0)], speeds, probe=1)
    for s, x in zip(speeds, resp.x):
        Mj, Cj, Kj = jeff.matrices(s)
        q = np.linalg.solve(Kj - s * s * Mj + 1j * s * Cj, 1e-4 * s * s * np.array([1, -1j]))
        assert x == pytest.approx(q[0], rel=1e-4)  # the 1e-6 bias magnified ≈ 1/(2ζ) near the critical


def test_internal_damping_in_the_rotor_file(tmp_path):
    from vibrolab.io.rotor_file import load_rotor

    path = tmp_path / "r.toml"
    path.write_text('[[shaft]]\nlength = "0.8 m"\nouter_diameter = "30 mm"\nelements = 2\ninternal_damping = "0.5 ms"\n'
                    '[[bearings]]\nnode = 0\nkxx = "1 GN/m"\n[[bearings]]\nnode = 2\nkxx = "1 GN/m"\n')
    rotor = load_rotor(path)
    assert [e.internal_damping for e in rotor.shaft] == [5e-4, 5e-4]
    Kc = rotor.circulatory_matrix
    assert np.abs(Kc).max() > 0 and np.allclose(Kc, -Kc.T)  # circulatory: skew-symmetric
    K = rotor._base()[1]
    assert np.allclose(Kc[0::4, 1::4], 5e-4 * K[0::4, 0::4]) and np.allclose(Kc[1::4, 0::4], -5e-4 * K[1::4, 1::4])
    assert np.allclose(rotor.matrices(100.0)[2] - rotor.matrices(0.0)[2], 100.0 * Kc)
