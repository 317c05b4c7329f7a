"""Shared docstring fragments: one copy of a parameter's description, used by every function
that takes that parameter (the idea of scipy's ``scipy._lib.doccer``).

A docstring names a fragment on a line of its own, ``%(signal_x)s``, indented as the text it
stands for; :func:`fill_doc` replaces it at import, so ``help()``, Sphinx and doctest all see the
full text.  Add a fragment only when two or more docstrings would repeat it word for word.
"""

from __future__ import annotations

import re

FRAGMENTS: dict[str, str] = {
    "signal_x": """x : Signal or array_like
    A :class:`Signal`, or samples (n,) or (n_channels, n) with ``fs``.""",
    "signal_fs": """fs : float, optional
    Sampling rate, Hz (needed for an array).""",
}

_PLACEHOLDER = re.compile(r"^(?P<indent>[ \t]*)%\((?P<name>\w+)\)s[ \t]*$", re.M)


def fill_doc(obj=None, /, **extra):
    """Decorator: replace each ``%(name)s`` line of ``obj.__doc__`` by its fragment.

    ``extra`` adds fragments for one module (``@fill_doc(rotor=ROTOR_DOC)``).  An unknown name
    raises KeyError at import, so a typo cannot reach the docs.  Docstrings stripped by
    ``python -OO`` are left as they are.
    """
    fragments = {**FRAGMENTS, **extra}

    def fill(target):
        doc = target.__doc__
        if doc:
            target.__doc__ = _PLACEHOLDER.sub(lambda m: _indent(fragments[m["name"]], m["indent"]), doc)
        return target

    return fill(obj) if obj is not None else fill


def _indent(text: str, indent: str) -> str:
    return "\n".join(indent + line if line else line for line in text.splitlines())
