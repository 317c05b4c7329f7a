"""The layer rules of docs/architecture.md, read from the source with ``ast`` (nothing is imported).

1. Physics — every sub-package and top-level module of ``vibrolab`` except the outer layers
   :data:`OUTER` and ``plotting`` — never imports an outer layer, and imports ``plotting`` only
   inside a function (``.plot()``).  A new package is physics unless it is added to OUTER.
2. ``cli/`` and ``report/`` never touch ``numpy.linalg``, ``scipy.linalg`` or ``scipy.signal``
   (they parse, call the library and format).
3. No ``raise`` outside ``cli/`` and ``app/`` has ``--`` in its message: the library names
   fields, the CLI adds its flags when it reports.
4. Result classes have ``to_dict``, ``summary`` and ``plot(ax=...)``; table-shaped results also
   ``to_dataframe``.  **A result class is a frozen dataclass whose name ends with one of**
   :data:`RESULT_SUFFIXES` (methods inherited from a base class in the same module, or from a
   base class imported by name from another module of the package, count).
5. No import circles between modules (imports inside functions count; a lazy re-export of a
   moved name in a module ``__getattr__`` does not).

Known violations, each owned by a branch that is removing them, are listed in :data:`ALLOWED`;
the lead empties it at merge.  An entry that no longer fails makes the test fail too, so the
list only shrinks.  ``test_checker_*`` run the same checker on a tiny synthetic package, so the
rules can fail.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = "vibrolab"
#: Layers above physics: physics never imports them.
OUTER = ("io", "history", "cli", "report", "batch", "app")
#: Physics may import plotting only inside functions.
PLOTTING = "plotting"
#: Packages that are not physics (the outer layers and plotting).
NOT_PHYSICS = OUTER + (PLOTTING,)
#: Packages that must not do numerics themselves.
NO_NUMERICS = ("cli", "report")
NUMERIC_MODULES = ("numpy.linalg", "scipy.linalg", "scipy.signal")
#: Packages whose messages may name CLI flags.
MAY_NAME_FLAGS = ("cli", "app")
RESULT_SUFFIXES = ("Result", "Response", "Metrics", "Estimate", "Fit", "Spectrum", "Spectrogram", "PSD",
                   "Diagnosis", "Features", "Severity", "Frequencies", "Diagram")
#: Results that are tables (rows of modes, frequencies, samples, findings, sweep points).
TABLE_RESULTS = ("ModalResult", "FrequencyResponse", "TimeResponse", "RideMetrics", "Diagnosis", "SweepResult",
                 "Spectrum", "PSD", "FRFEstimate", "ModalFit", "StabilisationDiagram", "Features",
                 "BearingFrequencies", "FaultFrequencies")
#: Names that match a suffix but are not results, each with the reason.
NOT_RESULTS = {
    "RandomPSD": "an excitation shape (analysis/excitation.py), an input",
    "RuleResult": "one row of Diagnosis.checks; Diagnosis is the result",
    "SpeedEstimate": "the speed step of the diagnose pipeline (monitoring/steps.py); Diagnosis is the result",
}

# ------------------------------------------------------------------------------------ allow-list
# Today's known violations on this branch, "rule: place" -> owner.  Each owner's branch removes
# its entries; the lead deletes them here at merge.  Never add an entry to silence new code.
ALLOWED = {
}


# ------------------------------------------------------------------------------------ checker
@functools.lru_cache(maxsize=None)
def _parse(path: Path, mtime: float) -> ast.AST:
    return ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def _tree(path: Path) -> ast.AST:
    """The parsed module, read once per test session (the rules walk every module twice)."""
    return _parse(path, path.stat().st_mtime)


def _modules(root: Path, package: str):
    """(dotted name, path, top-level layer) for every module of ``package`` under ``root``."""
    base = root / package
    for path in sorted(base.rglob("*.py")):
        rel = path.relative_to(root).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        layer = path.relative_to(base).parts[0]
        layer = layer[:-3] if layer.endswith(".py") else layer
        yield ".".join(parts), path, layer, path.name == "__init__.py"


def _resolve(module: str, is_pkg: bool, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    parts = module.split(".")
    parts = parts if is_pkg else parts[:-1]
    parts = parts[: len(parts) - (node.level - 1)]
    return ".".join(parts + ([node.module] if node.module else []))


def _is_type_checking(test: ast.AST) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST, module: str, is_pkg: bool, *, skip_shims: bool = False, raises=None):
    """(imported dotted name, line, at module top?) — imports under ``if TYPE_CHECKING`` skipped;
    with ``skip_shims`` also those inside a module-level ``__getattr__`` (a lazy re-export of a
    moved name, which is no dependency of the module)."""
    out = []

    def visit(node, in_function):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and _is_type_checking(child.test):
                continue
            if skip_shims and node is tree and isinstance(child, ast.FunctionDef) and child.name == "__getattr__":
                continue
            func = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            if raises is not None and isinstance(child, ast.Raise):
                raises.append(child)
            if isinstance(child, ast.Import):
                out.extend((a.name, child.lineno, not in_function) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                target = _resolve(module, is_pkg, child)
                out.extend((f"{target}.{a.name}" if target else a.name, child.lineno, not in_function) for a in child.names)
            visit(child, func)

    visit(tree, False)
    return out


def _layer_of(name: str, package: str) -> str | None:
    parts = name.split(".")
    return parts[1] if len(parts) > 1 and parts[0] == package else None


def _numeric_uses(tree: ast.AST, imports) -> list[tuple[str, int]]:
    found = [(n, line) for n, line, _ in imports if any(n == m or n.startswith(m + ".") for m in NUMERIC_MODULES)]
    aliases = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] in ("numpy", "scipy"):
                    aliases[a.asname or a.name.split(".")[0]] = a.name if a.asname else a.name.split(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in aliases:
            dotted = f"{aliases[node.value.id]}.{node.attr}"
            if dotted in NUMERIC_MODULES:
                found.append((dotted, node.lineno))
    return found


def _strings(node: ast.AST):
    for n in ast.walk(node):
        if isinstance(n, ast.Constant) and isinstance(n.value, str):
            yield n.value


def _is_frozen_dataclass(cls: ast.ClassDef) -> bool:
    for d in cls.decorator_list:
        if isinstance(d, ast.Call) and ast.unparse(d.func).split(".")[-1] == "dataclass":
            if any(k.arg == "frozen" and isinstance(k.value, ast.Constant) and k.value.value for k in d.keywords):
                return True
    return False


def _methods(cls: ast.ClassDef, classes: dict) -> dict:
    """Method name -> FunctionDef, own and inherited from same-module bases."""
    out = {}
    for b in cls.bases:
        base = classes.get(ast.unparse(b))
        if base is not None and base is not cls:
            out.update(_methods(base, classes))
    for m in cls.body:
        if isinstance(m, (ast.FunctionDef, ast.AsyncFunctionDef)):
            out[m.name] = m
    return out


def _takes_ax(fn: ast.FunctionDef) -> bool:
    args = fn.args
    return any(a.arg == "ax" for a in args.args + args.kwonlyargs + args.posonlyargs)


def _imported_classes(tree: ast.AST, module: str, is_pkg: bool, root: Path) -> dict:
    """Top-level classes of the package imported by name at the top of a module
    (``from .._fields import KeyedDict``): name -> ClassDef, so their methods count as inherited."""
    out = {}
    for node in tree.body:
        if not isinstance(node, ast.ImportFrom):
            continue
        target = _resolve(module, is_pkg, node)
        base = root.joinpath(*target.split("."))
        path = base.with_suffix(".py") if base.with_suffix(".py").exists() else base / "__init__.py"
        if not path.exists():
            continue
        defined = {n.name: n for n in _tree(path).body if isinstance(n, ast.ClassDef)}
        out.update({a.asname or a.name: defined[a.name] for a in node.names if a.name in defined})
    return out


def _result_problems(tree: ast.AST, imported: dict | None = None):
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    for cls in classes.values():
        if not (_is_frozen_dataclass(cls) and cls.name.endswith(RESULT_SUFFIXES)) or cls.name in NOT_RESULTS:
            continue
        meths = _methods(cls, {**(imported or {}), **classes})
        need = ["to_dict", "summary", "plot"] + (["to_dataframe"] if cls.name in TABLE_RESULTS else [])
        for name in need:
            if name not in meths:
                yield cls.name, f"no {name}"
        if "plot" in meths and not _takes_ax(meths["plot"]):
            yield cls.name, "plot has no ax="


def violations(root: Path, package: str = PACKAGE) -> set[str]:
    """Every rule broken under ``root/package``, as ``"rule: place"`` strings."""
    found = set()
    for module, path, layer, is_pkg in _modules(root, package):
        tree = _tree(path)
        raise_nodes = []
        imports = _imports(tree, module, is_pkg, raises=raise_nodes)
        rel = path.relative_to(root).as_posix()
        if layer not in NOT_PHYSICS:
            for name, _line, top in imports:
                target = _layer_of(name, package)
                if target in OUTER:
                    found.add(f"physics imports {target}: {rel} -> {name}")
                elif target == PLOTTING and top:
                    found.add(f"plotting at module top: {rel} -> {name}")
        if layer in NO_NUMERICS:
            for name, _line in _numeric_uses(tree, imports):
                found.add(f"numerics in {layer}: {rel} -> {name}")
        if layer not in MAY_NAME_FLAGS:
            for node in raise_nodes:
                if node.exc is not None and any("--" in s for s in _strings(node.exc)):
                    found.add(f"flag in raise: {rel}:{node.lineno}")
        for cls, problem in _result_problems(tree, _imported_classes(tree, module, is_pkg, root)):
            found.add(f"result {problem}: {rel}::{cls}")
    return found


def circles(root: Path, package: str = PACKAGE) -> set[str]:
    """Import circles among the package's modules (imports inside functions count; lazy
    re-exports in a module ``__getattr__`` do not), each as ``"circle: a -> b -> ..."``."""
    graph, names = {}, set()
    for module, path, _layer, is_pkg in _modules(root, package):
        tree = _tree(path)
        graph[module] = [n for n, _line, _top in _imports(tree, module, is_pkg, skip_shims=True)]
        names.add(module)

    def owner(name):  # the module an imported dotted name lives in
        parts = name.split(".")
        while parts and ".".join(parts) not in names:
            parts.pop()
        return ".".join(parts) or None

    edges = {m: {owner(n) for n in ns} - {None, m, package} for m, ns in graph.items()}
    index, low, stack, on, found, counter = {}, {}, [], set(), set(), [0]

    def strong(v):  # Tarjan's strongly connected components
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.add("circle: " + " -> ".join(sorted(comp)))

    for v in sorted(edges):
        if v not in index:
            strong(v)
    return found


def _without_lines(v: str) -> str:
    """Allow-list keys for raises carry no line number (lines move with every edit)."""
    return v.rsplit(":", 1)[0] if v.startswith("flag in raise:") else v


# ------------------------------------------------------------------------------------ the rules
def test_layers_hold_except_the_listed_known_violations():
    found = {_without_lines(v) for v in violations(SRC)}
    new = sorted(found - set(ALLOWED))
    fixed = sorted({k for k in ALLOWED if not k.startswith("circle:")} - found)
    assert not new, "layer rules broken (see docs/architecture.md):\n  " + "\n  ".join(new)
    assert not fixed, "fixed — remove from ALLOWED in tests/test_layers.py:\n  " + "\n  ".join(fixed)


def test_no_import_circles_except_the_listed_ones():
    found = circles(SRC)
    assert not found - set(ALLOWED), "import circles:\n  " + "\n  ".join(sorted(found - set(ALLOWED)))
    assert not {k for k in ALLOWED if k.startswith("circle:")} - found, "fixed circle: remove it from ALLOWED"


def test_checker_finds_a_circle_through_a_function_import(tmp_path):
    files = {**GOOD, "physics/a.py": "from . import b\n", "physics/b.py": "def f():\n    from . import a\n",
             "physics/c.py": "def __getattr__(name):\n    from . import d\n", "physics/d.py": "from . import c\n"}
    assert circles(_write(tmp_path, files), "pkg") == {"circle: pkg.physics.a -> pkg.physics.b"}


def test_every_allowed_entry_names_an_owner():
    assert all(isinstance(o, str) and o for o in ALLOWED.values())


# ------------------------------------------------------------------------------------ the checker can fail
def _write(root: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        p = root / "pkg" / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")
    return root


GOOD = {
    "__init__.py": "",
    "io/__init__.py": "from ..physics import thing\n",
    "cli/__init__.py": "import numpy as np\nx = np.asarray([1])\n",
    "plotting/__init__.py": "",
    "physics/__init__.py": (
        "from dataclasses import dataclass\nimport numpy as np\nw = np.linalg.eigvalsh\n"
        "def thing():\n    from ..plotting import f\n    raise ValueError('stiffness must be positive')\n"
        "@dataclass(frozen=True)\nclass ModalResult:\n"
        "    def to_dict(self): ...\n    def summary(self): ...\n    def plot(self, ax=None): ...\n"
        "    def to_dataframe(self): ...\n"
    ),
}


def test_checker_passes_a_clean_package(tmp_path):
    assert violations(_write(tmp_path, GOOD), "pkg") == set()


@pytest.mark.parametrize("rel, text, expected", [
    ("newphysics/a.py", "from .. import io\n", "physics imports io: pkg/newphysics/a.py -> pkg.io"),
    ("newphysics/b.py", "from ..cli.main import x\n", "physics imports cli: pkg/newphysics/b.py -> pkg.cli.main.x"),
    ("top.py", "import pkg.report\n", "physics imports report: pkg/top.py -> pkg.report"),
    ("physics/c.py", "from ..plotting import f\n", "plotting at module top: pkg/physics/c.py -> pkg.plotting.f"),
    ("cli/d.py", "import scipy.linalg as sla\n", "numerics in cli: pkg/cli/d.py -> scipy.linalg"),
    ("report/e.py", "import numpy as np\ndef f(a):\n    return np.linalg.solve(a, a)\n",
     "numerics in report: pkg/report/e.py -> numpy.linalg"),
    ("report/f.py", "from scipy.signal import welch\n", "numerics in report: pkg/report/f.py -> scipy.signal.welch"),
    ("physics/g.py", "def f(x):\n    raise ValueError(f'use --speed, got {x}')\n", "flag in raise: pkg/physics/g.py:2"),
    ("batch/h.py", "raise ValueError('bad --road')\n", "flag in raise: pkg/batch/h.py:1"),
    ("physics/i.py", "from dataclasses import dataclass\n@dataclass(frozen=True)\nclass FooResult:\n"
     "    def to_dict(self): ...\n    def plot(self, fig=None): ...\n", "result no summary: pkg/physics/i.py::FooResult"),
    ("physics/j.py", "from dataclasses import dataclass\n@dataclass(frozen=True)\nclass FooResult:\n"
     "    def to_dict(self): ...\n    def summary(self): ...\n    def plot(self, fig=None): ...\n",
     "result plot has no ax=: pkg/physics/j.py::FooResult"),
    ("physics/k.py", "from dataclasses import dataclass\n@dataclass(frozen=True)\nclass SweepResult:\n"
     "    def to_dict(self): ...\n    def summary(self): ...\n    def plot(self, ax=None): ...\n",
     "result no to_dataframe: pkg/physics/k.py::SweepResult"),
])
def test_checker_catches_each_rule(tmp_path, rel, text, expected):
    found = violations(_write(tmp_path, {**GOOD, rel: text}), "pkg")
    assert expected in found, found


def test_checker_allows_what_the_rules_allow(tmp_path):
    ok = {
        "cli/x.py": "def run():\n    raise SystemExit('use --json')\n",  # the CLI may name its flags
        "physics/y.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from ..io import Signal\n"
                        "def plot():\n    from ..plotting import f\n",
        "physics/z.py": "from dataclasses import dataclass\nclass Base:\n    def to_dict(self): ...\n"
                        "    def summary(self): ...\n    def plot(self, *, ax=None): ...\n"
                        "@dataclass(frozen=True)\nclass BarResponse(Base):\n    pass\n"
                        "@dataclass\nclass MutableResult:\n    pass\n",
        "physics/mixin.py": "class Keyed:\n    def to_dict(self): ...\n",
        "physics/w.py": "from dataclasses import dataclass\nfrom .mixin import Keyed\n"
                        "@dataclass(frozen=True)\nclass BazResult(Keyed):\n    def summary(self): ...\n"
                        "    def plot(self, ax=None): ...\n",
    }
    assert violations(_write(tmp_path, {**GOOD, **ok}), "pkg") == set()
