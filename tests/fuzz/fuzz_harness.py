"""The fuzz campaign's machinery: commands from the Click group, bad values, one checked run.

Nothing here names a command's options: they are read from ``vibrolab.cli.main.cli`` (every
entry of ``COMMANDS``, sub-commands of groups included), so a new command or flag is fuzzed
without editing the suite.  ``BASES`` only gives a *valid* invocation per command so that a bad
value of one option is tested with the others sound (a command without a base is fuzzed from
an empty line, which still checks the exit status and the one-line error).
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import os
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

import click

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "examples"

# A valid invocation per command ("{w}" is the work folder with the generated files).
BASES: dict[str, list[str]] = {
    "sdof": ["--mass", "10 kg", "--stiffness", "4000 N/m", "--damping-ratio", "0.1", "--json"],
    "stiffness": ["rod", "--E", "200 GPa", "--A", "1 cm^2", "--L", "1 m", "--json"],
    "damping": [str(EX / "free_decay.csv"), "--json"],
    "models list": [],
    "models show": ["sdof"],
    "models export": ["sdof"],
    "modes": ["quarter-car-2dof", "--json"],
    "frf": ["quarter-car-2dof", "--input", "road", "--output", "body", "--points", "50", "--json"],
    "simulate": ["sdof", "--duration", "1 s", "--json"],
    "spectrum": ["{w}/rec.csv", "--json"],
    "features": ["{w}/rec.csv", "--json"],
    "frf-estimate": ["{w}/hit.csv", "--json"],
    "identify": ["{w}/decay.csv", "--decay", "--json"],
    "beam": ["--bc", "clamped-free", "--length", "1 m", "--E", "210 GPa", "--section", "rect:b=20mm,h=5mm",
             "--rho", "7850 kg/m^3", "--modes", "3", "--json"],
    "faults": [str(EX / "machine_cwru.toml"), "--json"],
    "diagnose": ["{w}/rec.csv", "--speed", "29.95 Hz", "--bearing", "6205", "--json"],
    "ride": ["quarter-car-2dof", "--road", "iso8608:C", "--speed", "20 m/s", "--duration", "2 s", "--json"],
    "ride-sweep": ["quarter-car-2dof", "--vary", "suspension.stiffness=10kN/m:40kN/m:2", "--speed", "20 m/s", "--json"],
    "eom": ["sdof"],
    "report": ["sdof", "-o", "{w}/out/report.html"],
    "batch": ["{w}/batch.toml", "-o", "{w}/out/res.csv", "-j", "1", "-q"],
    "harvester": ["--mass", "12 g", "--stiffness", "500 N/m", "--coupling", "1.5e-3 N/V", "--capacitance", "40 nF",
                  "--damping-ratio", "0.02", "--json"],
    "conveyor": ["--mass", "200 kg", "--ratio", "1.2", "--unbalance", "0.05 kg*m", "--speed", "960 rpm", "--json"],
    "shaking-table": ["--synthetic", "pga=3m/s^2,duration=5s,seed=1", "--periods", "0:2:21", "--json"],
    "rod": ["--length", "2 m", "--E", "200 GPa", "--rho", "7850 kg/m^3", "--A", "1 cm^2", "--modes", "3", "--json"],
    "string": ["--length", "0.65 m", "--tension", "70 N", "--mass-per-length", "0.4 g/m", "--modes", "3", "--json"],
    "shaft": ["--length", "1.2 m", "--G", "80 GPa", "--rho", "7850 kg/m^3", "--section", "circle:D=20mm", "--modes", "3",
              "--json"],
    "runup": ["{w}/runup.csv", "--channel", "probe_x", "--tach", "tach", "--json"],
    # the history store: a SQLite file in the work folder, made by make_store (--db is an output)
    "monitor init": ["--db", "{w}/hist.db"],
    "monitor add-machine": [str(EX / "machine_cwru_history.toml"), "--db", "{w}/hist.db"],
    "monitor ingest": ["{w}/2026-01-05T08-00-00.csv", "-m", "CWRU rig", "-p", "DE", "--units", "g", "--speed", "1797 rpm", "-j", "1",
                       "--watch-count", "1", "--watch-interval", "0.01", "--db", "{w}/hist.db"],
    "monitor status": ["--json", "--db", "{w}/hist.db"],
    "monitor trend": ["CWRU rig", "DE", "--json", "--db", "{w}/hist.db"],
    "monitor alarms": ["--json", "--db", "{w}/hist.db"],
    "monitor export": ["--format", "csv", "-o", "{w}/out/history.csv", "--db", "{w}/hist.db"],
    "monitor dashboard": ["-o", "{w}/out/fleet.html", "--db", "{w}/hist.db"],
    "monitor refresh": ["--db", "{w}/hist.db"],
    # sub-commands of a group with its own argument: the group's tokens come from GROUP_BASES
    "rotor campbell": ["--points", "11", "--modes", "2", "--json"],
    "rotor critical-speeds": ["--speed", "0:6000 rpm", "--json"],
    "rotor map": ["--points", "5", "--modes", "2", "--json"],
    "rotor modes": ["--speed", "3600 rpm", "--modes", "4", "--json"],
    "rotor stability": ["--speed", "3600 rpm", "--json"],
    "rotor unbalance": ["--unbalance", "100 g*mm@node4", "--probe", "node4", "--speed", "0:4000 rpm", "--points", "50",
                        "--json"],
}

#: A valid value of a group's own arguments (``vibrolab rotor ROTOR campbell``).
GROUP_BASES: dict[str, list[str]] = {"rotor": ["jeffcott"]}

#: Options and arguments that name files the command writes.
OUTPUT_NAMES = re.compile(r"^(plot|plot_path|plot_file|out|output|output_path|report|report_file|db)$")


def make_files(w: Path) -> None:
    """The work folder's inputs: good records and every bad kind of file."""
    import numpy as np

    w.mkdir(parents=True, exist_ok=True)
    (w / "out").mkdir(exist_ok=True)
    t = np.arange(4096) / 4096.0
    np.savetxt(w / "rec.csv", np.c_[t, np.sin(2 * np.pi * 30 * t) + 0.1 * np.sin(2 * np.pi * 170 * t)],
               delimiter=",", header="time,accel", comments="", fmt="%.8g")
    y = np.exp(-0.3 * 2 * np.pi * 5 * t * 0.2) * np.cos(2 * np.pi * 5 * t)
    np.savetxt(w / "decay.csv", np.c_[t, y], delimiter=",", header="time,x", comments="", fmt="%.8g")
    rng = np.random.default_rng(1)
    f = np.zeros_like(t)
    f[:8] = np.hanning(8)
    resp = np.convolve(f, np.exp(-t * 20) * np.sin(2 * np.pi * 40 * t))[: t.size] + 1e-4 * rng.standard_normal(t.size)
    np.savetxt(w / "hit.csv", np.c_[t, f, resp], delimiter=",", header="time,force,response", comments="", fmt="%.8g")
    (w / "batch.toml").write_text(
        'schema_version = 1\nanalysis = "sdof"\n[options]\nmass = "120 kg"\nfrequency = "1480 rpm"\n'
        'damping_ratio = 0.1\n[vary.stiffness]\nstart = "50 kN/m"\nstop = "2 MN/m"\nnum = 5\n')
    # hostile files
    (w / "empty.csv").write_text("")
    (w / "binary.bin").write_bytes(rng.bytes(4096))
    (w / "nul.csv").write_bytes(b"time,x\n0,\x00\x00\n")
    (w / "deep.toml").write_text("a = " + "[" * 3000 + "]" * 3000 + "\n")
    (w / "garbage.toml").write_text("[[[ not toml\n")
    (w / "text.csv").write_text("time,x\nhello,world\n1,2\n")
    (w / "nan.csv").write_text("time,x\n0,1\n0.1,nan\n0.2,3\n0.3,inf\n")
    (w / "onerow.csv").write_text("time,x\n0,1\n")
    (w / "dup_time.csv").write_text("time,x\n0,1\n0,2\n0,3\n0,4\n")
    (w / "foreign.png").write_bytes(b"a user's own file")
    (w / "adir").mkdir(exist_ok=True)
    _runup_record(w / "runup.csv")
    tm = np.arange(12000) / 12000.0  # 1 s at 12 kHz (the CWRU machine's envelope band reaches 4.5 kHz)
    np.savetxt(w / "2026-01-05T08-00-00.csv", np.c_[tm, np.sin(2 * np.pi * 30 * tm)], delimiter=",",
               header="time,DE", comments="", fmt="%.8g")
    make_store(w)


