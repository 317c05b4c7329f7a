"""Every public name (``vibrolab._PUBLIC``) has a numpydoc Parameters section (where it takes an
argument) and an Examples section (issue 22).  The examples themselves run in
``test_docstring_examples.py``; this file lists the public API and checks the sections."""

from __future__ import annotations

import inspect
import re

import vibrolab


def _has_section(doc: str, title: str) -> bool:
    return re.search(rf"^\s*{title}\s*\n\s*-{{3,}}\s*$", doc or "", re.M) is not None


def _needs_parameters(obj) -> bool:
    """A name needs a Parameters section when it takes an argument (exceptions take a message)."""
    if inspect.isclass(obj) and issubclass(obj, BaseException):
        return False
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return False
    return any(p.name != "self" for p in sig.parameters.values())


def docstring_status() -> dict[str, list[str]]:
    """``{name: [missing section, ...]}`` for every public name."""
    status = {}
    for name in sorted(vibrolab._PUBLIC):
        obj = getattr(vibrolab, name)
        doc = inspect.getdoc(obj) or ""
        if inspect.isclass(obj):  # numpydoc: the class docstring documents __init__'s parameters
            doc += "\n" + (inspect.getdoc(obj.__init__) if "__init__" in vars(obj) else "")
        missing = []
        if _needs_parameters(obj) and not _has_section(doc, "Parameters"):
            missing.append("Parameters")
        if not _has_section(doc, "Examples"):
            missing.append("Examples")
        status[name] = missing
    return status


def test_has_section_recognises_numpydoc_headings():
    doc = "Summary.\n\nParameters\n----------\nx : float\n\nExamples\n--------\n>>> 1\n1\n"
    assert _has_section(doc, "Parameters") and _has_section(doc, "Examples")
    assert not _has_section("Parameters: x, y", "Parameters")


def test_every_public_name_has_parameters_and_examples():
    status = docstring_status()
    missing = {n: m for n, m in status.items() if m}
    report = "\n".join(f"  {n}: no {' and no '.join(m)}" for n, m in missing.items())
    print(f"\n{len(status) - len(missing)} of {len(status)} public names have Parameters and Examples")
    assert not missing, f"public names without a numpydoc section:\n{report}"


def test_the_check_sees_every_public_name():
    assert set(docstring_status()) == set(vibrolab._PUBLIC) and len(vibrolab._PUBLIC) >= 90
