"""Issue #15: "exit 2 naming the parameter, or exit 0 with finite numbers" — no NaN printed as a
bare JSON null.  More whirl modes than a rotor has are capped with a note (Campbell diagram,
critical speed map, modes at a speed); a trend without enough data for a baseline says why its
baseline is null."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from vibrolab.exceptions import VibrolabWarning


@pytest.fixture(scope="module")
def jeffcott():
    from vibrolab.io.rotor_file import load_rotor

    return load_rotor("jeffcott")


def _finite_json(d: dict) -> dict:
    return json.loads(json.dumps(d, allow_nan=False))  # raises on any NaN/inf left in


def test_rotor_modes_above_the_count_are_capped_with_a_note(jeffcott):
    """The state space of n dofs has at most n oscillatory pairs (2n eigenvalues): 200 asked of a
    rotor with n_dof dofs gives at most n_dof, all finite, and the note says so."""
    from vibrolab.rotor.modes import rotor_modes

    m = rotor_modes(jeffcott, 3600 * 2 * math.pi / 60, n_modes=200)
    d = _finite_json(m.to_dict())
    n = len(d["damped_natural_frequencies_hz"])
    assert 0 < n <= jeffcott.n_dof and f"number of modes 200 asked, {n} " in d["note"]
    assert "note" not in rotor_modes(jeffcott, 0.0, n_modes=4).to_dict()


def test_campbell_caps_the_branches_warns_and_keeps_critical_speeds(jeffcott):
    from vibrolab.rotor.campbell import campbell

    speeds = np.linspace(0.0, 10000 * 2 * math.pi / 60, 11)
    few = campbell(jeffcott, speeds, n_modes=4, method="full")  # the full eigenproblem: the reference
    with pytest.warns(VibrolabWarning, match="number of modes 99 asked"):
        many = campbell(jeffcott, speeds, n_modes=99)
    d = _finite_json(many.to_dict())
    n = many.damped_natural_frequencies.shape[1]
    assert n < 99 and np.all(np.isfinite(many.damped_natural_frequencies)) and f"{n} given" in d["note"]
    assert all(len(w) == n for w in many.whirl)
    # the capped diagram's first branches are the same modes as the full model's lowest four
    np.testing.assert_allclose(many.damped_natural_frequencies[:, :4], few.damped_natural_frequencies, rtol=1e-6)
    assert "note" not in few.to_dict()


def test_critical_speed_map_caps_the_modes(jeffcott):
    from vibrolab.rotor.campbell import critical_speed_map

    with pytest.warns(VibrolabWarning, match="number of modes 20 asked"):
        cm = critical_speed_map(jeffcott, np.geomspace(1e6, 1e9, 3), n_modes=20)
    d = _finite_json(cm.to_dict())
    assert cm.critical_speeds.shape[1] < 20 and np.all(np.isfinite(cm.critical_speeds)) and "note" in d


def test_a_trend_without_a_baseline_says_why_its_baseline_is_null():
    from vibrolab.monitoring.trend import detect_onset

    d = _finite_json(detect_onset([1.0, 1.1, 0.9], n_baseline=8).to_dict())
    assert d["baseline_mean"] is None and d["baseline_std"] is None
    assert "needs 8 measurements, 3 available" in d["baseline_note"]
    full = detect_onset(np.ones(20) + 0.01 * np.sin(np.arange(20)), n_baseline=8).to_dict()
    assert math.isfinite(full["baseline_mean"]) and "baseline_note" not in full
