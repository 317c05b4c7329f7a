"""The history store's tables (SQLAlchemy Core) and its versioned migrations.

One schema for SQLite and PostgreSQL.  Migrations are an explicit numbered list (a
``schema_version`` table holds the version reached); each step runs in one transaction, so a
store is always at a whole version.  *Why not Alembic:* three small steps of Core DDL run the
same on both back ends; Alembic would add an ini file, an ``env.py`` and a script folder that
must be found at run time for the same effect (see docs/conventions.md).

Tables
------
machines      one per machine description (its TOML text is kept, so it can be re-read)
points        measurement points of a machine: location, direction, sensor, units, channel,
              envelope band
measurements  one per recording: timestamp, source path + sha256, fs, speed, load, units,
              ISO zone, diagnosis verdict, top finding and the diagnosis JSON
features      (measurement, name) → value: every condition indicator of a measurement
alarms        alarm events (start/end measurement and time, level, value, threshold, ack note)
point_state   per point: the last analysis (active alarms, onset, forecast) for fast status
raw_files     the raw file's bytes, only when ingest is asked to copy them (v3)
"""

from __future__ import annotations

from sqlalchemy import (
    Column, DateTime, Float, ForeignKey, Index, Integer, LargeBinary, MetaData, String, Table, Text,
    UniqueConstraint, inspect, select,
)

metadata = MetaData()


def _id() -> Column:
    """The surrogate key of a table: ``id``, an integer the database counts up."""
    return Column("id", Integer, primary_key=True, autoincrement=True)


def _owner(name: str, table: str, **options) -> Column:
    """A reference to ``table.id`` whose row is deleted with the row it names (ON DELETE CASCADE)."""
    return Column(name, Integer, ForeignKey(f"{table}.id", ondelete="CASCADE"), **options)

schema_version = Table(
    "schema_version", metadata,
    Column("version", Integer, primary_key=True),
    Column("applied_at", DateTime, nullable=False),
)

machines = Table(
    "machines", metadata,
    _id(),
    Column("name", String(200), nullable=False, unique=True),
    Column("description", Text, nullable=False),  # the machine TOML
    Column("source_path", Text),
    Column("sha256", String(64)),
    Column("severity_class", String(80)),
    Column("created_at", DateTime, nullable=False),
)

points = Table(
    "points", metadata,
    _id(),
    _owner("machine_id", "machines", nullable=False),
    Column("name", String(200), nullable=False),
    Column("location", String(200)),
    Column("direction", String(40)),
    Column("sensor", String(200)),
    Column("units", String(40)),
    Column("channel", String(80)),
    Column("envelope_band", String(40)),  # "low:high" Hz: a fixed band keeps envelope indicators comparable
    UniqueConstraint("machine_id", "name", name="uq_point_name"),
)

measurements = Table(
    "measurements", metadata,
    _id(),
    _owner("point_id", "points", nullable=False),
    Column("timestamp", DateTime, nullable=False),
    Column("timestamp_source", String(80)),
    Column("source_path", Text),
    Column("sha256", String(64), nullable=False),
    Column("fs_hz", Float),
    Column("speed_hz", Float),
    Column("load", Float),
    Column("units", String(40)),
    Column("units_source", String(80)),
    Column("zone", String(2)),
    Column("verdict", String(20)),
    Column("top_fault", String(60)),
    Column("top_component", String(200)),
    Column("top_confidence", Float),
    Column("diagnosis", Text),  # JSON of the diagnosis (findings, candidates, severity, notes)
    Column("ingested_at", DateTime, nullable=False),
    UniqueConstraint("point_id", "sha256", name="uq_measurement_file"),
    Index("ix_measurement_point_time", "point_id", "timestamp"),
)

features = Table(
    "features", metadata,
    _owner("measurement_id", "measurements", primary_key=True),
    Column("name", String(80), primary_key=True),
    Column("value", Float),
)

point_state = Table(
    "point_state", metadata,
    _owner("point_id", "points", primary_key=True),
    Column("analysed_at", DateTime, nullable=False),
    Column("n_measurements", Integer),
    Column("active_alerts", Integer),
    Column("active_dangers", Integer),
    Column("onset_time", DateTime),
    Column("forecast", Text),  # JSON: the soonest crossing forecast, or the reason there is none
)

alarms = Table(
    "alarms", metadata,
    _id(),
    _owner("point_id", "points", nullable=False),
    Column("feature", String(80), nullable=False),
    Column("level", String(10), nullable=False),
    Column("condition", String(80)),
    _owner("start_measurement_id", "measurements", nullable=False),
    Column("start_time", DateTime, nullable=False),
    Column("end_measurement_id", Integer),
    Column("end_time", DateTime),
    Column("value", Float),
    Column("threshold", Float),
    Column("peak_value", Float),
    Column("level_source", Text),
    Column("acknowledged_at", DateTime),
    Column("ack_note", Text),
    UniqueConstraint("point_id", "feature", "level", "start_measurement_id", name="uq_alarm_event"),
    Index("ix_alarm_point", "point_id"),
)

raw_files = Table(
    "raw_files", metadata,
    Column("sha256", String(64), primary_key=True),
    Column("name", Text),
    Column("content", LargeBinary, nullable=False),
)

# version -> tables created by that step (in order); a later step may also alter earlier ones
MIGRATIONS: list[tuple[int, str, tuple[Table, ...]]] = [
    (1, "machines, points, measurements, features", (machines, points, measurements, features)),
    (2, "alarm events and per-point analysis state", (alarms, point_state)),
    (3, "optional copies of raw files", (raw_files,)),
]
SCHEMA_VERSION = MIGRATIONS[-1][0]


def current_version(conn) -> int:
    """Version of the store behind ``conn`` (0 for an empty database)."""
    if not inspect(conn).has_table("schema_version"):
        return 0
    v = conn.execute(select(schema_version.c.version).order_by(schema_version.c.version.desc()).limit(1)).scalar()
    return int(v or 0)


def migrate(engine, target: int | None = None) -> tuple[int, int]:
    """Bring the store up to ``target`` (default: the latest); returns (from, to) versions."""
    from datetime import datetime, timezone

    target = SCHEMA_VERSION if target is None else target
    with engine.begin() as conn:
        start = current_version(conn)
        if start == 0:
            schema_version.create(conn, checkfirst=True)
    v = start
    for version, _what, tables in MIGRATIONS:
        if version <= v or version > target:
            continue
        with engine.begin() as conn:  # one transaction per step
            for t in tables:
                t.create(conn, checkfirst=True)
            conn.execute(schema_version.insert().values(version=version, applied_at=datetime.now(timezone.utc).replace(tzinfo=None)))
        v = version
    return start, v


def sqlite_pragmas(dbapi_conn, _record) -> None:
    """SQLite: enforce foreign keys, WAL journal (readers never block the ingest writer)."""
    cur = dbapi_conn.cursor()
    cur.execute("PRAGMA foreign_keys=ON")
    cur.execute("PRAGMA journal_mode=WAL")
    cur.execute("PRAGMA synchronous=NORMAL")
    cur.close()


__all__ = ["metadata", "machines", "points", "measurements", "features", "alarms", "point_state", "raw_files",
           "MIGRATIONS", "SCHEMA_VERSION", "current_version", "migrate"]
