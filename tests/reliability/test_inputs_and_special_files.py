"""Issue #15: files read by batch workers count as inputs; special files are never read; the
modes JSON of a large model stays small (mode shapes left out above a size, with a note)."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "examples" / "quarter_car.toml"


def _batch(tmp_path: Path, model: Path) -> Path:
    spec = tmp_path / "batch.toml"
    spec.write_text(f'schema_version = 1\nanalysis = "modes"\nmodel = "{model}"\nchunk_size = 1\n'
                    '[vary."body.mass"]\nstart = "200 kg"\nstop = "300 kg"\nnum = 4\n')
    return spec


@pytest.mark.parametrize("workers", ["1", "2"])
def test_a_batch_never_writes_over_a_model_its_workers_read(tmp_path, run_cli, workers):
    """The model is named like a results table (TOML inside): ``-o`` onto it is refused with
    ``--overwrite`` too, before any work, and the file is intact (with -j 2 only the workers read it)."""
    model = tmp_path / "model.csv"
    model.write_bytes(MODEL.read_bytes())
    before = model.read_bytes()
    code, out, err = run_cli("batch", _batch(tmp_path, model), "-o", model, "-j", workers, "-q", "--overwrite")
    assert code == 2 and err.startswith("error:") and "model.csv" in err, err
    assert model.read_bytes() == before
    assert not (tmp_path / "model.csv.parts").exists()


def test_worker_reads_come_back_as_inputs(tmp_path):
    """The runner's worker wrapper returns what the worker read; the parent adds it to the run."""
    from vibrolab.batch.runner import _run_chunk_recording_inputs
    from vibrolab.batch.spec import load_batch
    from vibrolab.io import output

    model = tmp_path / "m.toml"
    model.write_bytes(MODEL.read_bytes())
    spec = load_batch(_batch(tmp_path, model))
    st = os.stat(model)
    rows, read = _run_chunk_recording_inputs(spec, [(0, dict(spec.tasks[0]))])
    assert rows[0]["status"] == "ok" and (st.st_dev, st.st_ino) in read
    with output.guarded():
        output.add_input_ids(read)
        with pytest.raises(output.OutputError, match="input"):
            output.check_target(model)


@pytest.mark.parametrize("argv", [
    ["modes", "/dev/zero"], ["models", "show", "/dev/zero"], ["faults", "/dev/zero"],
    ["ride", "quarter-car-2dof", "--road", "/dev/zero", "--speed", "20 m/s"],
    ["batch", "/dev/zero", "-q", "-j", "1"], ["rotor", "/dev/zero", "modes", "--speed", "3600 rpm"],
    ["damping", "/dev/zero"], ["spectrum", "/dev/zero"],
])
def test_special_files_are_refused_not_read(argv, run_cli):
    code, out, err = run_cli(*argv)
    assert code == 2 and err.count("\n") == 1 and err.startswith("error:") and "zero" in err, err


def test_a_fifo_is_refused_without_blocking(tmp_path, run_cli):
    fifo = tmp_path / "model.toml"
    os.mkfifo(fifo)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    for argv in (["modes", fifo], ["faults", fifo], ["simulate", "sdof", "--force", f"mass=file:{fifo}"]):
        code, out, err = run_cli(*argv)
        assert code == 2 and "not a regular file" in err, (argv, err)


def test_the_guarded_reader_refuses_special_and_oversized_files(tmp_path):
    from vibrolab.exceptions import ParameterError
    from vibrolab.validation import read_user_bytes

    with pytest.raises(ParameterError, match=r"^/dev/zero: not a regular file"):
        read_user_bytes("/dev/zero", what="model file")
    with pytest.raises(ParameterError, match="is a directory, not a model file"):
        read_user_bytes(tmp_path, what="model file")
    big = tmp_path / "big.toml"
    big.write_bytes(b"x" * 1001)
    with pytest.raises(ParameterError, match=r"1,001 bytes; the limit for a model file is 1,000"):
        read_user_bytes(big, what="model file", max_bytes=1000)
    assert read_user_bytes(big, max_bytes=2000) == b"x" * 1001


def test_modes_json_of_a_large_model_leaves_the_shapes_out_with_a_note(run_cli):
    code, out, err = run_cli("modes", "chain", "--set", "n=6000", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert "mode_shapes" not in d and d["mode_shapes_left_out"] == 6000 * 20
    assert any("--shapes" in n and "120,000 values" in n for n in d["notes"])
    code, out, err = run_cli("modes", "chain", "--set", "n=6000", "--json", "--shapes")
    d = json.loads(out)
    assert len(d["mode_shapes"]) == 20 and len(d["mode_shapes"][0]) == 6000
    code, out, err = run_cli("modes", "chain", "--set", "n=40", "--json")  # small: the key stays
    assert len(json.loads(out)["mode_shapes"]) == 40


def test_all_modes_of_a_huge_model_are_refused_with_the_size_and_limit(run_cli):
    code, out, err = run_cli("modes", "chain", "--set", "n=20000", "--modes", "all")
    assert code == 2 and "400,000,000 mode-shape values" in err and "33,554,432" in err, err
    code, out, err = run_cli("modes", "chain", "--set", "n=20000", "--modes", "1000", "--shapes", "--json")
    assert code == 2 and "error: --shapes asks for 20,000,000" in err and "10,000,000" in err, err


def test_an_empty_table_is_written_as_csv(tmp_path, run_cli):
    """A store with no measurements exports a header-only CSV (it was refused as 'text')."""
    db = tmp_path / "h.db"
    assert run_cli("monitor", "init", "--db", db)[0] == 0
    code, out, err = run_cli("monitor", "export", "--format", "csv", "-o", tmp_path / "m.csv", "--db", db)
    assert code == 0, err
    assert (tmp_path / "m.csv").read_text().count("\n") <= 1


def test_the_sniffer_keeps_text_and_csv_apart(tmp_path):
    from vibrolab.io.output import sniff

    cases = {"a,b,c\n": "CSV", "a,b\n1,2\n": "CSV", "x = [1, 2]\n": "text", "Hello, world\n": "text",
             "# Report\n\nvibrolab, 2026\n": "text", "": None}
    for i, (text, kind) in enumerate(cases.items()):
        p = tmp_path / f"f{i}"
        p.write_text(text)
        assert sniff(p) == kind, (text, sniff(p))


@pytest.mark.parametrize("argv", [
    ["batch", str(ROOT / "examples" / "batch_sdof_sweep.toml"), "-q", "--scheduler", "0.0 furlong"],
    ["monitor", "ingest", str(MODEL), "-m", "x", "-p", "y", "--scheduler", "0.0 furlong", "--db", "{db}"],
])
def test_a_malformed_scheduler_address_is_a_one_line_error(argv, run_cli, tmp_path):
    db = tmp_path / "h.db"
    if argv[0] == "monitor":
        assert run_cli("monitor", "init", "--db", db)[0] == 0
        (tmp_path / "m.toml").write_text('[machine]\nname = "x"\n[[shaft]]\nname = "s"\nspeed = "10 Hz"\n')
        assert run_cli("monitor", "add-machine", tmp_path / "m.toml", "--db", db)[0] == 0, "machine"
    code, out, err = run_cli(*[a.replace("{db}", str(db)) for a in argv])
    assert code == 2 and "scheduler '0.0 furlong': expected a Dask scheduler address" in err, err