def make_store(w: Path) -> None:
    """The history store the ``monitor`` cases start from: one machine, one measurement."""
    import contextlib
    import io

    from vibrolab.cli.main import main

    for argv in (["monitor", "init"], ["monitor", "add-machine", str(EX / "machine_cwru_history.toml")],
                 ["monitor", "ingest", str(w / "2026-01-05T08-00-00.csv"), "-m", "CWRU rig", "-p", "DE", "--units", "g", "--speed",
                  "1797 rpm", "-j", "1"]):
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()) as err:
            rc = main(argv + ["--db", str(w / "hist.db")])
        assert rc == 0, (argv, err.getvalue())


def _runup_record(path: Path) -> None:
    """A run-up through a 25 Hz critical speed: a once-per-revolution tach pulse and the 1× response
    of a single-dof rotor, |H| = r² / √((1 − r²)² + (2ζr)²) (Rao, eq. 10.7, unbalance excitation)."""
    import numpy as np

    fs, duration = 2000.0, 6.0
    t = np.arange(int(fs * duration)) / fs
    speed_hz = 10.0 + 6.0 * t  # 10 → 46 Hz
    phase = 2 * np.pi * np.cumsum(speed_hz) / fs
    r = speed_hz / 25.0
    amp = r**2 / np.sqrt((1 - r**2) ** 2 + (2 * 0.05 * r) ** 2)
    lag = np.arctan2(2 * 0.05 * r, 1 - r**2)
    tach = (np.mod(phase, 2 * np.pi) < 2 * np.pi * speed_hz / fs * 3).astype(float) * 5.0
    np.savetxt(path, np.c_[t, amp * np.cos(phase - lag), tach], delimiter=",", header="time,probe_x,tach",
               comments="", fmt="%.8g")


