"""Reports for every library model, for a model with rigid-body modes and one with
non-proportional damping; Markdown output; atomic writing."""

from __future__ import annotations

import numpy as np
import pytest

from vibrolab.library import names as library_names
from vibrolab.model.system import System
from vibrolab.report.model_report import build_report, equation_lines


def _names():
    return list(library_names())


@pytest.mark.parametrize("name", _names())
def test_every_library_model_reports(name):
    from vibrolab.io.model_file import load_model
    from vibrolab import library

    frame = library.get_entry(name).category == "structures"  # beam FE models: drawn as frames
    system = load_model(name)
    rep = build_report(system, progress=False)
    html = rep.to_html()
    rep.close()
    for section in ("Summary", "Model", "Equations of motion", "Modes", "Frequency response", "Time response"):
        assert f">{section}</h2>" in html
    assert ('class="frame-schematic"' if frame else 'class="schematic"') in html and "NaN" not in html


def test_rigid_body_modes_read_correctly():
    # two masses joined by a spring, free in space: one rigid-body mode at 0 Hz and
    # one elastic mode at sqrt(k (m1 + m2)/(m1 m2)) (Rao, Mechanical Vibrations, §5.7)
    m1, m2, k = 2.0, 3.0, 600.0
    s = System.from_matrices(np.diag([m1, m2]), [[k, -k], [-k, k]], dofs=("left", "right"), name="free-free pair")
    html = build_report(s, progress=False).to_html()  # the modal warning is shown in the report
    assert "1 rigid-body mode(s) at zero frequency" in html and 'class="warn"' in html
    f = np.sqrt(k * (m1 + m2) / (m1 * m2)) / (2 * np.pi)
    assert f"{f:.3g} Hz" in html


def test_non_proportional_damping_reads_as_complex_modes():
    M = np.diag([1.0, 1.0])
    K = np.array([[2000.0, -1000.0], [-1000.0, 1000.0]])
    C = np.array([[30.0, 0.0], [0.0, 0.0]])  # one dashpot to ground: not proportional
    s = System.from_matrices(M, K, C, dofs=("a", "b"), name="non-proportional")
    html = build_report(s, progress=False).to_html()
    assert "modes are complex" in html


def test_equation_lines_read_off_the_matrices():
    s = System.from_matrices(np.diag([2.0]), [[800.0]], [[4.0]], dofs=("x",))
    tex, plain = equation_lines(s)
    assert plain == ["2 x'' + 4 x' + 800 x = f_x(t)"]


def test_markdown_report_and_atomic_write(tmp_path, run_cli, monkeypatch):
    code, out, err = run_cli("report", "sdof", "--format", "md", "--out", tmp_path / "r.md", "--quiet")
    assert code == 0, err
    text = (tmp_path / "r.md").read_text()
    assert "## Modes" in text and "![" in text
    pngs = list((tmp_path / "r_files").glob("*.png"))
    assert len(pngs) >= 4 and all(p.stat().st_size > 1000 for p in pngs)
    # a failure midway leaves no report behind
    import vibrolab.report.model_report as mr

    def boom(*a, **k):
        raise RuntimeError("simulated failure")

    monkeypatch.setattr(mr, "_time_section", boom)
    target = tmp_path / "fail.html"
    code, out, err = run_cli("report", "sdof", "--out", target, "--quiet")
    assert code == 1 and not target.exists()
    assert list(tmp_path.glob(".fail.html*")) == []


def test_report_format_follows_the_out_suffix(tmp_path, run_cli):
    code, out, err = run_cli("report", "sdof", "--out", tmp_path / "r.md", "--quiet")
    assert code == 0 and (tmp_path / "r_files").is_dir()
    code, out, err = run_cli("report", "sdof", "--format", "md", "--out", tmp_path / "x.html", "--quiet")
    assert code == 2 and "does not match" in err
    code, out, err = run_cli("report", "sdof", "--out", tmp_path / "missing" / "r.html", "--quiet")
    assert code == 2 and "does not exist" in err
