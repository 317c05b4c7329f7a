"""Timoshenko vs Euler–Bernoulli for slenderness 5–100 (issue #18), against an independent
high-precision solution of Huang's closed-form frequency equations (mpmath, 40 digits).

No citable printed table of Timoshenko frequency ratios against slenderness could be read here
(Han, Benaroya & Wei 1999 and Huang 1961 were found only as abstracts), so the oracle is
Huang's equations themselves (T. C. Huang, "The effect of rotatory inertia and of shear
deformation on the frequency and normal mode equations of uniform beams with simple end
conditions", J. Appl. Mech. 28 (1961) 579–584; in the notation of Han, Benaroya & Wei,
J. Sound Vib. 225 (1999) 935–988, §5):  b² = ρAL⁴ω²/(EI), r² = I/(AL²), s² = EI/(κGAL²),

    α, β = 2^{-1/2} [∓(r² + s²) + ((r² − s²)² + 4/b²)^{1/2}]^{1/2}          (b r s < 1)

    clamped–free:    2 + [b²(r² − s²)² + 2] cosh bα cos bβ
                       − b(r² + s²)/√(1 − b²r²s²) sinh bα sin bβ = 0
    clamped–clamped: 2 − 2 cosh bα cos bβ
                       + b/√(1 − b²r²s²) [b²s²(r² − s²)² + (3s² − r²)] sinh bα sin bβ = 0

(at r = s = 0 they reduce to 1 + cos λ cosh λ = 0 and 1 − cos λ cosh λ = 0).  vibrolab solves a
frequency determinant of the general solution instead (``continuous/_timoshenko_exact.py``), so
the two are independent.  Steel, ν = 0.3 (G = E/2.6), κ = 5/6; modes below the cut-off.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

mp = pytest.importorskip("mpmath")

from vibrolab.continuous.timoshenko import timoshenko_beam  # noqa: E402

E, NU, KAPPA, RHO, L, A = 210e9, 0.3, 5 / 6, 7850.0, 1.0, 1e-2
G = E / (2 * (1 + NU))


def _ab(b, r2, s2):
    root = mp.sqrt((r2 - s2) ** 2 + 4 / b**2)
    return mp.sqrt((-(r2 + s2) + root) / 2), mp.sqrt(((r2 + s2) + root) / 2)


def huang_clamped_free(b, r2, s2):
    al, be = _ab(b, r2, s2)
    return (2 + (b**2 * (r2 - s2) ** 2 + 2) * mp.cosh(b * al) * mp.cos(b * be)
            - b * (r2 + s2) / mp.sqrt(1 - b**2 * r2 * s2) * mp.sinh(b * al) * mp.sin(b * be))


def huang_clamped_clamped(b, r2, s2):
    al, be = _ab(b, r2, s2)
    return (2 - 2 * mp.cosh(b * al) * mp.cos(b * be)
            + b / mp.sqrt(1 - b**2 * r2 * s2) * (b**2 * s2 * (r2 - s2) ** 2 + (3 * s2 - r2))
            * mp.sinh(b * al) * mp.sin(b * be))


def huang_roots(f, r2, s2, n, b_max):
    """The lowest ``n`` roots b < b_max of Huang's equation: sign changes on a fine grid, then
    mpmath's bracketing solver to 40 digits (so no root is skipped)."""
    mp.mp.dps = 40
    grid = np.linspace(0.3, b_max, 500)  # roots are ≥ 3 apart in b; steps ≤ 0.15
    vals = [f(mp.mpf(x), r2, s2) for x in grid]
    roots = []
    for x0, x1, v0, v1 in zip(grid[:-1], grid[1:], vals[:-1], vals[1:]):
        if mp.sign(v0) != mp.sign(v1):
            roots.append(mp.findroot(lambda b: f(b, r2, s2), (mp.mpf(x0), mp.mpf(x1)), solver="anderson"))
            if len(roots) == n:
                break
    return roots


@pytest.mark.parametrize("boundary, equation", [("clamped-free", huang_clamped_free),
                                                ("clamped-clamped", huang_clamped_clamped)])
@pytest.mark.parametrize("slenderness", [5, 10, 20, 50, 100])
def test_timoshenko_frequencies_solve_huangs_equation(boundary, equation, slenderness):
    i = A * (L / slenderness) ** 2  # radius of gyration L / slenderness
    r2 = mp.mpf(i) / (A * L**2)
    s2 = mp.mpf(E) * i / (KAPPA * mp.mpf(G) * A * L**2)
    b_cut = 1 / mp.sqrt(r2 * s2)  # b r s = 1: the cut-off ω_c = √(κGA/(ρI))
    t = timoshenko_beam(L, E, G, A, i, RHO, shear_coefficient=KAPPA, boundary=boundary, n_modes=3)
    scale = math.sqrt(E * i / (RHO * A * L**4))
    b_code = t.natural_frequencies / scale
    below = b_code[b_code < float(b_cut) * (1 - 1e-9)]
    assert below.size >= 1
    exact = huang_roots(equation, r2, s2, below.size, float(min(b_cut * (1 - 1e-12), mp.mpf(below[-1]) * 1.05)))
    assert len(exact) == below.size  # the same modes: none skipped, none extra
    np.testing.assert_allclose(below, [float(x) for x in exact], rtol=1e-12, atol=0)
    # the ratio to Euler–Bernoulli the docs tabulate, from the oracle alone
    lam = {"clamped-free": 1.8751040687119611, "clamped-clamped": 4.7300407448627040}[boundary]
    assert t.ratios[0] == pytest.approx(float(exact[0]) / lam**2, rel=1e-12)
