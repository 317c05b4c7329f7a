"""Round 5: size limits that promised more than runs in seconds within 1 GB (measured numbers
beside each constant): a dense eigensolution above MAX_DENSE_EIGEN_DOFS is refused before
LAPACK runs (a dense 20,000-dof model asking for a few modes needed ~16 GB)."""

from __future__ import annotations

import numpy as np
import pytest

import vibrolab as vl
from vibrolab.analysis import eigen
from vibrolab.exceptions import ParameterError


def _dense(n):
    rng = np.random.default_rng(3)
    a = rng.normal(size=(n, n))
    return vl.System.from_matrices(np.eye(n), a @ a.T + n * np.eye(n), name="dense")


def test_dense_eigensolution_over_the_limit_is_refused(monkeypatch):
    monkeypatch.setattr(eigen, "MAX_DENSE_EIGEN_DOFS", 12)
    with pytest.raises(ParameterError) as exc:
        vl.modal_analysis(_dense(13))
    msg = str(exc.value)
    assert msg.startswith("model 'dense': a dense eigensolution asks for 13 dofs; the limit is 12 (12 dofs take")
    assert "\n" not in msg and "--" not in msg
    w2, phi, how = eigen.real_modes(_dense(12), None)  # at the limit: solved
    assert how == "dense" and phi.shape == (12, 12)


def test_the_dense_limit_does_not_touch_chains_or_few_sparse_modes():
    # a chain over the limit is tridiagonal (eigh_tridiagonal); 5 of its modes: the sparse solver
    n = eigen.MAX_DENSE_EIGEN_DOFS + 1
    s = vl.load_model("chain", n=n)
    assert vl.modal_analysis(s, n_modes=5).n_modes == 5
    w2, _, how = eigen.real_modes(s, 200)  # more than n/50 modes of a chain: eigh_tridiagonal
    assert how == "tridiagonal" and len(w2) == 200
