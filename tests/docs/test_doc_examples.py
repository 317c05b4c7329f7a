"""The examples of the docs run: every ``>>>`` block and every ``$ vibrolab ...`` command of
every ``docs/*.md`` page (commands in a temporary folder; an error shown on purpose has its exit
status checked; see doc_examples for the markers)."""

import pytest

from doc_examples import (ROOT, collect, expected_status, outputs_match, run_console, run_python, skip_reason,
                          work_folder)

PAGES = sorted((ROOT / "docs").glob("*.md"))
EXAMPLES = [ex for path in PAGES for ex in collect(path) if "session" not in ex.markers]
SESSIONS: dict[str, list] = {}
for _ex in (ex for path in PAGES for ex in collect(path) if "session" in ex.markers):
    SESSIONS.setdefault(f"{_ex.path.name}:{_ex.markers['session']}", []).append(_ex)


def test_examples_were_found():
    console_pages = {e.path.name for e in EXAMPLES if e.kind == "console"}
    assert {"course.md", "eom.md", "model_files.md", "modes_frf.md", "rotor.md"} <= console_pages, console_pages
    assert len([e for e in EXAMPLES if e.kind == "console"]) >= 50
    python_pages = {e.path.name for e in EXAMPLES if e.kind == "python"}
    assert {"course.md", "theory.md", "ride.md", "sdof.md", "modes_frf.md", "eom.md", "time_response.md", "app.md",
            "applications.md", "continuous.md", "history.md", "model_files.md", "monitoring.md", "signals.md"
            } <= python_pages, python_pages
    sketches = [(e.id, e.kind) for path in PAGES for e in collect(path)
                if e.kind == "python" and ">>>" not in e.source]
    assert not sketches, sketches
    print(f"\n{len(EXAMPLES)} docs examples: {sum(e.kind == 'console' for e in EXAMPLES)} commands, "
          f"{sum(e.kind == 'python' for e in EXAMPLES)} python sessions on {len(python_pages)} pages")


@pytest.mark.parametrize("example", EXAMPLES, ids=[e.id for e in EXAMPLES])
def test_doc_example(example):
    reason = skip_reason(example)
    if reason:
        pytest.skip(reason)
    if example.kind == "console":
        rc, got = run_console(example.source, example)
        want_rc = expected_status(example)
        assert rc == want_rc, f"{example.id}: `{example.source}` exited {rc}, the page shows {want_rc}:\n{got}"
        assert outputs_match(got, example.expected), (
            f"{example.id}: `{example.source}` printed\n{got}\nthe page says\n{example.expected}\n"
            f"(after a deliberate change: python tests/docs/doc_examples.py --update docs/{example.path.name})")
    else:
        failures = run_python(example)
        assert not failures, f"{example.id}:\n" + "\n".join(failures)


@pytest.mark.parametrize("name", sorted(SESSIONS))
def test_doc_session(name):
    steps = SESSIONS[name]
    reasons = [r for r in map(skip_reason, steps) if r]
    if reasons:
        pytest.skip(reasons[0])
    with work_folder(steps[0]) as work:
        for example in steps:
            rc, got = run_console(example.source, example, work)
            want_rc = expected_status(example)
            assert rc == want_rc, f"{example.id}: `{example.source}` exited {rc}, the page shows {want_rc}:\n{got}"
            assert outputs_match(got, example.expected), (
                f"{example.id}: `{example.source}` printed\n{got}\nthe page says\n{example.expected}")


def test_markers_steer_a_block(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("text\n\n<!-- needs: shared-data -->\n<!-- exit: 2 0 -->\n```console\n"
                    "$ vibrolab models show nothing.toml\nerror: x\n$ vibrolab models list\n```\n\n"
                    "```console\n$ vibrolab models list | head -3\n```\n")
    first, second, third = collect(page)
    assert first.markers == {"needs": "shared-data", "exit": "2 0"} and third.markers == {}
    assert [expected_status(e) for e in (first, second, third)] == [2, 0, 0]
    rc, out = run_console(third.source, third)
    assert rc == 0 and len(out.splitlines()) == 3 and out.startswith("name")
    rc, out = run_console(first.source, first)   # run in a temporary folder: the file is not there
    assert rc == 2 and out.startswith("error: nothing.toml")


def test_shared_data_and_long_markers_skip(monkeypatch, tmp_path):
    import doc_examples

    needs = doc_examples.Example(tmp_path, 1, "python", ">>> 1\n1\n", "", {"needs": "shared-data"})
    long = doc_examples.Example(tmp_path, 1, "console", "vibrolab models list", "", {"long": ""})
    named = doc_examples.Example(tmp_path, 1, "console", "vibrolab spectrum ../shared/data/cwru/97.mat", "")
    monkeypatch.setattr(doc_examples, "SHARED_DATA", tmp_path / "absent")
    monkeypatch.delenv("VIBROLAB_LONG_TESTS", raising=False)
    assert "recordings" in skip_reason(needs) and "recordings" in skip_reason(named)
    assert "VIBROLAB_LONG_TESTS" in skip_reason(long)
    monkeypatch.setattr(doc_examples, "SHARED_DATA", tmp_path)
    monkeypatch.setenv("VIBROLAB_LONG_TESTS", "1")
    assert skip_reason(needs) is None and skip_reason(long) is None and skip_reason(named) is None


@pytest.mark.parametrize("got, want, same", [
    ("a\nb\nc\nd", "a\n...\nd", True),                         # "..." stands for left-out lines
    ("a\nb", "a\n...\nc", False),
    ('{\n  "a": 1,\n  "b": [', '{\n  "a": 1,', True),             # a JSON text cut by `| head`
    ('{\n  "a": 2,\n  "b": [', '{\n  "a": 1,', False),
    ("X = 85.513 mm", "X = 85.513 mm", True),
    ("X = 85.514 mm", "X = 85.513 mm", True),     # within the relative 1e-3
    ("X = 85.713 mm", "X = 85.513 mm", False),    # a changed result
    ("k = 4861.1 N/m", "k = 4861.1 N", False),    # a changed unit
    ("1.0000e-10", "1e-10", True),
    ("0.00046", "0.0005", True),                  # within half a unit of the last digit
    ("0.0007", "0.0005", False),
    ("a  b\n c", "a b c", True),
    ("k 1 N/m\nnote: added\nx 2 m", "k 1 N/m\nx 2 m", True),   # an added row is allowed
    ("x 2 m\nk 1 N/m", "k 1 N/m\nx 2 m", False),                 # rows out of order are not
    ("k 1 N/m\nx 3 m", "k 1 N/m\nx 2 m", False),                 # a changed row is not
    ('{"a_m": 1.0, "b": [1, 2], "new": 0}', '{"a_m": 1.0001, "b": [1, 2]}', True),  # added JSON key
    ('{"a_m": 1.1, "b": [1, 2]}', '{"a_m": 1.0, "b": [1, 2]}', False),
    ('{"b": [1, 2]}', '{"a_m": 1.0, "b": [1, 2]}', False),           # a removed JSON key
])
def test_outputs_match(got, want, same):
    assert outputs_match(got, want) is same
