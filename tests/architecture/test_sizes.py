"""Small modules with one idea (issue 23): no module of ``src/vibrolab`` over 600 lines and no
function or method over 80 lines of code (``def`` line to last line, decorators and the
function's own docstring not counted: a numpydoc docstring of a public function runs 40–70
lines, and the rule is about the code's size, not its documentation), read with
``ast`` (nothing is imported).  Only generated tables may be exempt, each with its reason in
:data:`EXEMPT`; ``test_checker_*`` run the same checker on a tiny synthetic tree, so the rule can
fail."""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "src" / "vibrolab"
MAX_MODULE_LINES = 600
MAX_FUNCTION_LINES = 80

#: "relative/path.py" or "relative/path.py::function" -> why it may be longer (generated tables only).
EXEMPT: dict[str, str] = {}


def oversized(root: Path, *, max_module: int = MAX_MODULE_LINES, max_function: int = MAX_FUNCTION_LINES,
              exempt: dict | None = None) -> list[str]:
    """Every module over ``max_module`` lines and function over ``max_function`` lines below ``root``."""
    exempt = EXEMPT if exempt is None else exempt
    found = []
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root).as_posix()
        text = path.read_text(encoding="utf-8")
        n = len(text.splitlines())
        if n > max_module and rel not in exempt:
            found.append(f"{rel}: {n} lines (at most {max_module})")
        for node in ast.walk(ast.parse(text, filename=str(path))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = node.end_lineno - node.lineno + 1 - _docstring_lines(node)
                if length > max_function and f"{rel}::{node.name}" not in exempt:
                    found.append(f"{rel}:{node.lineno} {node.name}: {length} lines (at most {max_function})")
    return found


def _docstring_lines(node) -> int:
    first = node.body[0]
    if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(first.value.value, str):
        return first.end_lineno - first.lineno + 1
    return 0


def test_checker_does_not_count_the_docstring(tmp_path):
    doc = '    """Summary.\n' + "    text\n" * 20 + '    """\n'
    body = "\n".join(f"    x{i} = {i}" for i in range(9))
    (tmp_path / "doc.py").write_text("def documented():\n" + doc + body + "\n    return 0\n")
    assert oversized(tmp_path, max_module=100, max_function=11, exempt={}) == []
    assert oversized(tmp_path, max_module=100, max_function=10, exempt={}) == [
        "doc.py:1 documented: 11 lines (at most 10)"]


def test_no_module_or_function_too_long():
    assert oversized(SRC) == []


def test_exemptions_are_used():
    """An exemption that no longer matches anything long is stale."""
    for key in EXEMPT:
        rel, _, func = key.partition("::")
        assert (SRC / rel).exists(), f"EXEMPT names a missing module: {key}"
        assert oversized(SRC, exempt={k: v for k, v in EXEMPT.items() if k != key}), f"stale EXEMPT entry: {key}"


def test_checker_finds_a_long_module_and_function(tmp_path):
    body = "\n".join(f"    x{i} = {i}" for i in range(9))
    (tmp_path / "big.py").write_text("def long():\n" + body + "\n    return 0\n" + "y = 1\n" * 5)
    (tmp_path / "small.py").write_text("def short():\n    return 1\n")
    found = oversized(tmp_path, max_module=12, max_function=10, exempt={})
    assert found == ["big.py: 16 lines (at most 12)", "big.py:1 long: 11 lines (at most 10)"]


def test_checker_exemption_and_methods(tmp_path):
    body = "\n".join(f"        x{i} = {i}" for i in range(9))
    (tmp_path / "table.py").write_text("class T:\n    @property\n    def m(self):\n" + body + "\n        return 0\n")
    assert oversized(tmp_path, max_function=10, exempt={}) == ["table.py:3 m: 11 lines (at most 10)"]
    assert oversized(tmp_path, max_function=10, exempt={"table.py::m": "generated table"}) == []
