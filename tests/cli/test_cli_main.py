"""The CLI's own contract: one-line errors, --debug, warnings as one line, fast start."""

import subprocess
import sys


def test_debug_shows_traceback_and_keeps_status_2(run_cli, capsys):
    code, out, err = run_cli("--debug", "sdof", "--mass", "-1", "--stiffness", "4000")
    assert code == 2
    assert "Traceback" in err and err.strip().splitlines()[-1].startswith("error: ")


def test_usage_errors_are_one_line(run_cli):
    code, out, err = run_cli("sdof", "--mass", "10", "--stiffness", "4000", "--frequency", "3", "--force", "1")
    assert code == 2 and len(err.strip().splitlines()) == 1 and err.startswith("error: ")
    code, out, err = run_cli("nonexistent-command")
    assert code == 2 and err.startswith("error: No such command")


def test_library_warnings_print_as_one_line():
    # a model with no stiffness to ground warns (rigid-body mode) through the CLI as 'warning: ...'
    r = subprocess.run([sys.executable, "-m", "vibrolab.cli.main", "modes", "chain", "--set", "fixed_both_ends=false",
                        "--json"], capture_output=True, text=True)
    for line in r.stderr.splitlines():
        assert line.startswith("warning: ") or line.startswith("  "), line


def test_help_imports_no_heavy_libraries():
    code = ("import sys; from vibrolab.cli.main import main; main(['--help']); "
            "heavy = [m for m in ('matplotlib', 'sympy', 'pandas', 'numba', 'pint', 'scipy') if m in sys.modules]; "
            "print('HEAVY', heavy)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert "HEAVY []" in r.stdout, r.stdout + r.stderr


def _csv(path):
    import numpy as np

    t = np.arange(2000) / 1000.0
    np.savetxt(path, np.c_[t, np.sin(2 * np.pi * 50 * t)], delimiter=",", header="time,acc", comments="")
    return path


def test_a_value_spelled_like_a_global_flag_reaches_its_option(run_cli, tmp_path):
    import json

    from vibrolab.cli import _output

    rec = _csv(tmp_path / "rec.csv")
    code, out, err = run_cli("features", rec, "--units", "--debug", "--json")
    assert code == 0, err
    assert json.loads(out)["channels"][0]["units"] == "--debug" and _output.DEBUG is False  # a value, not the flag
    code, out, err = run_cli("--debug", "features", rec, "--units=--overwrite", "--json", "--debug")
    assert code == 0 and json.loads(out)["channels"][0]["units"] == "--overwrite" and _output.DEBUG is True
    # --overwrite as a value does not allow overwriting; as a flag after the sub-command it does
    foreign = tmp_path / "foreign.png"
    foreign.write_bytes(b"my figure")
    code, out, err = run_cli("spectrum", rec, "--units", "--overwrite", "--plot", foreign)
    assert code == 2 and "not written by vibrolab" in err and foreign.read_bytes() == b"my figure"
    code, out, err = run_cli("spectrum", rec, "--plot", foreign, "--overwrite")
    assert code == 0 and foreign.read_bytes()[:4] == b"\x89PNG"


def test_after_double_dash_nothing_is_a_global_flag(run_cli, tmp_path, monkeypatch):
    import json

    monkeypatch.chdir(tmp_path)
    _csv(tmp_path / "--debug")  # a recording whose name is the flag's
    code, out, err = run_cli("features", "--json", "--", "--debug")
    assert code == 0, err
    assert json.loads(out)["file"] == "--debug"


def test_repeated_options_are_refused_with_a_flag_like_value(run_cli, tmp_path):
    rec = _csv(tmp_path / "rec.csv")
    code, out, err = run_cli("features", rec, "--units", "g", "--units", "--debug")
    assert code == 2 and err == "error: --units given twice; give it once (the last one would silently win) " \
                                "(see 'vibrolab features --help')\n"
    code, out, err = run_cli("sdof", "--mass", "5", "--mass", "6", "--stiffness", "4000", "--debug")
    assert code == 2 and "Traceback" in err and err.strip().splitlines()[-1].startswith("error: --mass given twice")
