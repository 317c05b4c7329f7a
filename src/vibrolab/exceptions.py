"""Exception hierarchy.

Every error a user can cause is a :class:`VibrolabError`; the CLI prints its message on one
line and exits with status 2.  The concrete classes also subclass the matching built-in so
that ``except ValueError`` keeps working for library users.
"""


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


class UnitError(VibrolabError, ValueError):
    """A quantity with a wrong, missing or unknown unit.

    Also a :class:`ValueError`.

    Examples
    --------
    >>> import vibrolab as vl
    >>> try:
    ...     vl.parse_quantity("4 kg", "stiffness", name="stiffness")
    ... except vl.UnitError as err:
    ...     print(err)
    stiffness: '4 kg' is not a stiffness (expected units like N/m)
    >>> issubclass(vl.UnitError, ValueError)
    True
    """


class ParameterError(VibrolabError, ValueError):
    """A parameter value that is out of its physical range (negative mass, NaN, ...).

    Also a :class:`ValueError`.

    Examples
    --------
    >>> import vibrolab as vl
    >>> try:
    ...     vl.SDOF(mass=-1.0, stiffness=1e3)
    ... except vl.ParameterError as err:
    ...     print(err)
    SDOF: mass must be positive, got -1 kg
    """


class ModelError(VibrolabError, ValueError):
    """A model (file, matrices or builder calls) that is inconsistent or unusable.

    Also a :class:`ValueError`.

    Examples
    --------
    >>> import vibrolab as vl
    >>> try:
    ...     vl.load_model("no-such-model")
    ... except vl.ModelError as err:
    ...     print(err)
    'no-such-model' is neither a model file nor a library model (see `vibrolab models list`)
    """


class SignalError(VibrolabError, ValueError):
    """A recording or signal that cannot be analysed as asked.

    Also a :class:`ValueError`.

    Examples
    --------
    >>> import vibrolab as vl
    >>> try:
    ...     vl.psd([1.0, 2.0, 3.0], fs=0.0)
    ... except vl.SignalError as err:
    ...     print(err)
    psd: sampling rate fs must be positive and finite, got 0 Hz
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
