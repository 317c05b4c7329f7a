"""The examples of the docs run: every ``>>>`` block of every ``docs/*.md`` page, and every
``$ vibrolab ...`` command of docs/course.md (the other guides' console blocks show sessions
that write files or fail on purpose; they are illustrations, not checks)."""

import pytest

from doc_examples import ROOT, collect, outputs_match, run_console, run_python

CONSOLE_DOCS = [ROOT / "docs" / "course.md"]
PAGES = sorted((ROOT / "docs").glob("*.md"))
EXAMPLES = ([ex for path in CONSOLE_DOCS if path.exists() for ex in collect(path) if ex.kind == "console"]
            + [ex for path in PAGES for ex in collect(path) if ex.kind == "python"])


def test_examples_were_found():
    assert len([e for e in EXAMPLES if e.kind == "console"]) >= 10
    python_pages = {e.path.name for e in EXAMPLES if e.kind == "python"}
    assert {"course.md", "theory.md", "ride.md", "sdof.md", "modes_frf.md", "eom.md", "time_response.md"} <= python_pages, python_pages
    print(f"\n{len(EXAMPLES)} docs examples: {sum(e.kind == 'console' for e in EXAMPLES)} commands, "
          f"{sum(e.kind == 'python' for e in EXAMPLES)} python sessions on {len(python_pages)} pages")


@pytest.mark.parametrize("example", EXAMPLES, ids=[e.id for e in EXAMPLES])
def test_doc_example(example):
    if example.kind == "console":
        rc, got = run_console(example.source)
        assert rc == 0, f"{example.id}: `{example.source}` exited {rc}:\n{got}"
        assert outputs_match(got, example.expected), (
            f"{example.id}: `{example.source}` printed\n{got}\nthe page says\n{example.expected}\n"
            "(after a deliberate change: python tests/docs/doc_examples.py --update docs/course.md)")
    else:
        failures = run_python(example)
        assert not failures, f"{example.id}:\n" + "\n".join(failures)


@pytest.mark.parametrize("got, want, same", [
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