def bad_files(w: Path) -> list[str]:
    return [str(w / n) for n in ("empty.csv", "binary.bin", "nul.csv", "deep.toml", "garbage.toml", "text.csv",
                                 "nan.csv", "onerow.csv", "dup_time.csv", "adir", "missing.csv")]


def bad_outputs(w: Path) -> list[str]:
    return [str(w / "foreign.png"), str(w / "rec.csv"), str(w / "out" / "x.txt"), str(w / "adir"),
            str(w / "nowhere" / "x.png"), str(w / "out" / "x"), "/dev/null", str(w / "batch.toml")]


# ------------------------------------------------------------------------------ commands
@dataclass
class Param:
    name: str  # the Python name
    flag: str | None  # "--mass" (None for an argument)
    kind: str  # quantity:<dimension> | float | int | choice | path | flag | text | output
    choices: tuple = ()
    multiple: bool = False
    opts: tuple = ()  # every spelling of an option ("-o", "--out"); () for an argument
    metavar: str = ""  # an argument's name in messages ("MODEL")
    group: bool = False  # an argument of the enclosing group ("vibrolab rotor ROTOR campbell")


@dataclass
class Command:
    path: str  # "modes", "models show"
    params: list[Param] = field(default_factory=list)
    group: str | None = None  # the enclosing group whose own arguments come before the sub-command

    def line(self, pos: list[str], opts: list, group_pos: list[str] | None = None) -> list[str]:
        """The argument vector: group path, the group's own arguments, sub-command, positionals, options."""
        words = self.path.split()
        if self.group is not None:
            g = len(self.group.split())
            gpos = GROUP_BASES.get(self.group, []) if group_pos is None else group_pos
            words = words[:g] + list(gpos) + words[g:]
        argv = words + list(pos)
        for f, v in opts:
            argv += [f] if v is None else [f, v]
        return argv


