"""An FRF output may say what its name means where a dof and an element share it.

The ``tmd`` model's absorber dof and its primary–absorber strut are both named "absorber";
unqualified, the dof wins, so the strut's deformation could not be asked for.  Oracle: the strut
joins the two dofs, so its deformation is x_absorber − x_primary (up to the strut's sign
convention), column by column, exactly.
"""

from __future__ import annotations

import numpy as np
import pytest

import vibrolab as vl
from vibrolab.exceptions import ModelError


def test_element_and_dof_of_one_name_are_told_apart():
    s = vl.load_model("tmd")
    f = np.linspace(0.5, 12.0, 40)
    r = vl.frequency_response(s, f, inputs=["primary"],
                              outputs=["element:absorber", "absorber", "primary", "dof:absorber"])
    h = np.asarray(r.values)[:, 0, :].T  # values: (outputs, inputs, n_f) → (n_f, outputs)
    strut, xa, xp, dof = h[:, 0], h[:, 1], h[:, 2], h[:, 3]
    np.testing.assert_array_equal(dof, xa)  # "dof:absorber" is the unqualified name
    rel = np.abs(np.abs(strut) - np.abs(xa - xp)) / np.abs(xa - xp)
    assert rel.max() < 1e-12  # the strut's deformation, not the dof's motion
    assert np.abs(strut - xa).max() > 0.1 * np.abs(xa).max()


def test_a_qualified_name_of_the_wrong_kind_is_unknown():
    s = vl.load_model("tmd")
    with pytest.raises(ModelError, match=r"unknown output 'element:primary'"):
        vl.frequency_response(s, [1.0], inputs=["primary"], outputs=["element:primary"])
    with pytest.raises(ModelError, match=r"unknown output 'spring:absorber'"):
        vl.frequency_response(s, [1.0], inputs=["primary"], outputs=["spring:absorber"])
