"""Every result class meets the result contract (docs/architecture.md, "Every result"):

* ``summary()`` is human text with units that shows the key numbers of ``to_dict()`` (read back
  from the text, equal to the printed precision);
* ``plot()`` returns a matplotlib Figure, ``plot(ax=ax)`` draws on the given Axes, and the
  plotted data (read back from the Line2D / bar patches / mesh) are the result's arrays;
* ``to_dataframe()`` of a table result has the result's arrays as columns.

Where a closed form is at hand the result's own numbers are also checked against it (a sine's
amplitude and r.m.s., the bearing kinematics, the Wk weighting at 5 Hz, a rigid oscillator's
spectral acceleration), so the checks cannot pass on a wrong number shown consistently.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
pd = pytest.importorskip("pandas")
from matplotlib.figure import Figure  # noqa: E402

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def numbers(text: str) -> list[float]:
    return [float(m) for m in _NUMBER.findall(text)]


def assert_shows(text: str, value: float, digits: int = 5):
    """``value`` appears in ``text`` to ``digits`` significant digits (or a percentage of it)."""
    rel = 0.5 * 10.0 ** (1 - digits) * 1.0001
    shown = numbers(text)
    ok = any(math.isclose(v, value, rel_tol=rel, abs_tol=1e-300) or math.isclose(v / 100, value, rel_tol=rel)
             for v in shown)
    assert ok, f"{value!r} not shown in:\n{text}"


def assert_draws(result, **kwargs):
    """plot() → a Figure; plot(ax=ax) draws on ``ax`` and returns its Figure; returns that ax."""
    fig = result.plot(**kwargs)
    assert isinstance(fig, Figure) and fig.axes
    own = Figure()
    ax = own.add_subplot()
    assert result.plot(ax=ax, **kwargs) is own
    assert ax.has_data()
    return ax


def dashed_x(ax) -> list[float]:
    """x of every vertical dashed marker line (axvline) on ``ax``."""
    out = []
    for ln in ax.get_lines():
        x = np.asarray(ln.get_xdata(), dtype=float)
        if ln.get_linestyle() == "--" and x.size == 2 and x[0] == x[1]:
            out.append(float(x[0]))
    return sorted(out)


FS = 1000.0
T = np.arange(2000) / FS  # 2 s: every sine below has an integer number of cycles


@pytest.fixture(scope="module")
def two_sines():
    # channel a: 2 g at 50 Hz + 0.5 g at 120 Hz; channel b: 1 m/s² at 80 Hz
    a = 2.0 * np.sin(2 * np.pi * 50 * T) + 0.5 * np.sin(2 * np.pi * 120 * T)
    b = np.sin(2 * np.pi * 80 * T)
    return np.vstack([a, b]), ("a", "b"), ("g", "m/s^2")


# ------------------------------------------------------------------------------ signal/
def test_spectrum(two_sines):
    from vibrolab.signal.spectrum import amplitude_spectrum

    x, ch, un = two_sines
    s = amplitude_spectrum(x, FS, channels=ch, units=un)
    d = s.to_dict()
    text = s.summary()
    # a sine of amplitude a reads a (peak scaling, Heinzel et al. 2002 §9)
    top = max((p for p in d["peaks"] if p["channel"] == "a"), key=lambda p: p["amplitude"])
    assert top["frequency_hz"] == pytest.approx(50.0, rel=1e-6) and top["amplitude"] == pytest.approx(2.0, rel=1e-4)
    for p in d["peaks"]:
        assert_shows(text, p["frequency_hz"], 6)
        assert_shows(text, p["amplitude"])
    assert_shows(text, d["resolution_hz"])
    assert "Hz" in text and " g" in text and "m/s^2" in text
    ax = assert_draws(s, n_peaks=0)
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    np.testing.assert_array_equal(lines["a"].get_xdata(), s.frequency_hz)
    np.testing.assert_array_equal(lines["b"].get_ydata(), s.amplitude[1])
    df = s.to_dataframe()
    assert list(df.columns) == ["a", "b"] and df.index.name == "frequency_hz"
    np.testing.assert_array_equal(df.index, s.frequency_hz)
    np.testing.assert_array_equal(df.to_numpy().T, s.amplitude)


def test_psd(two_sines):
    from vibrolab.signal.psd import psd

    x, ch, un = two_sines
    p = psd(x, FS, channels=ch, units=un)
    d = p.to_dict()
    text = p.summary()
    # Parseval: the r.m.s. from the PSD is the record's, √(2² + 0.5²)/√2 and 1/√2
    np.testing.assert_allclose(p.rms(), [math.sqrt(4.25 / 2), math.sqrt(0.5)], rtol=5e-3)
    for r in p.rms():
        assert_shows(text, float(r))
    for q in d["peaks"]:  # channel a's
        assert_shows(text, q["frequency_hz"], 6)
        assert_shows(text, q["amplitude"])
    assert "RMS" in text and "g^2/Hz" in text and "(m/s^2)^2/Hz" in text
    ax = assert_draws(p, lw=2.5)
    assert all(ln.get_linewidth() == 2.5 for ln in ax.get_lines())  # **style reaches the curves
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    np.testing.assert_array_equal(lines["a"].get_xdata(), p.frequency_hz)
    np.testing.assert_array_equal(lines["b"].get_ydata(), p.psd[1])
    df = p.to_dataframe()
    assert list(df.columns) == ["a", "b"]
    np.testing.assert_array_equal(df.index, d["frequency_hz"])
    np.testing.assert_array_equal(df.to_numpy().T, p.psd)


def test_spectrogram(two_sines):
    from vibrolab.signal.psd import spectrogram

    x, _, _ = two_sines
    sg = spectrogram(x[1], FS, n_per_segment=200)
    d = sg.to_dict()
    text = sg.summary()
    assert_shows(text, float(d["time_s"][0]))
    assert_shows(text, float(d["time_s"][-1]))
    assert_shows(text, d["fs_hz"])
    assert f"{len(d['time_s'])} time(s)" in text
    mean = sg.psd.mean(axis=1)
    k = int(np.argmax(mean))
    assert sg.frequency_hz[k] == pytest.approx(80.0)  # the 80 Hz sine, on a 5 Hz line
    assert_shows(text, float(sg.frequency_hz[k]), 6)
    assert_shows(text, float(mean[k]))
    ax = assert_draws(sg)
    mesh = ax.collections[0]
    level = 10 * np.log10(np.maximum(sg.psd, 1e-300))
    np.testing.assert_allclose(np.asarray(mesh.get_array()).reshape(level.shape), level)


def test_features(two_sines):
    from vibrolab.signal.features import features

    x, ch, un = two_sines
    f = features(x, FS, channels=ch, units=un)
    d = f.to_dict()
    text = f.summary()
    # closed forms: a sine of amplitude A has r.m.s. A/√2 and kurtosis 1.5; a + b sines: (Σ A²/2)^½
    assert f.rms[1] == pytest.approx(1 / math.sqrt(2), rel=1e-9) and f.kurtosis[1] == pytest.approx(1.5, rel=1e-6)
    assert f.rms[0] == pytest.approx(math.sqrt(4.25 / 2), rel=1e-9)
    for c in d["channels"]:
        for key in ("rms", "peak", "peak_to_peak", "crest_factor", "kurtosis"):
            assert_shows(text, c[key])
    assert_shows(text, d["fs_hz"])
    assert "m/s^2" in text and "crest factor" in text
    ax = assert_draws(f)
    heights = [r.get_height() for r in ax.patches]
    expect = [getattr(f, n)[i] for i in range(2) for n in ("rms", "peak", "crest_factor", "kurtosis")]
    np.testing.assert_allclose(heights, expect, rtol=1e-12)
    df = f.to_dataframe()
    assert list(df.index) == ["a", "b"] and df.index.name == "channel"
    for n in f.NAMES:
        np.testing.assert_array_equal(df[n].to_numpy(), getattr(f, n))
    assert list(df["units"]) == list(un)


# ------------------------------------------------------------------------------ identify/
M, K, C = 1.0, (2 * np.pi * 40.0) ** 2, 2 * 0.02 * (2 * np.pi * 40.0)  # fn = 40 Hz, ζ = 0.02


@pytest.fixture(scope="module")
def sdof_fit():
    """LSCF on the exact receptance 1/(k − ω²m + jωc) of an SDOF (fn = 40 Hz, ζ = 0.02)."""
    from vibrolab.identify.lscf import LSCF

    f = np.linspace(20.0, 60.0, 801)
    w = 2 * np.pi * f
    H = 1.0 / (K - w**2 * M + 1j * w * C)
    fitter = LSCF(1, max_order=10).fit(H, f)
    return fitter.result_, fitter.stabilisation_, f, H


@pytest.fixture(scope="module")
def frf_estimate():
    """H1 of a random force through a digital resonator whose pole is at 100 Hz."""
    from scipy.signal import bilinear, lfilter

    from vibrolab.identify.frf_estimation import estimate_frf

    rng = np.random.default_rng(1)
    n, fs = 2**14, 1000.0
    wd = 2 * np.pi * 100.0
    wa = 2 * fs * math.tan(wd / (2 * fs))  # pre-warped: the digital resonance falls at 100 Hz
    b, a = bilinear([1.0], [1.0, 2 * 0.02 * wa, wa * wa], fs)
    force = rng.normal(size=n)
    resp = lfilter(b, a, force) + 1e-7 * rng.normal(size=n)
    return estimate_frf(force, resp, fs, n_per_segment=1024)


def test_frf_estimate(frf_estimate):
    est = frf_estimate
    d = est.to_dict()
    text = est.summary()
    assert_shows(text, d["fs_hz"])
    assert f"{d['n_averages']} average(s)" in text
    assert_shows(text, float(np.mean(d["coherence"])), 4)
    # the resonance peak sits on the line nearest 100 Hz (Δf = 0.98 Hz); its |H| and coherence
    k = int(np.argmin(np.abs(est.frequency_hz - 100.0)))
    assert f"{est.frequency_hz[k]:.6g} Hz" in text
    assert_shows(text, float(d["magnitude"][k]))
    assert_shows(text, float(d["coherence"][k]), 4)
    ax = assert_draws(est)
    line = ax.get_lines()[0]
    pos = est.frequency_hz > 0
    np.testing.assert_array_equal(line.get_xdata(), est.frequency_hz[pos])
    np.testing.assert_array_equal(line.get_ydata(), np.abs(est.frf[0][pos]))
    df = est.to_dataframe()
    assert list(df.columns) == ["response/force", "coherence.response"] and df.index.name == "frequency_hz"
    np.testing.assert_array_equal(df["response/force"].to_numpy(), est.frf[0])
    np.testing.assert_array_equal(df["coherence.response"].to_numpy(), est.coherence[0])


def test_modal_fit(sdof_fit):
    fit, _, f, H = sdof_fit
    d = fit.to_dict()
    text = fit.summary()
    # the exact FRF is identified back to its parameters
    assert fit.natural_frequencies_hz[0] == pytest.approx(40.0 * math.sqrt(1 - 0.02**2), rel=1e-3)
    assert fit.damping_ratios[0] == pytest.approx(0.02, rel=1e-2)
    assert_shows(text, float(d["natural_frequencies_hz"][0]), 6)
    assert_shows(text, float(d["damping_ratios"][0]), 4)
    assert_shows(text, d["frequency_range_hz"][0])
    assert "Hz" in text and "damping ratio" in text
    ax = assert_draws(fit)
    measured, model = ax.get_lines()[:2]
    sel = (f >= fit.frequency_range_hz[0]) & (f <= fit.frequency_range_hz[1])
    np.testing.assert_array_equal(measured.get_xdata(), f[sel])
    np.testing.assert_array_equal(measured.get_ydata(), np.abs(H[sel]))
    np.testing.assert_allclose(model.get_ydata(), np.abs(fit.synthesize(model.get_xdata())[0]), rtol=1e-12)
    df = fit.to_dataframe()
    assert list(df.index) == [1] and df.index.name == "mode"
    np.testing.assert_array_equal(df["natural_frequency_hz"], fit.natural_frequencies_hz)
    np.testing.assert_array_equal(df["damping_ratio"], fit.damping_ratios)
    np.testing.assert_array_equal(df[[c for c in df.columns if c.startswith("shape.")]].to_numpy().T, fit.mode_shapes)


def test_stabilisation_diagram(sdof_fit):
    _, sd, _, _ = sdof_fit
    d = sd.to_dict()
    text = sd.summary()
    n_poles = sum(len(p["frequency_hz"]) for p in d["poles"])
    n_stable = sum(int(np.count_nonzero(p["stable"])) for p in d["poles"])
    assert n_stable > 0
    assert f"{n_poles} poles, {n_stable} stable" in text
    assert f"orders {min(d['orders'])}–{max(d['orders'])}" in text
    top = max((p for p in d["poles"] if np.any(p["stable"])), key=lambda p: p["order"])
    for fn, z in zip(np.asarray(top["frequency_hz"])[top["stable"]], np.asarray(top["damping_ratio"])[top["stable"]]):
        assert_shows(text, float(fn), 6)
        assert_shows(text, float(z), 4)
    ax = assert_draws(sd)
    stable_x = sorted(x for ln in ax.get_lines() if ln.get_marker() == "o" for x in ln.get_xdata())
    other_x = sorted(x for ln in ax.get_lines() if ln.get_marker() == "." for x in ln.get_xdata())
    np.testing.assert_array_equal(stable_x, np.sort(np.concatenate([f[s] for f, s in zip(sd.frequencies_hz, sd.stable)])))
    np.testing.assert_array_equal(other_x, np.sort(np.concatenate([f[~s] for f, s in zip(sd.frequencies_hz, sd.stable)])))
    df = sd.to_dataframe()
    assert list(df.columns) == ["order", "frequency_hz", "damping_ratio", "stable"] and len(df) == n_poles
    np.testing.assert_array_equal(df["frequency_hz"], np.concatenate(sd.frequencies_hz))
    np.testing.assert_array_equal(df["stable"], np.concatenate(sd.stable))
    np.testing.assert_array_equal(df["order"], np.repeat(sd.orders, [len(f) for f in sd.frequencies_hz]))


# ------------------------------------------------------------------------------ monitoring/
def test_envelope_spectrum():
    from vibrolab.monitoring.envelope import envelope_spectrum

    fs = 20_000.0
    t = np.arange(2**15) / fs
    # a 3 kHz carrier amplitude-modulated at 100 Hz: the squared envelope has its line at 100 Hz
    x = (1 + 0.5 * np.cos(2 * np.pi * 100 * t)) * np.sin(2 * np.pi * 3000 * t)
    env = envelope_spectrum(x, fs, band_hz=(2000.0, 4000.0), max_frequency_hz=500.0)
    d = env.to_dict()
    text = env.summary()
    k = int(np.argmax(env.amplitude[1:])) + 1
    assert env.frequency_hz[k] == pytest.approx(100.0, abs=env.resolution_hz)
    assert_shows(text, float(env.frequency_hz[k]), 6)
    assert_shows(text, float(env.amplitude[k]))
    for v in (*d["band_hz"], d["resolution_hz"]):
        assert_shows(text, v)
    assert "manual" in text and "Hz" in text
    ax = assert_draws(env)
    line = ax.get_lines()[0]
    np.testing.assert_array_equal(line.get_xdata(), env.frequency_hz)
    np.testing.assert_array_equal(line.get_ydata(), env.amplitude)


@pytest.fixture(scope="module")
def bearing():
    from vibrolab.monitoring.machine import Bearing

    return Bearing("de", n_elements=9, element_diameter=0.0079375, pitch_diameter=0.039, contact_angle=0.0, shaft="main")


def test_bearing_frequencies(bearing):
    from vibrolab.monitoring.faults import bearing_frequencies

    fr = 29.95
    bf = bearing_frequencies(bearing, fr)
    # Randall & Antoni (2011) eqs. (1)–(4), written out here
    r = 0.0079375 / 0.039
    expect = {"FTF": fr / 2 * (1 - r), "BSF": 0.039 / (2 * 0.0079375) * fr * (1 - r * r),
              "BPFO": 9 * fr / 2 * (1 - r), "BPFI": 9 * fr / 2 * (1 + r)}
    expect["2xBSF"] = 2 * expect["BSF"]
    d = bf.to_dict()
    for name, key in (("FTF", "ftf_hz"), ("BSF", "bsf_hz"), ("2xBSF", "two_bsf_hz"), ("BPFO", "bpfo_hz"), ("BPFI", "bpfi_hz")):
        assert d[key] == pytest.approx(expect[name], rel=1e-12)
    text = bf.summary()
    for key, v in d.items():
        assert_shows(text, v)
    assert "rpm" in text and "Hz" in text
    ax = assert_draws(bf, harmonics=2)
    fmax = ax.get_xlim()[1]
    want = sorted(h * v for v in (fr, *expect.values()) for h in (1, 2) if h * v <= fmax)
    np.testing.assert_allclose(dashed_x(ax), want, rtol=1e-12)
    # over a spectrum: the spectrum is the solid line, the markers the same
    f = np.linspace(0.0, 400.0, 801)
    a = np.exp(-f / 100.0)
    ax = assert_draws(bf, spectrum=(f, a), harmonics=1)
    solid = [ln for ln in ax.get_lines() if ln.get_linestyle() == "-"][0]
    np.testing.assert_array_equal(solid.get_xdata(), f)
    np.testing.assert_array_equal(solid.get_ydata(), a)
    np.testing.assert_allclose(dashed_x(ax), sorted([fr, *expect.values()]), rtol=1e-12)
    df = bf.to_dataframe()
    assert list(df.index) == ["FTF", "BSF", "2xBSF", "BPFO", "BPFI"] and list(df.columns) == ["frequency_hz", "order"]
    np.testing.assert_allclose(df["frequency_hz"], [expect[n] for n in df.index], rtol=1e-12)
    np.testing.assert_allclose(df["order"], df["frequency_hz"] / fr, rtol=1e-15)


def test_fault_frequencies(bearing):
    from vibrolab.monitoring.faults import fault_frequencies
    from vibrolab.monitoring.machine import Gear, Machine, Shaft

    m = Machine("test rig", shafts=(Shaft("main", 25.0),), bearings=(bearing,), gears=(Gear("pinion", 21, "main"),))
    ff = fault_frequencies(m)
    d = ff.to_dict()
    text = ff.summary()
    for ln in d["lines"]:
        assert ln["name"] in text
        assert_shows(text, ln["frequency_hz"])
    gmf = next(ln for ln in ff.lines if ln.name == "pinion GMF")
    assert gmf.frequency_hz == pytest.approx(21 * 25.0)  # GMF = z·f_shaft
    assert_shows(text, d["shafts"]["main"]["speed_rpm"])
    ax = assert_draws(ff)
    fmax = ax.get_xlim()[1]
    np.testing.assert_allclose(dashed_x(ax), sorted(ln.frequency_hz for ln in ff.lines if ln.frequency_hz <= fmax))
    ax = assert_draws(ff, kinds=("gear",))
    np.testing.assert_allclose(dashed_x(ax), sorted(ln.frequency_hz for ln in ff.lines if ln.kind == "gear"))
    df = ff.to_dataframe()
    assert list(df.columns) == ["name", "component", "kind", "frequency_hz", "formula"] and len(df) == len(ff.lines)
    np.testing.assert_array_equal(df["frequency_hz"], [ln.frequency_hz for ln in ff.lines])
    assert list(df["name"]) == [ln.name for ln in ff.lines]


def test_severity():
    from vibrolab.monitoring.severity import classify_severity

    sev = classify_severity(3.2, "iso_10816_1.class_II")
    d = sev.to_dict()
    assert d["zone"] == "C"  # 2.8 ≤ 3.2 < 7.1 mm/s
    text = sev.summary()
    for v in (d["velocity_rms_mm_s"], *d["boundaries_mm_s"]):
        assert_shows(text, v)
    assert "mm/s" in text and "zone C" in text
    ax = assert_draws(sev)
    bars = ax.patches
    b = d["boundaries_mm_s"]
    np.testing.assert_allclose([p.get_x() for p in bars], [0.0, *b])
    np.testing.assert_allclose([p.get_x() + p.get_width() for p in bars][:3], b)
    marker = [ln for ln in ax.get_lines()][0]
    np.testing.assert_array_equal(marker.get_xdata(), [3.2, 3.2])


# ------------------------------------------------------------------------------ vehicle/
def test_comfort_metrics():
    from vibrolab.vehicle.comfort import COMFORT_SCALE, evaluate_comfort

    fs = 400.0
    t = np.arange(8000) / fs  # 20 s, 100 cycles of 5 Hz
    cm = evaluate_comfort(0.5 * np.sin(2 * np.pi * 5.0 * t), fs, "Wk", method="fft")
    # a_w = A/√2·|Wk(5 Hz)|, |Wk(5 Hz)| = 1.0388 (REFERENCE §6.1, [S13])
    assert cm.weighted_rms_acceleration == pytest.approx(0.5 / math.sqrt(2) * 1.0388, rel=2e-4)
    d = cm.to_dict()
    text = cm.summary()
    for key in ("weighted_rms_acceleration_m_s2", "vdv_m_s1_75", "mtvv_m_s2"):
        assert_shows(text, d[key], 4)
    assert d["comfort_band"] in text and "m/s²" in text
    ax = assert_draws(cm)
    bars = ax.patches
    np.testing.assert_allclose([p.get_x() for p in bars], [lo for lo, _, _ in COMFORT_SCALE])
    np.testing.assert_allclose([p.get_x() + p.get_width() for p in bars][:-1], [hi for _, hi, _ in COMFORT_SCALE][:-1])
    np.testing.assert_array_equal(ax.get_lines()[0].get_xdata(), [cm.weighted_rms_acceleration] * 2)
    # several axes on one plot: one line each
    from dataclasses import replace

    from vibrolab.plotting import plot_comfort_metrics

    x = replace(cm, weighting="Wd", weighted_rms_acceleration=0.9)
    fig = plot_comfort_metrics({"z": cm, "x": x})
    assert [ln.get_xdata()[0] for ln in fig.axes[0].get_lines()] == [cm.weighted_rms_acceleration, 0.9]


def test_road_class_estimate():
    from vibrolab.vehicle.road import identify_iso8608_class, iso8608_road

    road = iso8608_road("C", length=400.0, spacing=0.05, seed=3)
    est = identify_iso8608_class(road)
    assert est.road_class == "C"  # synthesised as class C (geometric mean), identified back
    d = est.to_dict()
    text = est.summary()
    assert_shows(text, d["reference_psd_m3"], 3)
    assert_shows(text, d["waviness"], 3)
    for v in d["band_cycles_m"]:
        assert_shows(text, v)
    assert "class C" in text and "m³" in text
    ax = assert_draws(est)
    by_label = {ln.get_label(): ln for ln in ax.get_lines()}
    np.testing.assert_array_equal(by_label["measured PSD"].get_xdata(), est.spatial_frequency_cycles_m)
    np.testing.assert_array_equal(by_label["measured PSD"].get_ydata(), est.psd_m3)
    fit = next(ln for lab, ln in by_label.items() if lab.startswith("fit"))
    n = np.asarray(fit.get_xdata())
    np.testing.assert_allclose(fit.get_ydata(), est.reference_psd_m3 * (n / 0.1) ** -est.waviness, rtol=1e-12)
    assert n[0] == pytest.approx(d["band_cycles_m"][0]) and n[-1] == pytest.approx(d["band_cycles_m"][1])


# ------------------------------------------------------------------------------ applications/
def test_response_spectrum():
    from vibrolab.applications.shaking_table import response_spectrum

    fs = 200.0
    t = np.arange(1000) / fs
    a = 3.0 * np.sin(2 * np.pi * 2.0 * t)
    rs = response_spectrum(a, fs, np.linspace(0.0, 1.0, 21), (0.02, 0.05))
    d = rs.to_dict()
    # a rigid oscillator (T = 0) moves with the table: S_a(0) = PGA (Chopra §6.4)
    np.testing.assert_allclose(np.asarray(d["spectral_acceleration_m_s2"])[:, 0], d["peak_ground_acceleration_m_s2"])
    text = rs.summary()
    assert_shows(text, d["peak_ground_acceleration_m_s2"], 4)
    Sa = np.asarray(d["spectral_acceleration_m_s2"])
    for i in range(2):
        j = int(np.argmax(Sa[i]))
        assert_shows(text, d["periods_s"][j])
        assert_shows(text, Sa[i, j])
        assert_shows(text, Sa[i, j] / d["peak_ground_acceleration_m_s2"])
    assert "m/s²" in text and "2%" in text and "5%" in text
    ax = assert_draws(rs, lw=2.5)
    curves = ax.get_lines()[:2]
    assert [ln.get_linewidth() for ln in curves] == [2.5, 2.5]
    for i, ln in enumerate(curves):
        np.testing.assert_array_equal(ln.get_xdata(), rs.periods_s)
        np.testing.assert_array_equal(ln.get_ydata(), rs.spectral_acceleration_m_s2[i])


def test_specimen_response():
    from vibrolab.applications.shaking_table import specimen_response
    from vibrolab.model.builder import Model

    md = Model("two storeys")
    md.add_base("table")
    md.add_mass("m1", 100.0)
    md.add_mass("m2", 50.0)
    md.add_spring("k1", ("table", "m1"), 4e5)
    md.add_spring("k2", ("m1", "m2"), 2e5)
    t = np.linspace(0.0, 1.0, 401)
    res = specimen_response(md.build(), t, 2.0 * np.sin(2 * np.pi * 3.0 * t))
    d = res.to_dict()
    text = res.summary()
    for x, a in zip(d["peak_relative_displacement_m"], d["peak_absolute_acceleration_m_s2"]):
        assert_shows(text, x)
        assert_shows(text, a)
    assert_shows(text, d["peak_table_displacement_m"])
    assert "m1" in text and "(m)" in text
    ax = assert_draws(res)
    for i, ln in enumerate(ax.get_lines()):
        np.testing.assert_array_equal(ln.get_xdata(), res.time)
        np.testing.assert_allclose(ln.get_ydata(), np.asarray(res.relative_displacement)[i] * 1e3, rtol=1e-15)


def test_no_result_plot_registers_a_pyplot_figure(two_sines):
    import matplotlib.pyplot as plt

    from vibrolab.signal.features import features
    from vibrolab.signal.spectrum import amplitude_spectrum

    x, ch, un = two_sines
    before = len(plt.get_fignums())
    amplitude_spectrum(x, FS).plot()
    features(x, FS).plot()
    assert len(plt.get_fignums()) == before


def test_a_modal_fit_without_its_measurement_says_so(sdof_fit):
    from dataclasses import replace

    from vibrolab.exceptions import VibrolabError

    with pytest.raises(VibrolabError, match="no measured FRF"):
        replace(sdof_fit[0], measured=None).plot()
