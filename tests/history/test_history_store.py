"""The store itself: migrations, kill-safety of ingest, timestamps/units/manifests, scale, PostgreSQL."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from datetime import datetime, timedelta
from pathlib import Path

import numpy as np
import pytest

from vibrolab.history.files import parse_timestamp, timestamp_from_name

ROOT = Path(__file__).resolve().parents[2]
MACHINE = ROOT / "examples" / "machine_cwru_history.toml"


@pytest.mark.parametrize("name, expected", [
    ("2026-01-05T08-00-00.csv", datetime(2026, 1, 5, 8, 0, 0)),
    ("2026-01-05 08:00:00.csv", datetime(2026, 1, 5, 8, 0, 0)),
    ("pump_20260105_0800.mat", datetime(2026, 1, 5, 8, 0)),
    ("2003.10.22.12.06.24", datetime(2003, 10, 22, 12, 6, 24)),  # IMS snapshot names
    ("DE_2026-02-30T08-00-00.csv", None),  # not a date
    ("record_17.csv", None),
])
def test_timestamp_from_name(name, expected):
    assert timestamp_from_name(name) == expected


def test_parse_timestamp_with_zone_is_utc():
    assert parse_timestamp("2026-01-05T09:00:00+01:00", "x") == datetime(2026, 1, 5, 8, 0)
    with pytest.raises(ValueError, match="x: timestamp 'soon'"):
        parse_timestamp("soon", "x")


def _synthetic_csvs(folder: Path, n: int, *, units_in_header=True, start=datetime(2026, 1, 5, 8)):
    """n one-channel CSV recordings (1 s at 12 kHz: 30 Hz shaft line + noise), names carry the time."""
    rng = np.random.default_rng(3)
    folder.mkdir(parents=True, exist_ok=True)
    t = np.arange(12000) / 12000.0
    for k in range(n):
        x = 0.05 * np.sin(2 * np.pi * 29.95 * t) + 0.02 * rng.standard_normal(t.size)
        ts = start + timedelta(days=k)
        np.savetxt(folder / f"DE_{ts:%Y-%m-%dT%H-%M-%S}.csv", x, fmt="%.5g", header="DE[g]" if units_in_header else "DE", comments="")


def test_migration_from_version_1(tmp_path):
    from sqlalchemy import create_engine

    from vibrolab.history import schema as S
    from vibrolab.history.store import HistoryError, Store

    url = f"sqlite:///{tmp_path / 'old.db'}"
    eng = create_engine(url)
    assert S.migrate(eng, target=1) == (0, 1)
    eng.dispose()
    with pytest.raises(HistoryError, match="schema version 1, this vibrolab needs 3"):
        Store(url)
    st = Store(url, create=True)
    assert st.migrated == (1, 3) and st.version == 3
    with pytest.raises(HistoryError, match="no such database"):
        Store(f"sqlite:///{tmp_path / 'none.db'}")


def test_units_never_assumed(tmp_path, run_cli):
    import vibrolab

    _synthetic_csvs(tmp_path / "rec", 1, units_in_header=False)
    db = f"sqlite:///{tmp_path / 'u.db'}"
    h = vibrolab.History(db, create=True)
    mf = tmp_path / "m.toml"
    mf.write_text(MACHINE.read_text().replace('units = "g"\n', ""))  # the point no longer says its units
    h.add_machine(mf)
    code, out, err = run_cli("monitor", "ingest", tmp_path / "rec", "-m", "CWRU rig", "-p", "DE", "--db", db, "--fs", "12 kHz")
    assert code == 2 and "units unknown" in err and err.count("\n") == 1
    code, out, err = run_cli("monitor", "ingest", tmp_path / "rec", "-m", "CWRU rig", "-p", "DE", "--db", db, "--fs", "12 kHz", "--units", "g")
    assert code == 0 and "1 added" in out
    assert h.measurements()["units"].tolist() == ["g"]


def test_manifest_and_watch(tmp_path, run_cli):
    import vibrolab

    rec = tmp_path / "rec"
    _synthetic_csvs(rec, 3)
    names = sorted(p.name for p in rec.glob("*.csv"))
    (rec / "bad.csv").write_text("DE[g]\nnot a number\n")
    (rec / "manifest.csv").write_text("file,timestamp,fs_hz,speed_rpm,units\n" + "".join(
        f"{n},2025-12-{10 + i}T06:30:00,12000,1797,m/s^2\n" for i, n in enumerate(names + ["bad.csv"])))
    db = f"sqlite:///{tmp_path / 'w.db'}"
    h = vibrolab.History(db, create=True)
    h.add_machine(MACHINE)
    code, out, err = run_cli("monitor", "ingest", rec, "-m", "CWRU rig", "-p", "DE", "--db", db, "--watch", "-j", "2",
                             "--watch-interval", "0.05", "--watch-count", "2")
    assert code == 0, err
    assert out.count("3 added") == 1 and out.count("0 added, 3 already stored") == 1
    assert err.count("error:") == 1 and "bad.csv" in err  # reported once, not at every poll
    df = h.measurements()
    assert df["timestamp"].min() == datetime(2025, 12, 10, 6, 30) and set(df["units"]) == {"m/s^2"}
    assert set(df["units"]) == {"m/s^2"}
    assert df["speed_hz"].between(29.9 * 0.98, 29.95 * 1.02).all()


def test_killed_ingest_loses_nothing(tmp_path):
    """Kill an ingest (SIGKILL) midway: every committed measurement is complete; a re-run completes the rest."""
    import vibrolab

    rec = tmp_path / "rec"
    _synthetic_csvs(rec, 16)
    db = f"sqlite:///{tmp_path / 'k.db'}"
    h = vibrolab.History(db, create=True)
    h.add_machine(MACHINE)
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"), OPENBLAS_NUM_THREADS="1")
    cmd = [sys.executable, "-c", "import sys; from vibrolab.cli.main import main; sys.exit(main())",
           "monitor", "ingest", str(rec), "-m", "CWRU rig", "-p", "DE", "--db", db, "--fs", "12 kHz"]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.time() + 40
    while time.time() < deadline and h.store.count() < 3:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    n_killed = h.store.count()
    assert 3 <= n_killed < 16, n_killed
    df = h.measurements()
    assert df["velocity_rms_mm_s"].notna().all() and df["kurtosis"].notna().all()  # no half-written measurement
    rep = h.ingest(rec, machine="CWRU rig", point="DE", fs_hz=12000.0)
    assert len(rep.skipped) == n_killed and len(rep.added) == 16 - n_killed and rep.errors == []
    assert h.store.count() == 16 and h.measurements()["source_path"].is_unique


def _bulk_features(store, n_points=20, per_point=500, seed=0):
    """10,000 synthetic measurements (features only) inserted in bulk: one transaction per point."""
    from vibrolab.history import schema as S

    rng = np.random.default_rng(seed)
    t0 = datetime(2024, 1, 1)
    for p in range(n_points):
        pid = store.ensure_point("CWRU rig", f"P{p:02d}")
        with store.engine.begin() as conn:
            rows = [{"point_id": pid, "timestamp": t0 + timedelta(hours=6 * k), "sha256": f"{p:02d}{k:062d}", "fs_hz": 12000.0,
                     "speed_hz": 29.95, "zone": "A", "verdict": "no_fault", "ingested_at": t0} for k in range(per_point)]
            conn.execute(S.measurements.insert(), rows)
            ids = [r[0] for r in conn.execute(S.measurements.select().with_only_columns(S.measurements.c.id)
                                              .where(S.measurements.c.point_id == pid).order_by(S.measurements.c.id))]
            growth = np.where(np.arange(per_point) > 400, np.exp(0.02 * (np.arange(per_point) - 400)) - 1, 0.0) if p % 4 == 0 else 0
            feats = []
            for name, base in (("velocity_rms_mm_s", 0.5), ("kurtosis", 3.0), ("envelope_energy", 1.0), ("env_de_bpfo", 0.02)):
                v = base * (1 + growth) * np.exp(0.05 * rng.standard_normal(per_point))
                feats += [{"measurement_id": i, "name": name, "value": float(x)} for i, x in zip(ids, v)]
            conn.execute(S.features.insert(), feats)


def _scale_check(url, run_cli, capsys):
    import vibrolab
    from vibrolab.history.analysis import refresh_point

    h = vibrolab.History(url, create=True)
    h.add_machine(MACHINE)
    _bulk_features(h.store)
    for p in h.store.points():
        refresh_point(h.store, p["id"])
    assert h.store.count() == 10_000
    t = time.perf_counter()
    rows = h.status()
    dt = time.perf_counter() - t
    t = time.perf_counter()
    code, out, err = run_cli("monitor", "status", "--db", url)
    dt_cli = time.perf_counter() - t
    assert code == 0, err
    msg = (f"\n[scale] {url.split('://')[0]}: status of 10,000 measurements / {len(rows)} points in {dt * 1e3:.0f} ms "
           f"(CLI in-process {dt_cli * 1e3:.0f} ms)")
    with capsys.disabled():
        print(msg)
    assert len(rows) == 21 and dt < 1.0 and dt_cli < 1.0
    worst = rows[0]
    assert worst["point"] in {f"P{p:02d}" for p in range(0, 20, 4)} and worst["active_alerts"] > 0
    return h


def test_scale_sqlite(tmp_path, run_cli, capsys):
    _scale_check(f"sqlite:///{tmp_path / 'big.db'}", run_cli, capsys)


def test_scale_and_schema_on_postgresql(pg_url, run_cli, capsys):
    h = _scale_check(pg_url, run_cli, capsys)
    assert h.store.version == 3
    # the same ingest path works on PostgreSQL: a real recording, idempotent
    rec = Path(os.environ.get("TMPDIR", "/tmp")) / f"vibrolab_pg_{os.getpid()}"
    _synthetic_csvs(rec, 2)
    rep = h.ingest(rec, machine="CWRU rig", point="DE", fs_hz=12000.0)
    rep2 = h.ingest(rec, machine="CWRU rig", point="DE", fs_hz=12000.0)
    assert len(rep.added) == 2 and len(rep2.skipped) == 2 and h.store.count() == 10_002


def _insert(store, point, rows):
    """(timestamp, speed_hz, {feature: value}) rows as measurements of ``point``, bulk."""
    from vibrolab.history import schema as S

    pid = store.ensure_point("CWRU rig", point)
    with store.engine.begin() as conn:
        for k, (ts, speed, feats) in enumerate(rows):
            mid = conn.execute(S.measurements.insert().values(point_id=pid, timestamp=ts, sha256=f"{point}{k:060d}", speed_hz=speed,
                                                              ingested_at=ts)).inserted_primary_key[0]
            conn.execute(S.features.insert(), [{"measurement_id": mid, "name": n, "value": v} for n, v in feats.items()])
    return pid


def test_operating_condition_bins_and_baseline_period(tmp_path):
    """A machine that alternates between two duties (25 and 30 Hz, velocity 2× at 30 Hz) is
    compared with itself at the same duty: no alarm; a rise at 25 Hz alone raises one there."""
    import vibrolab
    from vibrolab.history.analysis import refresh_point

    h = vibrolab.History(f"sqlite:///{tmp_path / 'b.db'}", create=True)
    h.add_machine(MACHINE)
    rng = np.random.default_rng(5)
    t0 = datetime(2026, 1, 1)
    rows = []
    for k in range(60):
        speed = 25.0 if k % 2 == 0 else 30.0
        v = (0.5 if speed == 25.0 else 1.0) * np.exp(0.03 * rng.standard_normal())
        if speed == 25.0 and k >= 44:
            v *= 1.6  # degradation seen at the low duty only
        rows.append((t0 + timedelta(days=k), speed, {"kurtosis": float(v)}))
    pid = _insert(h.store, "duty", rows)
    pa = refresh_point(h.store, pid)
    tr = pa.trends["kurtosis"]
    assert len(set(tr.conditions)) == 2 and tr.conditions[0] != tr.conditions[1]
    for label, speed in ((tr.conditions[0], 25.0), (tr.conditions[1], 30.0)):  # "speed 24.4–25.6 Hz"
        lo, hi = (float(x) for x in label.removeprefix("speed ").removesuffix(" Hz").split("–"))
        assert lo < speed < hi and hi / lo == pytest.approx(1.05, rel=1e-3)  # labels carry 4 digits
    ev = tr.events
    assert ev and all(tr.conditions[e.start_index] == tr.conditions[0] and e.start_index >= 44 for e in ev)
    # without the bins (one 50 % bin holds both duties) the baseline mixes 0.5 and 1.0: its spread
    # hides the 60 % rise at 25 Hz — no alarm at all
    mf = tmp_path / "wide.toml"
    mf.write_text(MACHINE.read_text().replace("n_baseline = 4", "n_baseline = 4\nspeed_bin_percent = 50"))
    h.add_machine(mf)
    tr2 = h.trend("CWRU rig", "duty", ["kurtosis"]).trends["kurtosis"]
    assert len(set(tr2.conditions)) == 1 and tr2.events == ()
    # a chosen baseline period instead of the first N measurements
    mf.write_text(MACHINE.read_text().replace("n_baseline = 4", 'baseline_start = "2026-01-21"\nbaseline_end = "2026-02-10"'))
    h.add_machine(mf)
    tr3 = h.trend("CWRU rig", "duty", ["kurtosis"]).trends["kurtosis"]
    assert np.isnan(tr3.alert[:20]).all() and np.isfinite(tr3.alert[-1])
    assert tr3.summary().startswith("kurtosis: 60 measurements")


def test_dask_scheduler_ingest(tmp_path):
    """A backlog through a Dask client (in-process here; a tcp:// address works the same)."""
    distributed = pytest.importorskip("distributed")
    import vibrolab

    rec = tmp_path / "rec"
    _synthetic_csvs(rec, 3)
    h = vibrolab.History(f"sqlite:///{tmp_path / 'd.db'}", create=True)
    h.add_machine(MACHINE)
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=1, dashboard_address=None) as client:
        rep = h.ingest(rec, machine="CWRU rig", point="DE", fs_hz=12000.0, scheduler=client, copy=True)
    assert len(rep.added) == 3 and rep.errors == []
    from sqlalchemy import select

    from vibrolab.history import schema as S

    with h.store.engine.connect() as conn:  # --copy: the raw bytes are kept, byte for byte
        blobs = conn.execute(select(S.raw_files.c.name, S.raw_files.c.content)).all()
    assert sorted((n, c) for n, c in blobs) == sorted((p.name, p.read_bytes()) for p in rec.glob("*.csv"))


