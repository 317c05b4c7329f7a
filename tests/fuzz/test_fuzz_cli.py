"""Fuzz every ``vibrolab`` command with bad values, files and output names (issue #15 campaign).

For each command read from the Click group, hypothesis (deterministic profile) draws one of its
options or arguments and a hostile value for it, runs the command in-process from a work folder
and asserts the campaign's rules (see ``fuzz_harness.run_checked``): exit 0 or 2, never 1; one
``error:`` line; no silent null or non-finite number where the valid run has a number; ≤ 10 s
CPU; no file touched but the named outputs.  ~1,000 cases in the normal run; ten times more
with ``VIBROLAB_LONG_TESTS=1``.  ``VIBROLAB_FUZZ_REPORT=path.json`` writes the counts.

Failures in other helpers' areas that are not fixed here are listed in ``KNOWN`` with their
owner; they are counted (``VIBROLAB_FUZZ_REPORT``), not failed.
"""

from __future__ import annotations

import json
import os
from collections import defaultdict
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

import fuzz_harness as fh

LONG = os.environ.get("VIBROLAB_LONG_TESTS") == "1"
SLOW = {"report": 4, "eom": 4, "batch": 8, "diagnose": 8, "ride-sweep": 6, "identify": 15, "frf-estimate": 15,
        "ride": 15, "simulate": 20, "monitor ingest": 12, "monitor dashboard": 10}
DEFAULT_EXAMPLES = 26  # × 43 command paths ≈ 950 cases in the normal run
#: ``VIBROLAB_FUZZ_MISSES=path.jsonl``: list error lines that do not name their parameter (not failed).
MISSES = os.environ.get("VIBROLAB_FUZZ_MISSES")
CMDS = fh.commands()

#: (command, parameter, problem prefix) → owner and reason.  Matched failures are counted, not failed.
KNOWN: dict[tuple[str, str, str], str] = {}  # none left: rotor --modes above the count is capped with a note

COUNTS: dict[str, dict] = defaultdict(lambda: {"cases": 0, "exit0": 0, "exit2": 0, "failures": 0, "known": 0,
                                               "cpu_s": 0.0, "named": 0, "problems": defaultdict(int)})


def _examples(path: str) -> int:
    n = SLOW.get(path, DEFAULT_EXAMPLES)
    return n * 10 if LONG else n


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    w = tmp_path_factory.mktemp("fuzz")
    fh.make_files(w)
    os.environ["VIBROLAB_STATE_DIR"] = str(w.parent / (w.name + "-state"))  # outside the watched folder
    return w


@pytest.fixture(scope="module", autouse=True)
def _report():
    yield
    path = os.environ.get("VIBROLAB_FUZZ_REPORT")
    if path:
        Path(path).write_text(json.dumps({k: {**v, "problems": dict(v["problems"])} for k, v in COUNTS.items()},
                                         indent=1, sort_keys=True))


def _split(cmd: fh.Command, base: list[str]):
    """Base tokens → (positionals, [(flag, value or None)])."""
    flags = {p.flag: p for p in cmd.params if p.flag}
    short = {}
    from vibrolab.cli.main import cli
    import click

    ctx = click.Context(cli)
    obj = cli
    for part in cmd.path.split():
        obj = obj.get_command(ctx, part)
    for p in obj.params:
        if isinstance(p, click.Option):
            for o in p.opts:
                short[o] = max(p.opts, key=len)
    pos, opts, i = [], [], 0
    while i < len(base):
        tok = base[i]
        if tok in short:
            f = short[tok]
            if flags[f].kind == "flag":
                opts.append((f, None))
                i += 1
            else:
                opts.append((f, base[i + 1]))
                i += 2
        else:
            pos.append(tok)
            i += 1
    return pos, opts


def _value(draw, param: fh.Param, w: Path):
    hostile = st.sampled_from(fh.HOSTILE)
    numbers = st.builds(fh.number_text,
                        st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                                  st.sampled_from([0.0, -0.0, 5e-324, 1e-300, 1e300, 1.7976931348623157e308]),
                                  st.integers(-10**6, 10**6).map(float)),
                        st.sampled_from(fh.UNITS))
    if param.kind == "output":
        return draw(st.sampled_from(fh.bad_outputs(w)))
    if param.kind == "path":
        return draw(st.one_of(st.sampled_from(fh.bad_files(w)), hostile))
    if param.kind == "choice":
        return draw(st.one_of(hostile, st.sampled_from([c.upper() for c in param.choices] or ["x"])))
    if param.kind == "int":
        return draw(st.one_of(hostile, st.integers(-10**20, 10**20).map(str)))
    return draw(st.one_of(hostile, numbers, st.text(max_size=12), st.sampled_from(fh.bad_files(w))))


