"""FRF paths against the dense reference solve, closed forms and hand-derived FRFs."""

from __future__ import annotations

import numpy as np
import pytest

from vibrolab.analysis.frequency import choose_path, frequency_response
from vibrolab.analysis.modal import modal_analysis
from vibrolab.exceptions import ModelError, ParameterError, SolverError
from vibrolab.model.builder import Model
from vibrolab.model.system import System


def chain(n, *, dashpot="tip", rayleigh=(0.1, 1e-5), sparse=None):
    """Fixed–free chain of unequal masses/springs, Rayleigh damping and one extra dashpot."""
    m = Model("chain")
    for i in range(n):
        m.add_mass(f"m{i}", 1.0 + 0.1 * (i % 3))
    m.add_spring("k0", ("ground", "m0"), 1e4)
    for i in range(1, n):
        m.add_spring(f"k{i}", (f"m{i-1}", f"m{i}"), 1e4 * (1 + 0.05 * (i % 4)))
    if rayleigh:
        m.set_rayleigh_damping(*rayleigh)
    if dashpot == "tip":
        m.add_damper("dash", (f"m{n-1}", "ground"), 20.0)
    elif dashpot == "far":
        m.add_damper("dash", ("m3", f"m{n-2}"), 20.0)
    return m.build(sparse=sparse)


def away_from_antiresonances(ref, rel=1e-3):
    """Mask of entries not within `rel` of the largest magnitude of their FRF."""
    return np.abs(ref) > rel * np.abs(ref).max(axis=-1, keepdims=True)


F = np.linspace(0.05, 45.0, 233)


@pytest.mark.parametrize(
    "kwargs, auto",
    [
        (dict(n=60, dashpot="tip"), "banded"),
        (dict(n=60, dashpot="far"), "modal-lowrank"),
        (dict(n=60, dashpot=None), "banded"),
        (dict(n=40, dashpot="far", sparse=True), "modal-lowrank"),
    ],
)
@pytest.mark.parametrize("method", ["auto", "banded", "banded-loop", "sparse", "modal-lowrank"])
def test_every_path_agrees_with_the_dense_solve(kwargs, auto, method):
    s = chain(**kwargs)
    assert choose_path(s) == auto
    inputs = ["m5", "m0"]
    outputs = list(s.dofs[::7]) + ["dash"] if kwargs.get("dashpot") else list(s.dofs[::7])
    ref = frequency_response(s, F, inputs=inputs, outputs=outputs, method="direct").values
    got = frequency_response(s, F, inputs=inputs, outputs=outputs, method=method)
    if method == "auto":
        assert got.method == auto
    mask = away_from_antiresonances(ref)
    np.testing.assert_allclose(got.values[mask], ref[mask], rtol=1e-8)


def test_modal_path_for_proportional_damping_and_refusal_otherwise():
    s = chain(30, dashpot=None, sparse=False)
    # a dense matrix with a wider band (second neighbours) so that the modal path is chosen
    K = s.dense("stiffness_matrix").copy()
    for i in range(s.n_dof - 2):
        K[i, i] += 50.0
        K[i + 2, i + 2] += 50.0
        K[i, i + 2] -= 50.0
        K[i + 2, i] -= 50.0
    M = s.dense("mass_matrix")
    p = System.from_matrices(M, K, 0.2 * M + 1e-5 * K)
    assert choose_path(p) == "modal"
    ref = frequency_response(p, F, method="direct").values
    got = frequency_response(p, F).values
    mask = away_from_antiresonances(ref)
    np.testing.assert_allclose(got[mask], ref[mask], rtol=1e-8)
    with pytest.raises(ParameterError, match="proportional"):
        frequency_response(chain(30, dashpot="far"), F, method="modal")


