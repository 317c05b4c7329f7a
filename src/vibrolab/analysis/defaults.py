"""Default time grids and frequency ranges, chosen from a System's natural frequencies.

One place for the choices the CLI (``simulate``, ``frf``), the model report and batch runs
make when the user gives no time step, duration or frequency band:

* time step: a twentieth of the shortest period in play — of the highest natural frequency
  or of the highest excitation frequency, whichever is higher.  Twenty samples per period
  resolve a harmonic's peak to cos(π/20) = 98.8 % (the sampled maximum of cos(ωt) is at most
  π/n_per_period away from the true one in phase);
* duration: ten periods of the lowest non-zero mode (1 s when every mode is rigid);
* frequency range: a decade below the lowest to a factor three above the highest non-zero
  natural frequency, log-spaced (0.1–100 Hz when every mode is rigid).

The frequencies are those of *all* modes: for models up to :data:`MAX_DENSE_DOFS` dofs every
eigenvalue of K φ = ω² M φ (Rao, *Mechanical Vibrations*, 6th ed., §6.10); beyond, the lowest
from ARPACK shift-invert and the highest from ARPACK's largest-algebraic eigenvalue (Lehoucq,
Sorensen & Yang, *ARPACK Users' Guide*, §3), so a stiff mode high up is never missed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import ParameterError

TWO_PI = 2.0 * math.pi
#: Samples per period of the fastest mode or excitation.
SAMPLES_PER_PERIOD = 20
#: Periods of the lowest non-zero mode simulated by default.
PERIODS_OF_MODE_1 = 10
#: Fallback time step (s) and duration (s) for a model whose modes are all rigid.
RIGID_TIME_STEP_S = 1e-3
RIGID_DURATION_S = 1.0
#: Fallback band (Hz) when every mode is rigid.
RIGID_BAND_HZ = (0.1, 100.0)
#: Above this many dofs (the builder's sparse threshold) modal analyses default to the
#: lowest DEFAULT_MODES_AT_SIZE modes by the sparse solver (issue #20).
MODES_ALL_UP_TO_DOFS = 300
DEFAULT_MODES_AT_SIZE = 20
#: Up to this size every eigenvalue comes from one dense/tridiagonal solve.
MAX_DENSE_DOFS = 1500
#: Relative size under which a natural frequency counts as a rigid-body mode.
RIGID_RELATIVE = 1e-9
#: ... and the same test on ω² (the one modal analysis uses: ω² ≤ 1e-13 · the largest)
RIGID_RELATIVE_W2 = 1e-13


def natural_frequencies_hz(system) -> np.ndarray:
    """The non-zero undamped natural frequencies (Hz), ascending; lowest and highest for
    large models (see the module docstring)."""
    from .eigen import real_modes

    if system.n_dof <= MAX_DENSE_DOFS:
        w2, _, _ = real_modes(system)
    else:
        w2 = _extreme_eigenvalues(system)
    from ._conditioning import restrained  # a restrained model has no rigid mode, however low

    w2 = np.clip(np.asarray(w2, dtype=float), 0.0, None)
    top = float(w2.max(initial=0.0))
    # the rigid-body test is on ω² (as in modal analysis): a free-free model's numerically
    # zero mode is ~1e-8 of the top *frequency* but ~1e-16 of the top ω²
    floor = 0.0 if restrained(system.stiffness_matrix) else RIGID_RELATIVE_W2 * max(top, 1e-300)
    return np.sort(np.sqrt(w2[w2 > floor])) / TWO_PI


def _extreme_eigenvalues(system) -> np.ndarray:
    """The lowest few and the highest ω² of a large model."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import eigsh

    from .eigen import real_modes

    low, _, _ = real_modes(system, min(6, system.n_dof - 2))
    K, M = sp.csc_matrix(system.stiffness_matrix), sp.csc_matrix(system.mass_matrix)
    try:
        high = eigsh(K, k=1, M=M, which="LA", return_eigenvectors=False, tol=1e-6)
    except Exception:  # ARPACK did not converge: Gershgorin bound on M^-1 K (diagonal-dominant M)
        high = np.array([float(np.max(abs(K).sum(axis=1).A1 / M.diagonal()))])
    return np.concatenate([low, high])