def _kind(p: click.Parameter) -> tuple[str, tuple]:
    t = p.type
    if OUTPUT_NAMES.match(p.name or ""):
        return "output", ()
    if isinstance(p, click.Option) and p.is_flag:
        return "flag", ()
    if hasattr(t, "dimension"):
        return f"quantity:{t.dimension}", ()
    if isinstance(t, click.Choice):
        return "choice", tuple(t.choices)
    if isinstance(t, (click.types.FloatParamType, click.FloatRange)):
        return "float", ()
    if isinstance(t, (click.types.IntParamType, click.IntRange)):
        return "int", ()
    if isinstance(t, click.Path):
        return "path", ()
    return "text", ()


#: Commands left out of the in-process campaign, each with the reason and where its bad input is
#: tested instead.  Keep this short: a new command is fuzzed unless it is listed here.
NOT_FUZZED = {
    "app": "serves until Ctrl-C; its request handlers are fuzzed in-process instead (test_fuzz_app.py)",
}


def commands() -> list[Command]:
    """Every command reachable from the ``vibrolab`` group (sub-commands of groups too)."""
    from vibrolab.cli.main import cli

    out = []
    ctx = click.Context(cli)

    def visit(group, prefix, inherited=(), owner=None):
        for name in group.list_commands(ctx):
            cmd = group.get_command(ctx, name)
            if cmd is None:
                continue
            path = f"{prefix} {name}".strip()
            if path in NOT_FUZZED:
                continue
            if isinstance(cmd, click.Group):
                own = [p for p in _params(cmd, group=True) if p.flag is None]
                visit(cmd, path, own or inherited, path if own else owner)
                continue
            out.append(Command(path, list(inherited) + _params(cmd), owner))

    visit(cli, "")
    return out


def _params(cmd, group=False) -> list[Param]:
    params = []
    for p in cmd.params:
        if p.name in ("help",) or getattr(p, "hidden", False):
            continue
        kind, choices = _kind(p)
        flag = max(p.opts, key=len) if isinstance(p, click.Option) else None
        params.append(Param(p.name, flag, kind, choices,
                            bool(getattr(p, "multiple", False) or (getattr(p, "nargs", 1) == -1)),
                            tuple(p.opts) if isinstance(p, click.Option) else (),
                            "" if isinstance(p, click.Option) else p.human_readable_name, group))
    return params


def names_parameter(line: str, param: Param, value: str | None) -> bool:
    """Does one error line name the parameter a bad value was given to?  (the campaign's rule)

    Accepted: any spelling of its flag (``--rho``, ``-o``), its field name (``density``,
    ``mass_per_length``, ``mass per length``), an argument's name (``MODEL``), or, for a file or
    folder, its name or the name of its folder.  One exception, click's: a value starting with
    ``-`` given where a positional belongs is read as an option, and the line names that token
    (``No such option '-5'``) — the CLI cannot know which positional was meant; and ``--`` given
    as a positional ends the options, so the error is about the tokens after it.
    """
    text = line.lower()

    def word(w: str) -> bool:
        return bool(w) and re.search(r"(?<![\w-])" + re.escape(w.lower()) + r"(?![\w])", text) is not None

    keys = set(param.opts) | {o.lstrip("-") for o in param.opts if o.startswith("--")}
    keys |= {param.name, param.name.replace("_", " "), param.name.replace("_", "-"), param.metavar}
    if any(word(k) for k in keys if k):
        return True
    if value == "--" and param.flag is None:
        return True  # click's end of options: the rest of the line (the base's options) became positionals
    if value:
        m = re.search(r"no such option '(-[^']*)'", text)
        if value.startswith("-") and m and value.lower().startswith(m.group(1)):
            return True
        if param.flag is None and len(value) < 300 and f"{value.lower()}: no such file" in text:
            return True  # the file named as given (``-: No such file or directory``)
        if "/" in value and len(value) < 300:
            p = Path(value)
            return any(word(n) for n in (p.name, p.parent.name) if n and n not in (".", ".."))
    return False


