"""The commands print their result's ``summary()`` (one rendering, so the CLI and Python agree)."""

from __future__ import annotations

import numpy as np


def _record(tmp_path):
    fs = 1000.0
    t = np.arange(2000) / fs
    x = 2.0 * np.sin(2 * np.pi * 50 * t) + 0.3 * np.sin(2 * np.pi * 170 * t)
    path = tmp_path / "rec.csv"
    np.savetxt(path, np.column_stack([t, x]), delimiter=",", header="time,x", comments="")
    return path, x, fs


def test_faults_prints_the_fault_frequencies_summary(run_cli):
    from vibrolab.monitoring.faults import fault_frequencies
    from vibrolab.monitoring.machine import Machine, Shaft, parse_bearing_spec

    code, out, err = run_cli("faults", "--bearing", "6205", "--speed", "1797 rpm")
    assert code == 0, err
    m = Machine("command line", shafts=(Shaft("shaft", 1797 / 60),),
                bearings=(parse_bearing_spec("6205", name="6205", shaft="shaft"),))
    assert out.strip() == fault_frequencies(m).summary()


def test_features_and_spectrum_print_the_summaries(run_cli, tmp_path):
    from vibrolab.io.signals import read_signal
    from vibrolab.signal.features import features
    from vibrolab.signal.spectrum import amplitude_spectrum

    path, x, fs = _record(tmp_path)
    sig = read_signal(path)
    code, out, err = run_cli("features", path)
    assert code == 0, err
    assert out.strip() == f"{path}: " + features(sig).summary()
    code, out, err = run_cli("spectrum", path, "--peaks", "3")
    assert code == 0, err
    text = amplitude_spectrum(sig, window="hann").summary(3)
    assert out.strip().endswith(text)
    assert "50 Hz" in text and "2 " in text  # the 2-unit, 50 Hz sine