def test_sdof_base_transmissibility_closed_form():
    """Base-excited SDOF: |X/Y| = sqrt((1+(2ζr)²)/((1−r²)²+(2ζr)²)) (Rao, Mechanical
    Vibrations, 6th ed., eq. 3.68); phase tan φ = 2ζr³/(1 − r² + (2ζr)²) lag (eq. 3.69)."""
    mass, k, zeta = 5.0, 2e4, 0.07
    wn = np.sqrt(k / mass)
    c = 2 * zeta * np.sqrt(k * mass)
    m = Model()
    m.add_mass("x", mass), m.add_base("table")
    m.add_spring("k", ("x", "table"), k), m.add_damper("c", ("x", "table"), c)
    s = m.build()
    r_ = np.linspace(0.05, 5.0, 400)
    f = r_ * wn / (2 * np.pi)
    h = frequency_response(s, f, inputs="table", outputs="x")
    tr = np.sqrt((1 + (2 * zeta * r_) ** 2) / ((1 - r_**2) ** 2 + (2 * zeta * r_) ** 2))
    np.testing.assert_allclose(h.magnitude[0, 0], tr, rtol=1e-12)
    phase = np.arctan2(2 * zeta * r_**3, 1 - r_**2 + (2 * zeta * r_) ** 2)
    np.testing.assert_allclose(-h.phase[0, 0], phase, rtol=1e-10, atol=1e-12)
    assert h.units == "m/m"
    # the spring ("x", "table") deforms by table − x (second end minus first): δ/Y = 1 − X/Y,
    # which needs the base feedthrough h·u in the element output
    rel = frequency_response(s, f, inputs="table", outputs="k").values[0, 0]
    np.testing.assert_allclose(rel, 1 - h.values[0, 0], rtol=1e-12)


def test_quarter_car_suspension_travel_and_tyre_deflection_hand_derived():
    """Quarter car on a road input zr (Gillespie, Fundamentals of Vehicle Dynamics, §5;
    Wong, Theory of Ground Vehicles, §7.2).  With A = ks + iωc − ω²mb, B = −(ks + iωc),
    D = ks + kt + iωc − ω²mw and det = AD − B²:  Zb = −B kt/det, Zw = A kt/det, so the
    suspension deformation (wheel − body) is −ω² mb kt/det and the tyre deformation
    (road − wheel) is 1 − A kt/det."""
    mb, mw, ks, cs, kt = 250.0, 40.0, 16e3, 1e3, 160e3
    m = Model("qc")
    m.add_mass("body", mb), m.add_mass("wheel", mw), m.add_base("road")
    m.add_spring("suspension", ("body", "wheel"), ks)
    m.add_damper("suspension", ("body", "wheel"), cs)
    m.add_spring("tyre", ("wheel", "road"), kt)
    s = m.build()
    f = np.logspace(-1, 2, 300)
    w = 2 * np.pi * f
    A = ks + 1j * w * cs - w**2 * mb
    B = -(ks + 1j * w * cs)
    D = ks + kt + 1j * w * cs - w**2 * mw
    det = A * D - B**2
    h = frequency_response(s, f, inputs="road", outputs=["body", "wheel", "suspension", "tyre"])
    np.testing.assert_allclose(h["body", "road"], -B * kt / det, rtol=1e-12)
    np.testing.assert_allclose(h["wheel", "road"], A * kt / det, rtol=1e-12)
    np.testing.assert_allclose(h["suspension", "road"], -(w**2) * mb * kt / det, rtol=1e-11)
    np.testing.assert_allclose(h["tyre", "road"], 1 - A * kt / det, rtol=1e-10)
    acc = frequency_response(s, f, inputs="road", outputs="body", quantity="accelerance")
    np.testing.assert_allclose(acc.values[0, 0], -(w**2) * (-B * kt / det), rtol=1e-12)
    assert acc.units == "m/s^2/m"


def test_rigid_body_point_output_and_units():
    m = Model("bar")
    m.add_rigid_body("car", 1000.0, pitch_inertia=1500.0, points={"front": {"x": 1.2}, "rear": {"x": -1.5}})
    m.add_spring("kf", ("car.front", "ground"), 2e4), m.add_spring("kr", ("car.rear", "ground"), 2.2e4)
    m.add_damper("cf", ("car.front", "ground"), 1e3)
    s = m.build()
    f = np.array([0.5, 1.0, 2.0])
    h = frequency_response(s, f, inputs=["car.heave", "car.pitch"], outputs=["car.front", "car.heave", "car.pitch"])
    np.testing.assert_allclose(h["car.front", "car.heave"], h["car.heave", "car.heave"] + 1.2 * h["car.pitch", "car.heave"], rtol=1e-12)
    assert h.unit("car.pitch", "car.pitch") == "rad/(N*m)"
    assert h.unit("car.front", "car.heave") == "m/N"
    assert h.values.shape == (3, 2, 3)