def _argv(draw, cmd: fh.Command, w: Path):
    base = [t.format(w=w) for t in fh.BASES.get(cmd.path, [])]
    pos, opts = _split(cmd, base)
    group_pos = [t.format(w=w) for t in fh.GROUP_BASES.get(cmd.group, [])] if cmd.group else None
    param = draw(st.sampled_from(cmd.params)) if cmd.params else None
    value = None
    if param is not None:
        if param.group:  # the enclosing group's argument
            value = _value(draw, param, w)
            group_pos = [value] + group_pos[1:]
        elif param.flag is None:  # an argument: replace the base's positional in its place (or add one)
            value = _value(draw, param, w)
            at = [i for i, p in enumerate(p for p in cmd.params if p.flag is None and not p.group) if p is param][0]
            pos = pos[:at] + [value] + pos[at + 1:] if len(pos) > at else pos + [value]
        elif param.kind == "flag":
            opts = opts + [(param.flag, None)]
        else:
            value = _value(draw, param, w)
            kept = [(f, v) for f, v in opts if f != param.flag or param.multiple]
            opts = kept + [(param.flag, value)]
    argv = cmd.line(pos, opts, group_pos)
    protected = {str(w / n) for n in ("foreign.png", "rec.csv", "batch.toml", "hit.csv", "decay.csv", "runup.csv")}
    outputs = tuple(v for f, v in opts if v and any(p.flag == f and p.kind == "output" for p in cmd.params)
                    and v not in protected)
    return argv, outputs, param, value


_WARM: set = set()


def _base_line(cmd, w):
    return cmd.line(*_split(cmd, [t.format(w=w) for t in fh.BASES.get(cmd.path, [])]),
                    [t.format(w=w) for t in fh.GROUP_BASES.get(cmd.group, [])] if cmd.group else None)


def _base_outputs(cmd, argv):
    """The base line's outputs: values of its output options (``--db`` too) and files under out/."""
    flags = {o for p in cmd.params if p.kind == "output" for o in p.opts}
    return tuple(a for i, a in enumerate(argv) if "/out/" in a or (i and argv[i - 1] in flags))


def _warm(cmd, w):
    """Run the base line once, so the command's modules are imported before the watch is set."""
    if cmd.path not in _WARM:
        argv = _base_line(cmd, w)
        fh.run_checked(argv, w, outputs=_base_outputs(cmd, argv))
        _WARM.add(cmd.path)


@pytest.mark.parametrize("cmd", CMDS, ids=[c.path.replace(" ", "-") for c in CMDS])
def test_base_invocation_is_valid(cmd, work):
    """The valid line each fuzz case starts from works (else the campaign tests nothing)."""
    if cmd.path not in fh.BASES:
        pytest.skip(f"no base invocation for {cmd.path!r}: fuzzed from an empty line")
    argv = _base_line(cmd, work)
    o = fh.run_checked(argv, work, outputs=_base_outputs(cmd, argv))
    assert o.rc == 0 and not o.problems, (o.err[-500:], o.problems)


def _norm(text: str) -> str:
    return "".join(ch for ch in text.lower() if ch.isalnum())


def _error_line(err: str) -> str:
    return err.strip().splitlines()[-1] if err.strip() else ""


def _known(path, pname, problems):
    return [KNOWN[(path, pname, p.split(" ")[0])] for p in problems if (path, pname, p.split(" ")[0]) in KNOWN]


def _fuzz(cmd: fh.Command):
    @settings(max_examples=_examples(cmd.path), derandomize=True, deadline=None, database=None,
              phases=(Phase.explicit, Phase.generate), suppress_health_check=list(HealthCheck))
    @given(data=st.data())
    def case(work, data):
        argv, outputs, param, value = data.draw(st.composite(lambda draw: _argv(draw, cmd, work))(), label="argv")
        pname = param.name if param else "-"
        _warm(cmd, work)
        o = fh.run_checked(argv, work, outputs=outputs)
        if (o.rc == 2 and param is not None and not o.problems and not MISSES
                and not fh.names_parameter(_error_line(o.err), param, value)):
            o.problems.append(f"error line does not name {param.flag or param.metavar or param.name}")
        c = COUNTS[cmd.path]
        c["cases"] += 1
        c["cpu_s"] += o.cpu_s
        if o.rc in (0, 2):
            c[f"exit{o.rc}"] += 1
        if o.rc == 2 and (param is None or fh.names_parameter(_error_line(o.err), param, value)):
            c["named"] += 1
        elif o.rc == 2 and MISSES:  # a list to work from, one JSON line each (then not failed)
            with open(MISSES, "a") as out:
                out.write(json.dumps({"cmd": cmd.path, "param": pname, "argv": [a[:80] for a in argv],
                                      "err": _error_line(o.err)[:300]}) + "\n")
        if not o.problems:
            return
        for p in o.problems:
            c["problems"][f"{pname}: {p}"] += 1
        owners = _known(cmd.path, pname, o.problems)
        if len(owners) == len(o.problems):
            c["known"] += 1
            return
        c["failures"] += 1
        raise AssertionError(f"vibrolab {' '.join(map(repr, argv))[:400]}\n  problems: {o.problems}\n"
                             f"  stderr: {o.err.strip()[-400:]}")

    return case


@pytest.mark.parametrize("cmd", CMDS, ids=[c.path.replace(" ", "-") for c in CMDS])
def test_fuzz_command(cmd, work):
    _fuzz(cmd)(work)
