"""A batch `modes` task on a model above 300 dofs without `n_modes` solves for the lowest 20
modes (sparse solver) and says so in its row, as `vibrolab modes` does (issue #20)."""

import numpy as np
import scipy.linalg as sla

from vibrolab.batch.runner import run_batch
from vibrolab.batch.spec import batch_from_dict
from vibrolab.io.model_file import load_model


def _run(options):
    spec = batch_from_dict({"name": "big chain", "analysis": "modes", "model": "chain", "options": options,
                            "vary": {"n": {"values": [400]}}})
    res = run_batch(spec, workers=1, progress=False)
    assert res.n_errors == 0
    return res.table.iloc[0]


def test_default_is_lowest_20_and_recorded():
    row = _run({})
    assert row["modes_solved"] == 20 and "lowest 20 modes by default" in row["modes_note"]
    system = load_model("chain", n=400)
    w2 = sla.eigh(system.stiffness_matrix.toarray() if hasattr(system.stiffness_matrix, "toarray")
                  else system.stiffness_matrix, np.asarray(system.mass_matrix.toarray() if hasattr(system.mass_matrix,
                  "toarray") else system.mass_matrix), eigvals_only=True, subset_by_index=(0, 5))
    got = np.array([row[f"natural_frequencies_hz[{i}]"] for i in range(6)])
    np.testing.assert_allclose(got, np.sqrt(w2) / (2 * np.pi), rtol=1e-9)


def test_an_explicit_count_is_not_a_default():
    row = _run({"n_modes": 3})
    assert row["modes_solved"] == 3
    assert "modes_note" not in row.index or not isinstance(row["modes_note"], str)