# ------------------------------------------------------------------------------ values
HOSTILE = ["", " ", "nan", "inf", "-inf", "-1", "0", "-0", "1e308", "-1e308", "1e-320", "1e400", "9**9**9",
           "10**400", "1,5", "kg", "Hz", "1" * 400, "1" * 100_000, "\x00", "0x10", "1e", "--", "-", "'", "%s%n",
           "<script>alert(1)</script>", "１２", "2,5 Hz", "1e308 Hz", "1e-320 Hz", "-5 kg", "nan Hz", "1 Hz Hz",
           "3 kg*m/s^2**9", "a=1,a=2", "a=1,,b", ":", "::", "0:0:0", "nan:4:10", "0:4:100000000", "1e9", "-1e9",
           "1000000000", "99999999999999999999", "1 Hz", "5 m/s", "20 kN/m", "10 kg", "1 s", "1e6 s"]

UNITS = ["", " kg", " N/m", " Hz", " rad/s", " rpm", " s", " m", " m/s", " m/s^2", " g_0", " N", " GPa", " furlong",
         " kg/s**9", " 1/s"]


def number_text(x: float, unit: str) -> str:
    return f"{x!r}{unit}"


# ------------------------------------------------------------------------------ one run
@dataclass
class Outcome:
    argv: list[str]
    rc: int
    out: str
    err: str
    cpu_s: float
    problems: list[str]


def _snapshot(w: Path) -> dict:
    snap = {}
    for dirpath, dirnames, filenames in os.walk(w):
        for n in filenames:
            p = Path(dirpath) / n
            try:
                snap[str(p)] = hashlib.sha256(p.read_bytes()).hexdigest()
            except OSError:
                snap[str(p)] = None
    return snap


def run_checked(argv: list[str], w: Path, outputs: tuple[str, ...] = ()) -> Outcome:
    """Run ``vibrolab argv`` in-process from ``w`` and list every rule it broke."""
    from vibrolab.cli.main import main

    before = _snapshot(w)
    out, err = io.StringIO(), io.StringIO()
    old = os.getcwd()
    os.chdir(w)
    t0 = time.process_time()
    watch = _NonFinite().install()
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(list(argv))
    except SystemExit as exc:  # pragma: no cover - main() never exits, it returns
        rc = exc.code if isinstance(exc.code, int) else 1
    finally:
        cpu = time.process_time() - t0
        watch.remove()
        os.chdir(old)
        import matplotlib.pyplot as plt

        plt.close("all")
    after = _snapshot(w)
    o, e = out.getvalue(), err.getvalue()
    problems = []
    if rc not in (0, 2):
        problems.append(f"exit {rc}")
    if cpu > 10:
        problems.append(f"took {cpu:.1f} s CPU")
    lines = [ln for ln in e.splitlines() if ln.strip()]
    errors = [ln for ln in lines if ln.startswith(("error:", "internal error:"))]
    if rc == 2:
        if len(errors) != 1 or errors[0] != lines[-1]:
            problems.append("not one error line")
        elif len(errors[0]) > 400:
            problems.append("error line over 400 characters")
    if rc == 0:
        if errors:
            problems.append("error printed with exit 0")
        problems += [f"silent null {k} (non-finite)" for k in watch.found[:3]]
    # files: only the named outputs may change, nothing may appear elsewhere
    allowed = {str(Path(w, p).resolve()) if not os.path.isabs(p) else str(Path(p).resolve()) for p in outputs}
    for p, h in after.items():
        if before.get(p) != h and str(Path(p).resolve()) not in allowed and not _scratch(p, allowed):
            problems.append(f"touched {os.path.relpath(p, w)}")
    for p in before:
        if p not in after and not _scratch(p, allowed):
            problems.append(f"removed {os.path.relpath(p, w)}")
    return Outcome(list(argv), rc, o, e, cpu, problems)


