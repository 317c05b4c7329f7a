"""Exception hierarchy.

Every error a user can cause is a :class:`VibrolabError`; the CLI prints its message on one
line and exits with status 2.  The concrete classes also subclass the matching built-in so
that ``except ValueError`` keeps working for library users.
"""

from ._docs import fill_doc

#: The shared shape of a concrete error's docstring: which built-in it also is, and one call
#: that raises it with the message it prints.
_RAISED_BY = """Also a :class:`{builtin}`.

Examples
--------
>>> import vibrolab as vl
>>> try:
...     {call}
... except vl.{name} as err:
...     print(err)
{message}"""


def _raised_by(call: str, message: str):
    """Class decorator: fill the ``%(raised_by)s`` line of the docstring from :data:`_RAISED_BY`."""

    def deco(cls):
        builtin = next(b for b in cls.__mro__ if b.__module__ == "builtins" and b is not Exception)
        return fill_doc(cls, raised_by=_RAISED_BY.format(builtin=builtin.__name__, call=call, name=cls.__name__,
                                                         message=message))

    return deco


class VibrolabError(Exception):
    """Base class of every error vibrolab raises on bad input.

    The CLI prints its message on one line (``error: <message>``) and exits with status 2.
    Catch this class to handle any vibrolab input error.

    Examples
    --------
    >>> import vibrolab as vl
    >>> try:
    ...     vl.SDOF(mass=0.0, stiffness=1e3)
    ... except vl.VibrolabError as err:
    ...     print(type(err).__name__, "-", err)
    ParameterError - SDOF: mass must be positive, got 0 kg
    """


@_raised_by('vl.parse_quantity("4 kg", "stiffness", name="stiffness")',
            "stiffness: '4 kg' is not a stiffness (expected units like N/m)")
class UnitError(VibrolabError, ValueError):
    """A quantity with a wrong, missing or unknown unit.

    %(raised_by)s
    >>> issubclass(vl.UnitError, ValueError)
    True
    """


@_raised_by('vl.SDOF(mass=-1.0, stiffness=1e3)',
            'SDOF: mass must be positive, got -1 kg')
class ParameterError(VibrolabError, ValueError):
    """A parameter value that is out of its physical range (negative mass, NaN, ...).

    %(raised_by)s
    """


@_raised_by('vl.load_model("no-such-model")',
            "'no-such-model' is neither a model file nor a library model (see `vibrolab models list`)")
class ModelError(VibrolabError, ValueError):
    """A model (file, matrices or builder calls) that is inconsistent or unusable.

    %(raised_by)s
    """


@_raised_by('vl.psd([1.0, 2.0, 3.0], fs=0.0)',
            'psd: sampling rate fs must be positive and finite, got 0 Hz')
class SignalError(VibrolabError, ValueError):
    """A recording or signal that cannot be analysed as asked.

    %(raised_by)s
    """


class SolverError(VibrolabError, RuntimeError):
    """A numerical solver that could not meet its tolerance or failed to converge.

    Also a :class:`RuntimeError` (not a :class:`ValueError`: the input was valid).

    Examples
    --------
    >>> import vibrolab as vl
    >>> issubclass(vl.SolverError, vl.VibrolabError), issubclass(vl.SolverError, RuntimeError)
    (True, True)
    >>> try:
    ...     raise vl.SolverError("simulate_nonlinear: more than max_steps = 5 steps")
    ... except vl.VibrolabError as err:
    ...     print(err)
    simulate_nonlinear: more than max_steps = 5 steps
    """


class VibrolabWarning(UserWarning):
    """Numerical caveats (coarse time step, rigid-body modes, ...). Never printed directly."""
