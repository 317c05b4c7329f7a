"""Issue #15 item 1 on a Dask scheduler: files read by Dask workers count as the run's inputs
(returned with each chunk, as the local process pool does), so a batch never writes over them."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "examples" / "quarter_car.toml"


@pytest.fixture(scope="module")
def cluster():
    """One worker *process* (its reads are invisible to this process's audit hook)."""
    distributed = pytest.importorskip("distributed")
    c = distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                                 dashboard_address=None, silence_logs=40)
    yield c
    c.close()


def _spec(tmp_path: Path, model: Path):
    from vibrolab.batch.spec import load_batch

    spec = tmp_path / "batch.toml"
    spec.write_text(f'schema_version = 1\nanalysis = "modes"\nmodel = "{model}"\nchunk_size = 1\n'
                    '[vary."body.mass"]\nstart = "200 kg"\nstop = "300 kg"\nnum = 2\n')
    return load_batch(spec)


def test_dask_workers_reads_come_back_as_inputs(tmp_path, cluster):
    """Only the worker reads the model here (the runner's own list of named files is bypassed):
    after the chunks come back the model is an input and writing over it is refused."""
    from vibrolab.batch.runner import _execute_dask, chunks_of
    from vibrolab.io import output

    model = tmp_path / "m.toml"
    model.write_bytes(MODEL.read_bytes())
    spec = _spec(tmp_path, model)
    chunks = chunks_of(spec)
    with output.guarded():
        done = dict(_execute_dask(spec, chunks, list(range(len(chunks))), cluster.scheduler_address))
        assert sorted(done) == list(range(len(chunks))) and all(r[0]["status"] == "ok" for r in done.values())
        with pytest.raises(output.OutputError, match="input"):
            output.check_target(model)


def test_a_dask_batch_never_writes_over_its_model(tmp_path, cluster):
    from vibrolab.batch.runner import run_batch
    from vibrolab.io import output

    model = tmp_path / "model.csv"  # TOML inside, named like a results table
    model.write_bytes(MODEL.read_bytes())
    before = model.read_bytes()
    with output.guarded(overwrite=True), pytest.raises(output.OutputError, match="model.csv"):
        run_batch(_spec(tmp_path, model), out=model, scheduler=cluster.scheduler_address, progress=False)
    assert model.read_bytes() == before and not (tmp_path / "model.csv.parts").exists()
