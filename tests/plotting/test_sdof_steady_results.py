"""summary() and plot(ax=) of the SDOF unbalance and base-motion results (issue 23, layer rule 4).

The plotted lines are checked against the waveform the result's own fields define
(A sin(Ωt − φ), Rao §3.6/§3.7), and every number of the summary against ``to_dict()``.
"""

from __future__ import annotations

import math
import re

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from vibrolab.sdof import SDOF  # noqa: E402

NUM = r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?"


def _system():
    return SDOF(mass=10.0, stiffness=4.0e4, damping_ratio=0.1)


def _numbers_after(text, label):
    m = re.search(re.escape(label) + r"\s*(" + NUM + ")", text)
    assert m, f"{label!r} not in {text!r}"
    return float(m.group(1))


def _lines(fig):
    ax = fig.axes[0]
    return {ln.get_label(): (np.asarray(ln.get_xdata()), np.asarray(ln.get_ydata())) for ln in ax.get_lines()
            if not ln.get_label().startswith("_")}


def test_base_motion_plot_draws_the_three_waves_of_the_result():
    r = _system().base_motion_response(0.002, 70.0)
    fig = r.plot()
    assert hasattr(fig, "savefig")
    lines = _lines(fig)
    assert set(lines) == {"base y(t)", "absolute x(t)", "relative z(t)"}
    t, y = lines["absolute x(t)"]
    np.testing.assert_allclose(t[-1], 2 * 2 * math.pi / 70.0, rtol=1e-12)
    np.testing.assert_allclose(y, 1e3 * r.absolute_amplitude * np.sin(70.0 * t - r.absolute_phase), atol=1e-12)
    t, z = lines["relative z(t)"]
    np.testing.assert_allclose(z, 1e3 * r.relative_amplitude * np.sin(70.0 * t - r.relative_phase), atol=1e-12)
    # z = x − y at every sample (Rao §3.6): the three drawn curves are consistent
    np.testing.assert_allclose(z, lines["absolute x(t)"][1] - lines["base y(t)"][1], atol=1e-9)


def test_base_motion_plot_on_given_axes_and_style():
    from matplotlib.figure import Figure

    ax = Figure().subplots()
    r = _system().base_motion_response(0.001, 30.0)
    assert r.plot(ax=ax, lw=3.0) is ax.figure
    assert all(ln.get_linewidth() == 3.0 for ln in ax.get_lines()[:3])


def test_unbalance_plot_draws_the_displacement_of_the_result():
    r = _system().unbalance_response(0.01, 50.0)
    t, x = _lines(r.plot())["x(t)"]
    np.testing.assert_allclose(x, 1e3 * r.amplitude * np.sin(50.0 * t - r.phase), atol=1e-12)
    assert np.max(np.abs(x)) == pytest.approx(1e3 * r.amplitude, rel=1e-3)


def test_static_input_plots_over_one_second():
    r = _system().base_motion_response(0.001, 0.0)
    t, y = _lines(r.plot())["absolute x(t)"]
    assert t[-1] == 1.0 and np.all(y == 0.0)


@pytest.mark.parametrize("label,key", [
    ("base motion", "base_amplitude_m"),
    ("at", "forcing_frequency_rad_s"),
    ("r =", "frequency_ratio"),
    ("absolute amplitude", "absolute_amplitude_m"),
    ("X/Y =", "displacement_transmissibility"),
    ("relative amplitude", "relative_amplitude_m"),
    ("force on the base", "base_force_amplitude_n"),
])
def test_base_motion_summary_numbers_are_the_dict_values(label, key):
    r = _system().base_motion_response(0.002, 70.0)
    assert _numbers_after(r.summary(), label) == pytest.approx(r.to_dict()[key], rel=5e-4)


@pytest.mark.parametrize("label,key", [
    ("unbalance", "unbalance_kg_m"),
    ("at", "forcing_frequency_rad_s"),
    ("r =", "frequency_ratio"),
    ("amplitude", "steady_state_amplitude_m"),
    ("force", "unbalance_force_amplitude_n"),
    ("transmitted", "transmitted_force_amplitude_n"),
])
def test_unbalance_summary_numbers_are_the_dict_values(label, key):
    r = _system().unbalance_response(0.01, 50.0)
    assert _numbers_after(r.summary(), label) == pytest.approx(r.to_dict()[key], rel=5e-4)
    assert " m," in r.summary() and " N" in r.summary()