def _excitation_hz(value) -> float:
    if value is None:
        return 0.0
    f = float(value)
    if not math.isfinite(f) or f < 0:
        raise ParameterError(f"excitation frequency must be a non-negative finite number, got {value!r} Hz")
    return f


def default_time_step(system, *, excitation_frequency_hz: float | None = None) -> float:
    """Default time step: a twentieth of the period of the highest natural or excitation frequency.

    Parameters
    ----------
    system : System
        The model; all its natural frequencies are used.
    excitation_frequency_hz : float, optional
        The highest excitation frequency, Hz (>= 0).

    Returns
    -------
    float
        dt = 1/(20 f_max), s (1 ms when every mode is rigid and there is no excitation).

    Raises
    ------
    ParameterError
        A negative or non-finite ``excitation_frequency_hz``.

    Notes
    -----
    Twenty samples per period resolve a harmonic's peak to cos(π/20) = 98.8 %.  The
    frequencies solve K φ = ω² M φ (Rao, *Mechanical Vibrations*, 6th ed., §6.10).

    Examples
    --------
    >>> import math
    >>> import numpy as np
    >>> import vibrolab as vl
    >>> s = vl.System.from_matrices(np.eye(2), [[2000.0, -1000.0], [-1000.0, 2000.0]])
    >>> round(vl.default_time_step(s), 7), round(2 * math.pi / (20 * math.sqrt(3000.0)), 7)
    (0.0057357, 0.0057357)
    >>> vl.default_time_step(s, excitation_frequency_hz=50.0)   # 1/(20·50 Hz)
    0.001
    """
    fn = natural_frequencies_hz(system)
    top = max(float(fn[-1]) if fn.size else 0.0, _excitation_hz(excitation_frequency_hz))
    return 1.0 / (SAMPLES_PER_PERIOD * top) if top > 0 else RIGID_TIME_STEP_S


def default_duration(system) -> float:
    """Default simulated time: ten periods of the lowest non-zero mode.

    Parameters
    ----------
    system : System
        The model.

    Returns
    -------
    float
        10/f_1, s (1 s when every mode is rigid).

    Examples
    --------
    >>> import math
    >>> import numpy as np
    >>> import vibrolab as vl
    >>> s = vl.System.from_matrices(np.eye(2), [[2000.0, -1000.0], [-1000.0, 2000.0]])
    >>> round(vl.default_duration(s), 5), round(10 * 2 * math.pi / math.sqrt(1000.0), 5)
    (1.98692, 1.98692)
    """
    fn = natural_frequencies_hz(system)
    return PERIODS_OF_MODE_1 / float(fn[0]) if fn.size else RIGID_DURATION_S


def default_frequency_range_hz(system) -> tuple[float, float]:
    """Default frequency band: a decade below the lowest to three times the highest mode.

    Parameters
    ----------
    system : System
        The model.

    Returns
    -------
    tuple of float
        (f_min, f_max), Hz: (f_1/10, 3 f_n); (0.1, 100) when every mode is rigid.

    Examples
    --------
    >>> import numpy as np
    >>> import vibrolab as vl
    >>> s = vl.System.from_matrices(np.eye(2), [[2000.0, -1000.0], [-1000.0, 2000.0]])
    >>> [round(f, 4) for f in vl.default_frequency_range_hz(s)]    # f = 5.0329, 8.7173 Hz
    [0.5033, 26.1518]
    """
    fn = natural_frequencies_hz(system)
    if fn.size == 0:
        return RIGID_BAND_HZ
    return float(fn[0]) / 10.0, float(fn[-1]) * 3.0


