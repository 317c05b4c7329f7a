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