def test_rigid_body_mode_frf_is_finite_above_zero_and_refused_at_zero():
    s = System.from_matrices(np.eye(2), np.array([[1.0, -1.0], [-1.0, 1.0]]) * 100.0, np.eye(2) * 0.1)
    with pytest.warns(Warning):
        modal_analysis(s)
    h = frequency_response(s, [0.5, 1.0])
    assert np.all(np.isfinite(h.values))
    with pytest.raises(SolverError, match="0 Hz"):
        frequency_response(s, [0.0, 1.0])


def test_bad_arguments_name_the_parameter():
    s = chain(10)
    with pytest.raises(ParameterError, match="quantity"):
        frequency_response(s, F, quantity="compliance")
    with pytest.raises(ParameterError, match="frequency_hz"):
        frequency_response(s, [-1.0])
    with pytest.raises(ParameterError, match="frequency_hz"):
        frequency_response(s, [np.nan])
    with pytest.raises(ModelError, match="unknown input 'x'"):
        frequency_response(s, F, inputs="x")
    with pytest.raises(ModelError, match="unknown output 'y'"):
        frequency_response(s, F, outputs="y")
    with pytest.raises(ParameterError, match="method"):
        frequency_response(s, F, method="fast")


def test_result_container():
    s = chain(10)
    h = frequency_response(s, F, inputs="m0", outputs=["m1", "m2"])
    d = h.to_dict()
    assert set(d) >= {"frequency_hz", "magnitude", "phase_rad", "units"}
    assert np.array(d["magnitude"]).shape == (2, 1, len(F))
    with pytest.raises(Exception):
        h.quantity = "mobility"


def test_shuffled_sparse_chain_is_reordered_to_a_band():
    """A chain whose dofs are numbered in random order is tridiagonal after reverse
    Cuthill–McKee; the banded path must give the dense answer in the user's dof order."""
    import scipy.sparse as sp

    s = chain(50, dashpot="tip", sparse=True)
    perm = np.random.default_rng(3).permutation(s.n_dof)
    P = sp.identity(s.n_dof, format="csr")[perm]
    shuffled = System.from_matrices(
        P @ s.mass_matrix @ P.T, P @ s.stiffness_matrix @ P.T, P @ s.damping_matrix @ P.T,
        dofs=[s.dofs[i] for i in perm],
    )
    assert choose_path(shuffled) == "banded"
    ref = frequency_response(shuffled, F, inputs=["m7"], outputs=["m0", "m49", "m20"], method="direct").values
    got = frequency_response(shuffled, F, inputs=["m7"], outputs=["m0", "m49", "m20"])
    assert got.method == "banded"
    mask = away_from_antiresonances(ref)
    np.testing.assert_allclose(got.values[mask], ref[mask], rtol=1e-8)
    # and the same numbers as the unshuffled model
    plain = frequency_response(s, F, inputs=["m7"], outputs=["m0", "m49", "m20"]).values
    np.testing.assert_allclose(got.values[mask], plain[mask], rtol=1e-8)


def test_modal_path_with_a_rigid_body_mode_matches_the_dense_solve():
    """Free–free chain (one rigid-body mode) with stiffness-proportional damping."""
    n = 12
    K = np.diag(np.full(n, 2.0)) - np.diag(np.ones(n - 1), 1) - np.diag(np.ones(n - 1), -1)
    K[0, 0] = K[-1, -1] = 1.0
    K *= 1e4
    M = np.diag(1.0 + 0.1 * np.arange(n))
    s = System.from_matrices(M, K, 1e-4 * K)
    f = np.linspace(0.2, 40.0, 97)
    ref = frequency_response(s, f, method="direct").values
    got = frequency_response(s, f, method="modal").values
    mask = away_from_antiresonances(ref)
    np.testing.assert_allclose(got[mask], ref[mask], rtol=1e-8)


def random_dense(n, seed, c_scale=0.05):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n))
    M = A @ A.T / n + np.eye(n)
    B = rng.normal(size=(n, n))
    K = B @ B.T * 100.0 + np.eye(n)
    G = rng.normal(size=(n, n))
    return M, K, G @ G.T * c_scale