def test_dashboard_escapes_hostile_names(tmp_path):
    import vibrolab
    from vibrolab.history.analysis import refresh_point
    from vibrolab.report.dashboard import build_dashboard

    evil = '<script>alert("x")</script>'
    h = vibrolab.History(f"sqlite:///{tmp_path / 'e.db'}", create=True)
    h.add_machine(MACHINE)
    t0 = datetime(2026, 1, 1)
    pid = _insert(h.store, evil, [(t0 + timedelta(days=k), 30.0, {"kurtosis": 3.0 + (k > 10) * 3}) for k in range(14)])
    refresh_point(h.store, pid)
    html_text = build_dashboard(h).to_html()
    assert evil not in html_text and "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt;" in html_text


def test_ingest_says_when_it_creates_a_point(tmp_path, run_cli):
    """A point name the machine does not have (a typo: 'de' for 'DE') is created, and said so."""
    import json

    import vibrolab

    _synthetic_csvs(tmp_path / "rec", 1)
    db = f"sqlite:///{tmp_path / 'p.db'}"
    h = vibrolab.History(db, create=True)
    h.add_machine(MACHINE)
    code, out, err = run_cli("monitor", "ingest", tmp_path / "rec", "-m", "CWRU rig", "-p", "DE", "--db", db, "--fs", "12 kHz")
    assert code == 0 and "1 added" in out and "new point" not in out, out + err
    code, out, err = run_cli("monitor", "ingest", tmp_path / "rec", "-m", "CWRU rig", "-p", "de", "--db", db,
                             "--fs", "12 kHz", "--json")
    assert code == 0, err
    assert json.loads(out)["new_points"] == ["de"]
    code, out, err = run_cli("monitor", "ingest", tmp_path / "rec", "-m", "CWRU rig", "-p", "de", "--db", db, "--fs", "12 kHz")
    assert code == 0 and "new point" not in out  # created once; now it is one of the machine's points
    rep = h.ingest(tmp_path / "rec", machine="CWRU rig", point="FE", fs_hz=12000.0)
    assert rep.new_points == ["FE"] and "the machine's points before: DE, de" in rep.summary()


def test_a_new_point_whose_files_all_fail_is_not_created(tmp_path):
    import vibrolab

    rec = tmp_path / "rec"
    rec.mkdir()
    (rec / "2026-01-05T08-00-00.csv").write_text("DE[g]\nnot a number\n")
    h = vibrolab.History(f"sqlite:///{tmp_path / 'e.db'}", create=True)
    h.add_machine(MACHINE)
    rep = h.ingest(rec, machine="CWRU rig", point="typo", fs_hz=12000.0)
    assert rep.errors and not rep.added and rep.new_points == []
    assert "typo" not in [p["name"] for p in h.store.points()]