def default_frequencies_hz(system, n_points: int = 500) -> np.ndarray:
    """``n_points`` log-spaced frequencies (Hz) over :func:`default_frequency_range_hz`."""
    lo, hi = default_frequency_range_hz(system)
    return np.logspace(math.log10(lo), math.log10(hi), int(n_points))


@dataclass(frozen=True)
class TimeGrid:
    """A time grid and, for each value that was defaulted, a note saying why."""

    duration: float
    time_step: float
    notes: tuple[str, ...] = ()

    @property
    def n_samples(self) -> int:
        return int(round(self.duration / self.time_step)) + 1

    def times(self) -> np.ndarray:
        return np.arange(self.n_samples, dtype=float) * self.time_step


def time_grid(system, *, duration: float | None = None, time_step: float | None = None,
              excitation_frequency_hz: float | None = None) -> TimeGrid:
    """Fill in the missing ``duration`` / ``time_step`` (s).  A defaulted step is shortened so
    that the grid ends exactly at the duration.  Errors name the fields ``duration`` and
    ``time_step``."""
    notes = []
    f_exc = _excitation_hz(excitation_frequency_hz)
    default_dt = time_step is None
    if default_dt or duration is None:
        fn = natural_frequencies_hz(system)
        f_top = float(fn[-1]) if fn.size else 0.0
    if default_dt:
        top = max(f_top, f_exc)
        time_step = 1.0 / (SAMPLES_PER_PERIOD * top) if top > 0 else RIGID_TIME_STEP_S
        why = "the excitation" if f_exc >= f_top else "the highest mode"
        notes.append(f"dt = {time_step:.4g} s (a period of {why} / {SAMPLES_PER_PERIOD})")
    if duration is None:
        duration = PERIODS_OF_MODE_1 / float(fn[0]) if fn.size else RIGID_DURATION_S
        notes.append(f"duration = {duration:.4g} s ({PERIODS_OF_MODE_1} periods of mode 1)")
    if not (duration > 0 and time_step > 0):
        raise ParameterError(f"duration and time_step must be positive, got {duration:g} s and {time_step:g} s")
    if time_step >= duration:
        raise ParameterError(f"time_step {time_step:g} s must be shorter than the duration {duration:g} s")
    if default_dt:
        time_step = duration / math.ceil(duration / time_step - 1e-9)
    return TimeGrid(float(duration), float(time_step), tuple(notes))


def samples_per_period(time_step: float, frequency_hz: float) -> float:
    """How many samples of step ``time_step`` (s) fall in one period of ``frequency_hz``."""
    return math.inf if frequency_hz <= 0 else 1.0 / (time_step * frequency_hz)


def excitation_frequency_hz(shapes) -> float:
    """Highest frequency (Hz) in the given input shapes (harmonic, sweep, random band; a base
    acceleration's inner shape), 0 when none has one.  Shapes store angular frequencies
    (rad/s) in ``frequency``/``start_frequency``/``end_frequency`` and a band edge ``high`` in Hz."""
    w = 0.0
    for sh in shapes:
        sh = getattr(sh, "shape", sh)
        for attr in ("frequency", "start_frequency", "end_frequency"):
            v = getattr(sh, attr, None)
            if isinstance(v, (int, float)) and math.isfinite(v):
                w = max(w, float(v))
        high = getattr(sh, "high", None)
        if isinstance(high, (int, float)) and math.isfinite(high):
            w = max(w, TWO_PI * float(high))
    return w / TWO_PI


def default_mode_count(n_dof: int) -> int | None:
    """Modes computed when none are asked for: every mode (None) up to
    :data:`MODES_ALL_UP_TO_DOFS` dofs, the lowest :data:`DEFAULT_MODES_AT_SIZE` above (issue #20:
    all 3,000 modes of a 3,000-dof chain took 26.6 s and 1.7 GB, 20 modes take well under 1 s)."""
    return None if n_dof <= MODES_ALL_UP_TO_DOFS else DEFAULT_MODES_AT_SIZE
