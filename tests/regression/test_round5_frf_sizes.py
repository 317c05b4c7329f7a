"""Round 5 defects (bad-input sweep): an FRF too large for its output is refused before it is
solved, the small dense path is one batched solve (checked against closed forms and an
independent solve), the fast JSON writer is byte-identical to ``json.dumps(indent=2)``, and a
name listed twice in ``inputs``/``outputs`` is refused."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vibrolab as vl
from vibrolab.analysis import frequency as fr
from vibrolab.analysis.truncated_frf import truncated_frequency_response
from vibrolab.cli._common import dumps_indented, jsonable
from vibrolab.exceptions import ParameterError, SolverError

IO3 = ["--input", "m1", "--input", "m2", "--input", "m3", "--output", "m1", "--output", "m2", "--output", "m3"]


# ------------------------------------------------------------------ the size guard
def test_library_refuses_an_frf_over_the_limit_before_solving():
    s = vl.load_model("chain", n=3)
    f = np.ones(fr.MAX_RESULT_VALUES // 9 + 1)  # 1.9 million frequencies × 3 × 3
    with pytest.raises(ParameterError) as exc:
        fr.frequency_response(s, f, inputs=list(s.dofs), outputs=list(s.dofs))
    msg = str(exc.value)
    assert msg.startswith("frequency response: frequency_hz × outputs × inputs = 1,864,136 × 3 × 3 asks for "
                          "16,777,224 FRF values; the limit is 16,777,216 (0.25 GiB") and "\n" not in msg
    assert "--" not in msg  # a library message names fields, never CLI flags
    with pytest.raises(ParameterError, match="truncated FRF: frequency_hz × outputs × inputs"):
        truncated_frequency_response(s, f, n_modes=3, inputs=list(s.dofs), outputs=list(s.dofs))


def test_cli_frf_json_of_a_million_points_is_refused_at_once(run_cli):
    # before: 3 × 3 FRFs at 1,000,000 points printed 466 MB of JSON in ~100 s
    code, out, err = run_cli("frf", "chain", "--set", "n=3", *IO3, "--points", "1000000", "--json")
    lines = err.strip().splitlines()
    assert code == 2 and not out and len(lines) == 1 and lines[0].startswith("error: --points × outputs × inputs = ")
    assert "1,000,000 × 3 × 3 asks for 9,000,000 FRF values in the JSON; the limit is 2,097,152" in lines[0]


# ------------------------------------------------------------------ the batched small solve
def test_sdof_receptance_equals_the_closed_form_at_many_frequencies():
    # H(ω) = 1 / (k − ω² m + iω c) (Ewins, Modal Testing, 2nd ed., §2.2); the oracle is one
    # complex division per frequency, exact to a few ulp, so 1e-13 is well above its error
    m, k, c = 2.0, 8.0e3, 12.0
    s = vl.System.from_matrices(m, k, damping=c, dofs=["x"])
    f = np.linspace(0.0, 50.0, 20_001)
    w = 2 * np.pi * f
    h = fr.frequency_response(s, f)
    assert h.method == "direct"
    np.testing.assert_allclose(h["x", "x"], 1.0 / (k - w**2 * m + 1j * w * c), rtol=1e-13, atol=0)
    acc = fr.frequency_response(s, f, quantity="accelerance")["x", "x"]
    np.testing.assert_allclose(acc, -w**2 / (k - w**2 * m + 1j * w * c), rtol=1e-13, atol=0)


def test_small_dense_frf_matches_an_independent_inverse_and_base_input():
    # a 3-storey building on a table: base column (K_b + iω C_b) u; oracle numpy.linalg.inv per frequency
    s = vl.load_model("shaking-table-specimen")
    f = np.geomspace(0.1, 30.0, 400)
    h = fr.frequency_response(s, f, inputs=[s.dofs[0], s.bases[0]], outputs=list(s.dofs))
    M, C, K = (np.asarray(a.toarray() if hasattr(a, "toarray") else a) for a in
               (s.mass_matrix, s.damping_matrix, s.stiffness_matrix))
    Kb, Cb = np.asarray(s.base_stiffness)[:, 0], np.asarray(s.base_damping)[:, 0]
    for i in (0, 133, 399):
        w = 2 * np.pi * f[i]
        Zi = np.linalg.inv(K - w * w * M + 1j * w * C)
        np.testing.assert_allclose(h.values[:, 0, i], Zi[:, 0], rtol=1e-10)
        np.testing.assert_allclose(h.values[:, 1, i], Zi @ (Kb + 1j * w * Cb), rtol=1e-10)


def test_a_singular_frequency_inside_a_batch_is_named():
    s = vl.System.from_matrices(1.0, 0.0, dofs=["x"])  # a free mass: Z(0) = 0
    with pytest.raises(SolverError, match=r"frequency 0 Hz: the dynamic stiffness"):
        fr.frequency_response(s, [2.0, 1.0, 0.0, 3.0])


# ------------------------------------------------------------------ the JSON writer
_leaf = st.one_of(st.none(), st.booleans(), st.integers(-10**20, 10**20),
                  st.floats(allow_nan=False, allow_infinity=False), st.text(max_size=5))
_tree = st.recursive(_leaf, lambda inner: st.one_of(st.lists(inner, max_size=5),
                                                    st.dictionaries(st.text(max_size=4), inner, max_size=4)),
                     max_leaves=30)


@settings(max_examples=150, derandomize=True, deadline=None)
@given(_tree)
def test_fast_json_writer_is_byte_identical_to_json_dumps(obj):
    assert dumps_indented(obj) == json.dumps(obj, indent=2, allow_nan=False)


def test_jsonable_column_fast_path_turns_non_finite_into_null():
    assert jsonable([1.0, float("nan"), float("inf"), -2.5]) == [1.0, None, None, -2.5]
    assert jsonable((0.5, 1.5)) == [0.5, 1.5]


# ------------------------------------------------------------------ a name given twice
@pytest.mark.parametrize("field", ["inputs", "outputs"])
def test_a_name_listed_twice_is_refused(field):
    s = vl.load_model("chain", n=3)
    kw = {"inputs": ["m1"], "outputs": ["m2"], field: ["m1", "m3", "m1"]}
    with pytest.raises(ParameterError) as exc:
        fr.frequency_response(s, [1.0], **kw)
    assert str(exc.value) == f"frequency response: {field} lists 'm1' twice; give each name once"
    with pytest.raises(ParameterError, match=f"truncated FRF: {field} lists 'm1' twice"):
        truncated_frequency_response(s, [1.0], n_modes=3, **kw)


def test_tmd_dof_and_element_of_one_name_are_not_a_repeat():
    # 'absorber' is a dof and an element (spring and damper): listed once it is the dof
    s = vl.load_model("tmd")
    f = np.array([3.0, 4.5, 6.0])
    h = fr.frequency_response(s, f, inputs=["primary"], outputs=["absorber", "primary"])
    M, C, K = (np.asarray(a.toarray() if hasattr(a, "toarray") else a) for a in
               (s.mass_matrix, s.damping_matrix, s.stiffness_matrix))
    ia, ip = s.dofs.index("absorber"), s.dofs.index("primary")
    for j, fj in enumerate(f):
        w = 2 * np.pi * fj
        col = np.linalg.inv(K - w * w * M + 1j * w * C)[:, ip]
        np.testing.assert_allclose(h.values[:, 0, j], col[[ia, ip]], rtol=1e-10)
    with pytest.raises(ParameterError, match="outputs lists 'absorber' twice"):
        fr.frequency_response(s, f, inputs=["primary"], outputs=["absorber", "absorber"])


def test_cli_frf_output_given_twice_is_refused_and_tmd_absorber_works(run_cli):
    code, out, err = run_cli("frf", "tmd", "--input", "primary", "--output", "absorber", "--output", "absorber")
    assert code == 2 and "'absorber' given twice" in err and "--output" in err and len(err.strip().splitlines()) == 1
    code, out, err = run_cli("frf", "tmd", "--input", "primary", "--input", "primary", "--output", "absorber")
    assert code == 2 and "'primary' given twice" in err and "--input" in err
    code, out, err = run_cli("frf", "tmd", "--input", "primary", "--output", "absorber", "--output", "primary",
                             "--points", "5", "--json")
    assert code == 0 and json.loads(out)["outputs"] == ["absorber", "primary"]