#: The history store of the ``monitor`` cases: written by design by every monitor command (and
#: checkpointed by SQLite whenever a connection closes), so its changes are not "touched files".
STORE = "hist.db"


def _is_sqlite(p: str) -> bool:
    try:
        with open(p, "rb") as fh:
            return fh.read(16) == b"SQLite format 3\x00"
    except OSError:
        return False


def _scratch(p: str, allowed) -> bool:
    """Batch parts beside an allowed output are the batch's own (removed at the end); so are a
    SQLite store's journal files (``hist.db-wal``, ``-shm``, ``-journal``)."""
    if Path(p).name == STORE or p.endswith(("-wal", "-shm", "-journal")) or _is_sqlite(p):
        return True  # a store a monitor case made (its own output then), checkpointed when its engine closes
    return any(p.startswith(a + ".parts") or p in (a + "-wal", a + "-shm", a + "-journal") for a in allowed)


#: JSON keys documented to be null for a non-finite value (docs/conventions.md, SDOF: "Q of an
#: undamped system is inf in Python, null in JSON").
DOCUMENTED_NONFINITE = re.compile(r"(^|\.)quality_factor$")
#: JSON keys that may be null only with their reason beside them (``monitor trend`` before a
#: baseline: ``"baseline_note": "not enough data: a baseline needs 8 measurements, 1 available"``).
NULL_WITH_REASON = {"baseline_mean": "baseline_note", "baseline_std": "baseline_note"}


class _NonFinite:
    """Wraps the CLI's ``jsonable`` to record every NaN/inf it is about to turn into null."""

    def __init__(self):
        self.found: list[str] = []

    def install(self):
        import sys

        import vibrolab.cli._common as common

        original = getattr(common.jsonable, "_fuzz_original", common.jsonable)

        def jsonable(obj, _orig=original):
            self._scan(obj, "")
            return _orig(obj)

        jsonable._fuzz_original = original
        self._restore = []
        for name, mod in list(sys.modules.items()):
            if name.startswith("vibrolab.cli") and getattr(mod, "jsonable", None) in (original, common.jsonable):
                self._restore.append((mod, getattr(mod, "jsonable")))
                mod.jsonable = jsonable
        return self

    def remove(self):
        for mod, fn in self._restore:
            mod.jsonable = fn

    def _scan(self, obj, key):
        import numpy as np

        if isinstance(obj, dict):
            for k, v in obj.items():
                if v is None and k in NULL_WITH_REASON and not obj.get(NULL_WITH_REASON[k]):
                    self._note(f"{key}.{k}" if key else str(k))  # a null without its reason
                self._scan(v, f"{key}.{k}" if key else str(k))
        elif isinstance(obj, (list, tuple)):
            for v in obj[:1000]:
                self._scan(v, key)
        elif isinstance(obj, np.ndarray) and obj.dtype.kind in "fc":
            if obj.size and not np.all(np.isfinite(obj)):
                self._note(key)
        elif isinstance(obj, (float, np.floating, complex)) and not np.isfinite(obj):
            self._note(key)

    def _note(self, key):
        if not DOCUMENTED_NONFINITE.search(key) and key not in self.found:
            self.found.append(key)
