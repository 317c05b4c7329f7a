"""Issue 16, second round: the opt-in methods (MED, cyclic coherence), a speed far off, the calibrated
confidence and the several-channel report.

Oracles: MED — the kurtosis N/k of the sparse impulse train that was blurred (what a perfect
deconvolution gives back); cyclic coherence — the closed form m/(1 + m²/2) of amplitude-modulated
white noise at its cyclic frequency; developer records — the MANIFEST's ground truth; the
calibration — probabilities fixed by construction and the synthetic generator's labels.
"""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

from vibrolab.exceptions import ParameterError, VibrolabWarning
from vibrolab.io.signals import read_signal
from vibrolab.monitoring.diagnose import diagnose
from vibrolab.monitoring.methods import cyclic_ees, med_filter


def _quiet(fn, *a, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", VibrolabWarning)
        return fn(*a, **kw)


def _bearing_names(d):
    return [r.fault for r in d.findings if r.fault.startswith("bearing_")]


def test_med_gives_back_the_impulses_a_resonance_blurred():
    rng = np.random.default_rng(3)
    n, k = 20000, 40
    s = np.zeros(n)
    idx = np.sort(rng.choice(np.arange(100, n - 100), k, replace=False))
    s[idx] = 1.0
    t = np.arange(60)
    h = np.exp(-t / 8) * np.sin(2 * np.pi * 0.2 * t)  # a ringing transmission path
    x = np.convolve(s, h)[:n] + 1e-3 * rng.standard_normal(n)
    r = med_filter(x, length=64)
    oracle = n / k  # kurtosis Σy⁴·N/(Σy²)² of k unit impulses in N samples
    assert r.kurtosis_in < 0.3 * oracle
    assert r.kurtosis_out == pytest.approx(oracle, rel=0.05)
    top = np.sort(np.argsort(np.abs(r.output))[-k:])
    delays = top - idx  # the filter's one delay, the same for every impulse
    assert np.all(delays == delays[0])


@pytest.mark.parametrize("alpha_hz", [107.3, 140.6, 300.1])
def test_cyclic_coherence_of_modulated_noise_matches_the_closed_form(alpha_hz):
    """x = (1 + m cos 2παt)·n(t), n white: |γ(α, f)| = m/(1 + m²/2) at every f, 0 elsewhere."""
    fs, n, m = 12000.0, 120000, 0.5
    t = np.arange(n) / fs
    x = (1 + m * np.cos(2 * np.pi * alpha_hz * t)) * np.random.default_rng(1).standard_normal(n)
    e = cyclic_ees(x, fs, 700.0)
    sel = e.frequency_hz > 20
    j = int(np.argmax(np.where(sel, e.amplitude, 0)))
    assert e.frequency_hz[j] == pytest.approx(alpha_hz, abs=2 * e.resolution_hz)
    assert e.amplitude[j] == pytest.approx(m / (1 + m * m / 2), rel=0.1)
    assert np.median(e.amplitude[sel]) < 0.1 * e.amplitude[j]  # no coherence away from α, 2α


def test_method_is_checked_and_reported():
    x = np.random.default_rng(0).standard_normal(24000)
    with pytest.raises(ParameterError, match="method must be one of .* got 'kurtogram'"):
        diagnose(x, fs=12000.0, bearing="6205", speed_hz=30.0, method="kurtogram")
    d = _quiet(diagnose, x, fs=12000.0, bearing="6205", speed_hz=30.0, method="cyclic")
    assert d.to_dict()["method"] == "cyclic" and d.verdict == "no_fault"


@pytest.mark.parametrize("method, rel, truth", [
    ("med", "cwru/118.mat", "bearing_rolling_element"), ("med", "cwru/105.mat", "bearing_inner_race"),
    ("cyclic", "cwru/118.mat", "bearing_rolling_element"), ("cyclic", "cwru/105.mat", "bearing_inner_race"),
    ("cyclic", "cwru/130.mat", "bearing_outer_race")])
def test_opt_in_methods_never_name_a_wrong_part(data_dir, method, rel, truth):
    """MED alone turns CWRU 118's (a ball fault) band-limited BPFO comb into the strongest family at
    32–192 taps; confirmed against the pre-whitened full band it stays a candidate."""
    path = data_dir / rel
    if not path.exists():
        pytest.skip(f"{rel} not present")
    d = _quiet(diagnose, read_signal(path), bearing="6205", method=method)
    assert set(_bearing_names(d)) <= {truth}
    if truth != "bearing_rolling_element":
        assert _bearing_names(d) == [truth]


@pytest.mark.parametrize("rel, truth, off", [
    ("cwru/105.mat", "bearing_inner_race", -0.15), ("cwru/105.mat", "bearing_inner_race", 0.10),
    ("cwru/130.mat", "bearing_outer_race", 0.10), ("cwru/130.mat", "bearing_outer_race", -0.15),
    ("cwru/222.mat", "bearing_rolling_element", 0.10), ("cwru/97.mat", "healthy", -0.15),
    ("mfpt/InnerRaceFault_vload_1.mat", "bearing_inner_race", 0.10),
    ("mfpt/InnerRaceFault_vload_1.mat", "bearing_inner_race", -0.08),
])
def test_a_speed_far_off_is_corrected_or_doubted_never_a_wrong_name(data_dir, rel, truth, off):
    path = data_dir / rel
    if not path.exists():
        pytest.skip(f"{rel} not present")
    sig = read_signal(path)
    true_hz = (sig.metadata.get("rpm") or 0) / 60 or sig.metadata["shaft_frequency_hz"]
    d = _quiet(diagnose, sig, bearing="NICE" if "mfpt" in rel else "6205", speed_hz=true_hz * (1 + off))
    named = _bearing_names(d)
    assert not named or named == [truth], d.summary()
    if named:  # named only at the corrected speed, and with the doubt carried
        assert d.speed_hz == pytest.approx(true_hz, rel=0.01)
        assert d.findings[0].evidence.get("doubt") and d.findings[0].confidence <= 0.5
    else:
        assert d.verdict in ("inconclusive", "no_fault" if truth == "healthy" else "inconclusive")


def test_cwru_105_given_15_percent_low_is_named_at_the_corrected_speed(data_dir):
    path = data_dir / "cwru/105.mat"
    if not path.exists():
        pytest.skip("cwru/105.mat not present")
    with pytest.warns(VibrolabWarning, match=r"\+17\.\d % from the speed .* its harmonics explain the spectrum"):
        d = diagnose(read_signal(path), bearing="6205", speed_hz=0.85 * 1797 / 60)
    assert _bearing_names(d) == ["bearing_inner_race"] and "wide search" in d.speed_source


def test_synthetic_records_with_a_wrong_speed_never_name_a_wrong_part():
    from vibrolab.monitoring.synthetic import synthetic_cases

    wrong, named_right = [], 0
    for case in synthetic_cases(levels_db=(0, 6), per_level=1, seed=11):
        for off in (0.10, -0.15):
            d = _quiet(diagnose, case.x, fs=case.fs, bearing=case.bearing, speed_hz=case.shaft_hz * (1 + off), units="m/s^2")
            named = _bearing_names(d)
            if named and named != [case.kind]:
                wrong.append((case.kind, case.inr_db, off, named))
            named_right += bool(named)
    assert not wrong
    assert named_right >= 8  # of 16 faulty (the shaft comb leads the wide search back to the speed)


def test_calibration_map_is_monotone_and_recovers_known_probabilities():
    from vibrolab.monitoring.calibration import CALIBRATION, calibrated_confidence, fit_isotonic

    probs = [p for _, p in CALIBRATION]
    assert probs == sorted(probs) and all(0 < p < 1 for p in probs)
    grid = np.linspace(0, 1, 101)
    vals = [calibrated_confidence(s) for s in grid]
    assert all(b >= a for a, b in zip(vals, vals[1:]))
    # scores whose P(right) is known by construction: P = 0.5 + 0.45·s
    rng = np.random.default_rng(5)
    s = rng.uniform(0, 1, 4000)
    right = rng.uniform(0, 1, s.size) < 0.5 + 0.45 * s
    table = fit_isotonic(s, right, min_bin=200)
    ps = [p for _, p in table]
    assert ps == sorted(ps)
    for q in (0.1, 0.5, 0.9):
        assert calibrated_confidence(q, table) == pytest.approx(0.5 + 0.45 * q, abs=0.08)


def test_calibrated_confidence_holds_on_a_held_out_seed():
    """The map was fitted on seed 2026 (benchmarks/fit_confidence_calibration.py); on seed 2027, in
    every bin of the reported confidence holding ≥ 8 named findings, the fraction right is within
    0.1 of the bin's mean confidence (the 500-case check: docs/monitoring.md)."""
    from vibrolab.monitoring.synthetic import synthetic_cases

    bins: dict = {}
    for case in synthetic_cases(levels_db=(0, 6), per_level=3, seed=2027, kinds=(
            "bearing_outer_race", "bearing_inner_race", "bearing_rolling_element")):
        d = _quiet(diagnose, case.x, fs=case.fs, bearing=case.bearing, speed_hz=case.shaft_hz, units="m/s^2")
        top = next((r for r in d.findings if r.fault.startswith("bearing_")), None)
        if top is not None:
            assert 0.0 <= top.evidence["evidence_score"] <= 1.0
            bins.setdefault(min(int(top.confidence * 10), 9), []).append((top.confidence, top.fault == case.kind))
    checked = [b for b in bins.values() if len(b) >= 8]
    assert sum(len(b) for b in checked) >= 15
    for b in checked:
        assert abs(np.mean([r for _, r in b]) - np.mean([c for c, _ in b])) <= 0.1


def _small_figure(*_a, **_k):  # the reports' layout and escaping are tested, not the spectra's drawing
    from matplotlib.figure import Figure

    fig = Figure(figsize=(2, 1))
    fig.add_subplot().plot([0, 1])
    return fig


def test_report_with_several_channels(data_dir, tmp_path, monkeypatch):
    from click.testing import CliRunner

    from vibrolab.monitoring.diagnose import Diagnosis

    from vibrolab.cli.main import cli

    path = data_dir / "cwru/130.mat"
    if not path.exists():
        pytest.skip("cwru/130.mat not present")
    monkeypatch.setattr(Diagnosis, "plot", _small_figure)
    out = tmp_path / "two.html"
    r = CliRunner().invoke(cli, ["diagnose", str(path), "--channel", "DE:6205", "--channel", "FE:6203", "--report", str(out),
                                 "--json"])
    assert r.exit_code == 0, r.output
    html = out.read_text()
    assert "Combined verdict" in html and "Channel X130_DE_time (6205): Why this verdict" in html
    assert "Channel X130_FE_time (6203): Indicators checked" in html and html.count("<svg") >= 2
    assert json.loads(r.stdout)["verdict"] == "fault"


def test_several_channel_report_escapes_text(monkeypatch):
    from vibrolab.monitoring.diagnose import Diagnosis
    from vibrolab.monitoring.multichannel import diagnose_channels
    from vibrolab.report.diagnosis_report import build_multichannel_report
    from vibrolab.signal.record import Signal

    rng = np.random.default_rng(2)
    sig = Signal(rng.standard_normal((2, 24000)), 12000.0, ("<b>DE</b>", "FE&<i>"), ("m/s^2", "m/s^2"), "<script>x</script>.csv", {})
    monkeypatch.setattr(Diagnosis, "plot", _small_figure)
    m = _quiet(diagnose_channels, sig, [("<b>DE</b>", "6205"), ("FE&<i>", "6203")], speed_hz=30.0)
    html = build_multichannel_report(m).to_html()
    assert "<script>x" not in html and "<b>DE" not in html and "&lt;b&gt;DE&lt;/b&gt;" in html