def test_dense_nonproportional_model_uses_checked_complex_modes():
    M, K, C = random_dense(30, 4)
    s = System.from_matrices(M, K, C)
    f = np.linspace(0.05, 12.0, 120)
    ref = frequency_response(s, f, inputs=["q1", "q7"], method="direct")
    got = frequency_response(s, f, inputs=["q1", "q7"])
    assert got.method == "state-space"
    mask = away_from_antiresonances(ref.values)
    np.testing.assert_allclose(got.values[mask], ref.values[mask], rtol=1e-8)
    few = frequency_response(s, f[:10], inputs=["q1"])  # too few frequencies to pay for eig
    assert few.method == "direct"
    # non-symmetric (gyroscopic-like) damping goes the same way
    Cg = C + 3.0 * (np.triu(np.ones((30, 30)), 1) - np.tril(np.ones((30, 30)), -1))
    g = System.from_matrices(M, K, Cg)
    ref = frequency_response(g, f, inputs="q3", method="direct").values
    got = frequency_response(g, f, inputs="q3", method="state-space").values
    mask = away_from_antiresonances(ref)
    np.testing.assert_allclose(got[mask], ref[mask], rtol=1e-8)


def test_defective_state_matrix_falls_back_to_the_direct_solve():
    """An undamped rigid-body mode makes the state matrix defective (a 2×2 Jordan block at
    λ = 0): complex-mode superposition is not exact there and must not be accepted."""
    n = 20
    K = np.diag(np.full(n, 2.0)) - np.diag(np.ones(n - 1), 1) - np.diag(np.ones(n - 1), -1)
    K[0, 0] = K[-1, -1] = 1.0
    K *= 1e3
    C = np.zeros((n, n))
    C[3, 3] = C[12, 12] = 5.0
    C[3, 12] = C[12, 3] = -5.0  # a dashpot between masses 4 and 13: no damping of the rigid mode
    s = System.from_matrices(np.eye(n) + np.diag(0.3 * (np.arange(n) % 3)), K, C)
    f = np.linspace(0.3, 12.0, 80)
    ref = frequency_response(s, f, inputs="q1", method="direct").values
    got = frequency_response(s, f, inputs="q1")
    mask = away_from_antiresonances(ref)
    np.testing.assert_allclose(got.values[mask], ref[mask], rtol=1e-8)


def test_huge_default_matrix_is_refused_with_a_message():
    import scipy.sparse as sp

    n = 30000
    s = System.from_matrices(sp.identity(n, format="csr"), sp.identity(n, format="csr") * 4.0, sp.csr_matrix((n, n)))
    with pytest.raises(ParameterError, match="GiB"):
        frequency_response(s, [1.0, 2.0])
    h = frequency_response(s, [1.0, 2.0], inputs="q1", outputs=["q1", "q2"])
    np.testing.assert_allclose(h.values[:, 0, 0], [1 / (4.0 - (2 * np.pi) ** 2), 0.0])


@pytest.mark.parametrize(
    "name", ["tmd", "quarter-car-2dof", "half-car-4dof", "half-car-5dof", "vehicle-6dof", "full-car-7dof",
             "full-car-10dof", "seated-passenger", "machine-on-isolators"],
)
def test_every_path_agrees_on_the_library_models(name):
    """All inputs (bases and dofs) to all outputs (dofs and element deformations)."""
    import warnings

    import vibrolab

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        s = vibrolab.load_model(name)
    f = np.geomspace(0.1, 60.0, 120)
    ins = list(s.bases) + list(s.dofs)
    # an element named like a dof (tmd: 'absorber') resolves to the dof: listing it again would
    # be the same output twice, which frequency_response refuses
    outs = list(s.dofs) + sorted({e.name for e in s.elements} - set(s.dofs))
    ref = frequency_response(s, f, inputs=ins, outputs=outs, method="direct").values
    mask = away_from_antiresonances(ref)
    for method in ("auto", "modal-lowrank", "state-space", "banded-loop", "sparse"):
        got = frequency_response(s, f, inputs=ins, outputs=outs, method=method).values
        np.testing.assert_allclose(got[mask], ref[mask], rtol=1e-8, err_msg=method)
