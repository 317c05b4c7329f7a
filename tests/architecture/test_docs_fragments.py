"""The shared docstring fragments (``vibrolab._docs``) expand in place, keep the indentation
and refuse unknown names."""

import pytest

from vibrolab._docs import FRAGMENTS, fill_doc


def test_placeholder_expands_with_its_indentation():
    @fill_doc
    def f(x, fs=None):
        """Summary.

        Parameters
        ----------
        %(signal_x)s
        %(signal_fs)s
        """

    lines = f.__doc__.splitlines()
    first = FRAGMENTS["signal_x"].splitlines()
    assert lines[4] == "        " + first[0]
    assert lines[5] == "        " + first[1]
    assert "%(" not in f.__doc__


def test_extra_fragments_and_unknown_names():
    @fill_doc(thing="thing : int\n    A thing.")
    def g():
        """%(thing)s"""

    assert g.__doc__ == "thing : int\n    A thing."
    with pytest.raises(KeyError):
        @fill_doc
        def h():
            """
            %(no_such_fragment)s
            """


def test_fragments_nest_and_a_loop_is_refused():
    @fill_doc(outer="Parameters\n----------\n%(signal_fs)s")
    def f():
        """Summary.

            %(outer)s
        """

    lines = f.__doc__.splitlines()
    pad = " " * 12  # the placeholder's own indentation, kept by every line of both fragments
    name_line, text_line = FRAGMENTS["signal_fs"].splitlines()
    assert lines[2:6] == [pad + "Parameters", pad + "----------", pad + name_line, pad + text_line]
    with pytest.raises(RecursionError):
        @fill_doc(loop="%(loop)s")
        def g():
            """%(loop)s"""


def test_no_public_docstring_keeps_a_placeholder():
    """A ``%(name)s`` line left in a runtime docstring means a missing ``@fill_doc``."""
    import inspect
    import re

    import vibrolab

    left = []
    for name in sorted(vibrolab._PUBLIC):
        obj = getattr(vibrolab, name)
        members = [obj] + [m for _, m in inspect.getmembers(obj) if inspect.isfunction(m) or inspect.isclass(m)
                           ] if inspect.isclass(obj) else [obj]
        for member in members:
            if re.search(r"^\s*%\(\w+\)s\s*$", getattr(member, "__doc__", None) or "", re.M):
                left.append(f"{name}.{getattr(member, '__name__', '?')}")
    assert not left, left
