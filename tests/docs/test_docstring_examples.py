"""The ``>>>`` examples in the docstrings of the public names (and their methods) run and print
what they say, with the same last-digit number tolerance as the docs pages (``doc_examples``)."""

from __future__ import annotations

import doctest
import os

import pytest

import vibrolab
from doc_examples import ROOT, _Checker


def _doctests():
    finder = doctest.DocTestFinder(recurse=True, exclude_empty=True)
    seen, tests = set(), []
    for name in sorted(vibrolab._PUBLIC):
        obj = getattr(vibrolab, name)
        for test in finder.find(obj, f"vibrolab.{name}", globs={"vibrolab": vibrolab}):
            if test.examples and test.name not in seen:
                seen.add(test.name)
                tests.append(test)
    return tests


DOCTESTS = _doctests()


def test_every_public_name_has_a_docstring_example():
    names = {t.name.split(".")[1] for t in DOCTESTS}
    print(f"\n{len(DOCTESTS)} public docstrings with examples ({len(names)} public names and their methods), "
          f"{sum(len(t.examples) for t in DOCTESTS)} example lines")
    assert names >= set(vibrolab._PUBLIC), f"no example: {sorted(set(vibrolab._PUBLIC) - names)}"


@pytest.mark.parametrize("test", DOCTESTS, ids=[t.name for t in DOCTESTS])
def test_docstring_examples(test):
    runner = doctest.DocTestRunner(checker=_Checker(), optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    out = []
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        result = runner.run(test, out=out.append)
    finally:
        os.chdir(cwd)
    assert result.failed == 0, "".join(out)
