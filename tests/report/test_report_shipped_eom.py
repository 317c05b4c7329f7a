"""The library's symbolic equations shipped with the package (issue #20: a first report does not
import SymPy and derive): current for the benchmarked models, and equal to a fresh derivation."""

from __future__ import annotations

import pytest

from vibrolab import library
from vibrolab.symbolic import cache

REGENERATE = "stale: run `python -m vibrolab.symbolic.library_eom` and commit src/vibrolab/data/eom_library.json"


@pytest.mark.parametrize("name", ["quarter-car-2dof", "full-car-10dof"])
def test_shipped_entry_is_current(name):
    assert cache.model_key(library.load(name)) in cache._shipped(), REGENERATE


def test_shipped_lines_equal_a_fresh_derivation():
    from vibrolab.symbolic.equations import equations_of_motion

    system = library.load("quarter-car-2dof")
    tex, plain = equations_of_motion(system, "lagrange").equation_lines()
    assert cache._shipped()[cache.model_key(system)] == (tuple(tex), tuple(plain))


def test_report_reads_the_shipped_entry_without_sympy(monkeypatch, tmp_path):
    monkeypatch.setenv("VIBROLAB_CACHE_DIR", str(tmp_path))  # an empty disk cache: a first run
    cache.clear_memory()
    import vibrolab.symbolic.equations as eq

    def no_derivation(*a, **k):
        raise AssertionError("derived although shipped")

    monkeypatch.setattr(eq, "equations_of_motion", no_derivation)
    lines = cache.equation_lines(library.load("quarter-car-2dof"))
    assert lines is not None and any("m_{" in t or "m" in t for t in lines[0])
