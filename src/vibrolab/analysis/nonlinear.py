"""Nonlinear elements and ``simulate_nonlinear``: the compiled adaptive integrator (``_dopri``).

Each element acts on a deformation δ = g·q + h·u like the linear springs and dampers
(``model/system.py``), chosen by ``on=``:

* the name of an element of the system (its g and h are used; ``replace=True`` removes that
  linear element from K/C, K_b/C_b so the nonlinear law takes its place — e.g. a tyre that
  can lift off, or a damper with different rebound and jounce rates);
* a dof label (δ = q_dof, an element to ground);
* a pair ``(first, second)`` of dof labels (δ = q_second − q_first);
* or explicit ``dof_vector=``/``base_vector=``.

Force laws (tension positive; the generalised force on the dofs is −f g):

* :class:`CubicSpring` — Duffing spring f = k1 δ + k3 δ³ (Nayfeh & Mook, *Nonlinear
  Oscillations*, §4.1);
* :class:`PiecewiseLinearSpring` — slopes between breakpoints, f(0) = 0 (progressive springs,
  bump rubbers);
* :class:`Gap` — contact that closes in compression (δ < −gap) or in extension (δ > gap),
  with optional contact damping, unilateral (never pulls);  a negative gap means the contact
  is preloaded at equilibrium (a tyre with static deflection d: ``Gap(k_t, gap=-d)`` loses
  contact when the wheel rises d above the road);
* :class:`CoulombFriction` — f = F tanh(δ'/v_s), smoothed Coulomb friction;
* :class:`BilinearDamper` — c_rebound δ' in extension, c_jounce δ' in compression;
* :class:`QuadraticDamper` — f = c2 |δ'| δ' (orifice damping).

Every force is taken relative to its value at δ = δ' = 0, so that q = 0 (the static
equilibrium of the linear model) stays an equilibrium.

With no nonlinear element, :func:`simulate_nonlinear` hands the problem to the exact linear
solver (the linear part uses the exact path).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from ..exceptions import ModelError, ParameterError, SignalError, SolverError
from . import excitation as exc

#: element codes of the compiled force laws (``_dopri.element_force``)
CUBIC, PIECEWISE, GAP, FRICTION, BILINEAR, QUADRATIC = range(6)

_ELEMENT_OUTPUTS = ("deformation", "deformation_rate", "force")


def _pos(name, what, v, allow_zero=False):
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}: {what} must be a number, got {v!r}") from None
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise ParameterError(f"{name}: {what} must be {'non-negative' if allow_zero else 'positive'} and finite, got {v!r}")
    return v


@dataclass(frozen=True)
class NonlinearElement:
    """Common part: where the element acts (``on`` / vectors) and whether it replaces a
    linear element of that name."""

    on: object = None
    name: str = ""
    replace: bool = False
    dof_vector: object = None
    base_vector: object = None

    kind = -1

    def parameters(self) -> np.ndarray:  # pragma: no cover - overridden
        raise NotImplementedError

    def label(self) -> str:
        if self.name:
            return self.name
        if self.replace and isinstance(self.on, str):
            return self.on
        if isinstance(self.on, str):
            return f"{type(self).__name__.lower()}:{self.on}"
        return type(self).__name__.lower()

    def vectors(self, system):
        n, nb = system.n_dof, len(system.bases)
        where = f"nonlinear element {self.label()!r}"
        if self.dof_vector is not None:
            g = np.asarray(self.dof_vector, float)
            h = np.zeros(nb) if self.base_vector is None else np.asarray(self.base_vector, float)
            if g.shape != (n,) or h.shape != (nb,):
                raise ModelError(f"{where}: dof_vector needs {n} entries and base_vector {nb}")
            return g, h, []
        on = self.on
        if isinstance(on, (tuple, list)) and len(on) == 2:
            g = np.zeros(n)
            g[system.dof_index(str(on[1]), where=where)] += 1.0
            g[system.dof_index(str(on[0]), where=where)] -= 1.0
            return g, np.zeros(nb), []
        if not isinstance(on, str) or not on:
            raise ModelError(f"{where}: say where it acts with on='<element or dof>' or dof_vector=...")
        els = [e for e in system.elements if e.name == on]
        if els:
            return np.asarray(els[0].dof_vector, float), np.asarray(els[0].base_vector, float), els if self.replace else []
        if on in system.dofs:
            if self.replace:
                raise ModelError(f"{where}: replace=True needs an element name, {on!r} is a dof")
            g = np.zeros(n)
            g[system.dofs.index(on)] = 1.0
            return g, np.zeros(nb), []
        names = sorted({e.name for e in system.elements})
        raise ModelError(f"{where}: on={on!r} is neither an element {names} nor a dof {list(system.dofs)}")


@dataclass(frozen=True)
class CubicSpring(NonlinearElement):
    """A Duffing spring f = k1 δ + k3 δ³ (k1 adds to any linear spring already there).

    Parameters
    ----------
    on, name, replace, dof_vector, base_vector : optional
        Where it acts, as for every nonlinear element (see :func:`simulate_nonlinear`): an
        element name, a dof, a pair of dofs, or explicit g and h; its output name; whether it
        replaces the linear element named ``on``.
    k3 : float, optional
        Cubic coefficient, N/m³ (negative softens).
    k1 : float, optional
        Added linear stiffness, N/m.

    Raises
    ------
    ModelError
        From :func:`simulate_nonlinear`: an ``on`` that is neither an element nor a dof.

    Notes
    -----
    Duffing oscillator (Nayfeh & Mook, *Nonlinear Oscillations*, §4.1).  The force is taken
    relative to δ = 0, so the linear equilibrium stays one.

    Examples
    --------
    >>> import numpy as np
    >>> import vibrolab as vl
    >>> s = vl.System.from_matrices(1.0, 400.0, dofs=["x"])     # m = 1 kg, k = 400 N/m

    Energy is conserved: ½ m v_max² = ½ k x0² + ¼ k3 x0⁴, so x0 = 10 mm and k3 = 4e6 N/m³
    give v_max = √0.06 m/s.

    >>> r = vl.simulate_nonlinear(s, np.linspace(0.0, 0.5, 501), initial_displacement={"x": 0.01},
    ...                           nonlinear_elements=[vl.CubicSpring(on="x", k3=4e6)])
    >>> round(float(abs(r.velocity[0]).max()), 4), round(0.06 ** 0.5, 4)
    (0.2449, 0.2449)
    """

    k3: float = 0.0
    k1: float = 0.0
    kind = CUBIC

    def parameters(self):
        return np.array([float(self.k1), float(self.k3)])


@dataclass(frozen=True)
class PiecewiseLinearSpring(NonlinearElement):
    """A piecewise-linear spring: slope ``stiffnesses[i]`` between ``breakpoints[i-1]`` and ``breakpoints[i]``.

    Parameters
    ----------
    on, name, replace, dof_vector, base_vector : optional
        Where it acts, as for every nonlinear element (see :func:`simulate_nonlinear`): an
        element name, a dof, a pair of dofs, or explicit g and h; its output name; whether it
        replaces the linear element named ``on``.
    breakpoints : tuple of float
        Deformations where the slope changes, m, increasing (1 to 60 of them).
    stiffnesses : tuple of float
        The slopes, N/m, one more than ``breakpoints``; f(0) = 0.

    Raises
    ------
    ParameterError
        From :func:`simulate_nonlinear`: breakpoints not increasing or not finite, or not one
        stiffness more than breakpoints.

    Notes
    -----
    Progressive springs and bump rubbers; f is continuous and f(0) = 0 (the force is taken
    relative to δ = 0).

    Examples
    --------
    >>> import numpy as np
    >>> import vibrolab as vl
    >>> s = vl.System.from_matrices(1.0, 400.0, dofs=["x"])     # m = 1 kg, k = 400 N/m

    A dead band of ±10 mm and 4 kN/m beyond it, on top of the 400 N/m spring; from 20 mm the
    stored energy is ½·400·0.02² + ½·4000·0.01² = 0.28 J, so v_max = √0.56 m/s:

    >>> spring = vl.PiecewiseLinearSpring(on="x", breakpoints=(-0.01, 0.01), stiffnesses=(4000.0, 0.0, 4000.0))
    >>> r = vl.simulate_nonlinear(s, np.linspace(0.0, 0.5, 501), initial_displacement={"x": 0.02},
    ...                           nonlinear_elements=[spring])
    >>> round(float(abs(r.velocity[0]).max()), 4), round(0.56 ** 0.5, 4)
    (0.7483, 0.7483)
    """

    breakpoints: tuple = ()
    stiffnesses: tuple = ()
    kind = PIECEWISE

    def parameters(self):
        b = np.asarray(self.breakpoints, float).ravel()
        s = np.asarray(self.stiffnesses, float).ravel()
        if s.size != b.size + 1 or b.size == 0 or b.size > 60:
            raise ParameterError(f"{self.label()}: need 1–60 breakpoints and one more stiffness, got {b.size} and {s.size}")
        if np.any(np.diff(b) <= 0) or not np.all(np.isfinite(np.r_[b, s])):
            raise ParameterError(f"{self.label()}: breakpoints must be finite and increasing, got {b.tolist()}")
        return np.concatenate([[b.size], b, s])


@dataclass(frozen=True)
class Gap(NonlinearElement):
    """A unilateral contact of stiffness k (and contact damping c) that closes past a gap.

    Parameters
    ----------
    on, name, replace, dof_vector, base_vector : optional
        Where it acts, as for every nonlinear element (see :func:`simulate_nonlinear`): an
        element name, a dof, a pair of dofs, or explicit g and h; its output name; whether it
        replaces the linear element named ``on``.
    stiffness : float
        Contact stiffness k, N/m (> 0).
    gap : float, optional
        Clearance, m: the contact closes at δ < −gap (compression) or δ > gap (extension).
        Bump stop: gap > 0; preloaded tyre: gap = −static deflection (it loses contact when
        the deformation reaches the static deflection).
    damping : float, optional
        Contact damping c, N·s/m (>= 0), active only while closed.
    closes : str, optional
        ``"compression"`` (default) or ``"extension"``.

    Raises
    ------
    ParameterError
        From :func:`simulate_nonlinear`: a negative or non-finite parameter.
    ModelError
        From :func:`simulate_nonlinear`: an ``on`` that is neither an element nor a dof.

    Notes
    -----
    The contact never pulls: f = k (δ − gap) + c δ' while closed (extension), 0 when open,
    taken relative to its value at δ = 0.

    Examples
    --------
    >>> import numpy as np
    >>> import vibrolab as vl
    >>> s = vl.System.from_matrices(1.0, 400.0, dofs=["x"])     # m = 1 kg, k = 400 N/m

    A stop 10 mm away of 3.6 kN/m: from 20 mm the stored energy is
    ½·400·0.02² + ½·3600·0.01² = 0.26 J, so v_max = √0.52 m/s:

    >>> stop = vl.Gap(on="x", stiffness=3600.0, gap=0.01, closes="extension")
    >>> r = vl.simulate_nonlinear(s, np.linspace(0.0, 0.5, 501), initial_displacement={"x": 0.02},
    ...                           nonlinear_elements=[stop])
    >>> round(float(abs(r.velocity[0]).max()), 3), round(0.52 ** 0.5, 3)
    (0.721, 0.721)
    """

    stiffness: float = 0.0
    gap: float = 0.0
    damping: float = 0.0
    closes: str = "compression"
    kind = GAP

    def parameters(self):
        k = _pos(self.label(), "stiffness", self.stiffness)
        c = _pos(self.label(), "damping", self.damping, allow_zero=True)
        if self.closes not in ("compression", "extension"):
            raise ParameterError(f"{self.label()}: closes must be 'compression' or 'extension', got {self.closes!r}")
        return np.array([k, float(self.gap), c, -1.0 if self.closes == "compression" else 1.0])


Contact = Gap


@dataclass(frozen=True)
class CoulombFriction(NonlinearElement):
    """Coulomb (dry) friction of level F, smoothed: f = F tanh(δ'/v_s).

    Parameters
    ----------
    on, name, replace, dof_vector, base_vector : optional
        Where it acts, as for every nonlinear element (see :func:`simulate_nonlinear`): an
        element name, a dof, a pair of dofs, or explicit g and h; its output name; whether it
        replaces the linear element named ``on``.
    force : float
        Friction force F, N (>= 0).
    smoothing_velocity : float, optional
        v_s, m/s (> 0, default 1 mm/s): the law is smoothed over speeds of about v_s.

    Raises
    ------
    ParameterError
        From :func:`simulate_nonlinear`: a negative or non-finite parameter.
    ModelError
        From :func:`simulate_nonlinear`: an ``on`` that is neither an element nor a dof.

    Notes
    -----
    The free vibration of an SDOF with Coulomb friction decays linearly, by 4F/k per cycle
    (Rao, *Mechanical Vibrations*, 6th ed., §2.9).

    Examples
    --------
    >>> import numpy as np
    >>> import vibrolab as vl
    >>> s = vl.System.from_matrices(1.0, 400.0, dofs=["x"])     # m = 1 kg, k = 400 N/m

    F = 0.4 N on k = 400 N/m removes 4F/k = 4 mm per period 2π/20 s:

    >>> r = vl.simulate_nonlinear(s, np.array([0.0, 2 * np.pi / 20]), initial_displacement={"x": 0.05},
    ...                           nonlinear_elements=[vl.CoulombFriction(on="x", force=0.4, smoothing_velocity=1e-4)])
    >>> round(float(r["x"][-1]), 5)
    0.046
    """

    force: float = 0.0
    smoothing_velocity: float = 1e-3
    kind = FRICTION

    def parameters(self):
        return np.array([_pos(self.label(), "force", self.force, True), _pos(self.label(), "smoothing_velocity", self.smoothing_velocity)])


@dataclass(frozen=True)
class BilinearDamper(NonlinearElement):
    """A damper with different rates in extension (rebound) and compression (jounce).

    Parameters
    ----------
    on, name, replace, dof_vector, base_vector : optional
        Where it acts, as for every nonlinear element (see :func:`simulate_nonlinear`): an
        element name, a dof, a pair of dofs, or explicit g and h; its output name; whether it
        replaces the linear element named ``on``.
    rebound : float, optional
        c_rebound, N·s/m (>= 0), for δ' > 0.
    jounce : float, optional
        c_jounce, N·s/m (>= 0), for δ' < 0.

    Raises
    ------
    ParameterError
        From :func:`simulate_nonlinear`: a negative or non-finite parameter.
    ModelError
        From :func:`simulate_nonlinear`: an ``on`` that is neither an element nor a dof.

    Notes
    -----
    f = c_rebound δ' for δ' > 0, c_jounce δ' otherwise (vehicle dampers are usually stiffer
    in rebound).  Equal rates make it a linear damper, whose free decay over one damped
    period is e^(−ζωn τd) (Rao, *Mechanical Vibrations*, 6th ed., §2.6).

    Examples
    --------
    >>> import numpy as np
    >>> import vibrolab as vl
    >>> s = vl.System.from_matrices(1.0, 400.0, dofs=["x"])     # m = 1 kg, k = 400 N/m

    Equal rates of 4 N·s/m (ζ = 0.1): after one damped period x = x0 e^(−2 τd):

    >>> tau_d = 2 * np.pi / (20 * np.sqrt(0.99))
    >>> r = vl.simulate_nonlinear(s, np.array([0.0, tau_d]), initial_displacement={"x": 0.01},
    ...                           nonlinear_elements=[vl.BilinearDamper(on="x", rebound=4.0, jounce=4.0)])
    >>> round(float(r["x"][-1]), 6), round(float(0.01 * np.exp(-2 * tau_d)), 6)
    (0.005318, 0.005318)
    """

    rebound: float = 0.0
    jounce: float = 0.0
    kind = BILINEAR

    def parameters(self):
        return np.array([_pos(self.label(), "rebound", self.rebound, True), _pos(self.label(), "jounce", self.jounce, True)])


@dataclass(frozen=True)
class QuadraticDamper(NonlinearElement):
    """A quadratic (orifice) damper f = c2 ``abs(δ')`` δ'.

    Parameters
    ----------
    on, name, replace, dof_vector, base_vector : optional
        Where it acts, as for every nonlinear element (see :func:`simulate_nonlinear`): an
        element name, a dof, a pair of dofs, or explicit g and h; its output name; whether it
        replaces the linear element named ``on``.
    coefficient : float, optional
        c2, N·s²/m² (>= 0).

    Raises
    ------
    ParameterError
        From :func:`simulate_nonlinear`: a negative or non-finite parameter.
    ModelError
        From :func:`simulate_nonlinear`: an ``on`` that is neither an element nor a dof.

    Notes
    -----
    Orifice flow: the force grows with the square of the speed.  A free mass pushed by a
    constant F reaches v(t) = √(F/c2) tanh(t √(F c2)/m).

    Examples
    --------
    >>> import numpy as np
    >>> import vibrolab as vl
    >>> s = vl.System.from_matrices(1.0, 400.0, dofs=["x"])     # m = 1 kg, k = 400 N/m

    A free 1 kg mass pushed by 4 N against c2 = 1 N·s²/m²: v(1 s) = 2 tanh 2 m/s.

    >>> free = vl.System.from_matrices(1.0, 0.0, dofs=["x"])
    >>> r = vl.simulate_nonlinear(free, np.array([0.0, 1.0]), forces={"x": 4.0},
    ...                           nonlinear_elements=[vl.QuadraticDamper(on="x", coefficient=1.0)])
    >>> round(float(r.velocity[0, -1]), 5), round(float(2 * np.tanh(2.0)), 5)
    (1.92806, 1.92806)
    """

    coefficient: float = 0.0
    kind = QUADRATIC

    def parameters(self):
        return np.array([_pos(self.label(), "coefficient", self.coefficient, True)])


def _force_law(kind, par, d, dd):
    """numpy version of the force laws (for outputs and f0), same as ``_dopri.element_force``."""
    d = np.asarray(d, float)
    dd = np.asarray(dd, float)
    if kind == CUBIC:
        return par[0] * d + par[1] * d * d * d
    if kind == PIECEWISE:
        m = int(par[0])
        b, s = par[1 : 1 + m], par[1 + m :]
        edges = np.concatenate([[-np.inf], b, [np.inf]])
        f = np.zeros_like(d)
        for i in range(m + 1):
            lo, hi = edges[i], edges[i + 1]
            f += s[i] * (np.clip(d, max(lo, 0.0), max(hi, 0.0)) - max(lo, 0.0))  # positive side
            f -= s[i] * (min(hi, 0.0) - np.clip(d, min(lo, 0.0), min(hi, 0.0)))  # negative side
        return f
    if kind == GAP:
        k, gap, c, side = par
        if side < 0:
            return np.where(d + gap < 0, np.minimum(k * (d + gap) + c * dd, 0.0), 0.0)
        return np.where(d - gap > 0, np.maximum(k * (d - gap) + c * dd, 0.0), 0.0)
    if kind == FRICTION:
        return par[0] * np.tanh(dd / par[1])
    if kind == BILINEAR:
        return np.where(dd > 0, par[0] * dd, par[1] * dd)
    return par[0] * np.abs(dd) * dd


# ---------------------------------------------------------------------------- sources
def _source(value, t, what):
    """(code, params, table) for one input: an analytic shape, or samples on t."""
    from ._inputs import _sample

    if isinstance(value, exc.Excitation) and value.code != exc.CODE_SAMPLED:
        if isinstance(value, exc.Sweep) and not math.isfinite(value.duration):
            value = exc.resolve_duration(value, float(t[-1]))
        return value.code, value.params, None
    return exc.CODE_SAMPLED, np.zeros(0), _sample(value, t, what, n_time=t.size)


def simulate_nonlinear(system, time, *, nonlinear_elements=(), forces=None, base=None, initial_displacement=None,
                       initial_velocity=None, outputs=None, rtol=1e-9, atol=1e-12, max_steps=5_000_000,
                       max_step=None, hold="linear"):
    """Time response of a linear system plus nonlinear elements (adaptive Dormand–Prince 5(4)).

    Parameters
    ----------
    system : System
        The linear part.
    time : (n_time,) array_like
        Output times, s (increasing; need not be uniform).
    nonlinear_elements : sequence, optional
        :class:`CubicSpring`, :class:`PiecewiseLinearSpring`, :class:`Gap`,
        :class:`CoulombFriction`, :class:`BilinearDamper`, :class:`QuadraticDamper`.  With
        none, the exact linear solver is used.
    forces, base : dict, optional
        As in :func:`simulate`; shapes from :func:`parse_excitation` are evaluated exactly in
        compiled code, arrays and other callables are sampled on ``time`` and held
        piecewise-linear (base accelerations are not supported here: give displacement).
    initial_displacement, initial_velocity : dict or (n_dof,) array_like, optional
        ``{dof: value}``, m and m/s.  Default: rest.
    outputs : sequence of str, optional
        Element names (linear or nonlinear) give ``.deformation``/``.force``.
    rtol, atol : float, optional
        Local error tolerances (atol in SI units of the state).
    max_steps : int, optional
        Bound on the work: beyond it a :class:`SolverError` is raised.
    max_step : float, optional
        Largest step, s.
    hold : str, optional
        ``"linear"`` or ``"zoh"`` for sampled inputs.

    Returns
    -------
    TimeResponse

    Raises
    ------
    SolverError
        More than ``max_steps`` steps, or a step size that underflows.
    ParameterError
        Bad tolerances or element parameters.
    ModelError
        An element placed on an unknown name.

    Notes
    -----
    Dormand & Prince, "A family of embedded Runge–Kutta formulae", J. Comput. Appl. Math.
    6 (1980); Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*, §II.4–5
    (step control and dense output).  Each element force acts on δ = g·q + h·u; the
    generalised force on the dofs is −f g.  An element's ``on`` is the name of an element of
    the system (its g and h are used; ``replace=True`` removes that linear element so the
    nonlinear law takes its place), a dof label (δ = q, to ground), a pair ``(first, second)``
    of dofs (δ = q_second − q_first), or explicit ``dof_vector=``/``base_vector=``.

    Examples
    --------
    A hardening spring: from x0 = 10 mm the energy ½ k x0² + ¼ k3 x0⁴ = 0.03 J is conserved.

    >>> import numpy as np
    >>> import vibrolab as vl
    >>> s = vl.System.from_matrices(1.0, 400.0, dofs=["x"])
    >>> r = vl.simulate_nonlinear(s, np.linspace(0.0, 0.5, 501), initial_displacement={"x": 0.01},
    ...                           nonlinear_elements=[vl.CubicSpring(on="x", k3=4e6)])
    >>> round(float(abs(r.velocity[0]).max()), 4), round(0.06 ** 0.5, 4)
    (0.2449, 0.2449)
    """
    from ._inputs import _check_initial, check_time
    from .time import simulate
    from .time_response import TimeResponse

    elements = list(nonlinear_elements or ())
    for e in elements:
        if not isinstance(e, NonlinearElement):
            raise ModelError(f"nonlinear_elements: expected CubicSpring, Gap, ... objects, got {type(e).__name__}")
    if not elements:
        return simulate(system, time, forces=forces, base=base, initial_displacement=initial_displacement,
                        initial_velocity=initial_velocity, outputs=outputs, hold=hold)
    if hold != "linear":
        raise SignalError("simulate_nonlinear: sampled inputs are held piecewise-linear (hold='linear')")
    _check_tolerances(rtol, atol)
    t, _ = check_time(time, need_uniform=False)
    mats = _linear_part(system)
    els = _pack_elements(system, elements, mats)
    src = _pack_sources(system, t, forces, base)
    q0 = _check_initial(initial_displacement, system, "initial_displacement")
    v0 = _check_initial(initial_velocity, system, "initial_velocity")
    if max_step is None:
        h_max = float(np.min(np.diff(t))) if src.sampled else float(t[-1] - t[0])
    else:
        h_max = _pos("max_step", "value", max_step)
    if not isinstance(max_steps, (int, np.integer)) or max_steps < 1:
        raise ParameterError(f"max_steps: must be a positive integer, got {max_steps!r}")
    Y, stats = _integrate(system.n_dof, mats, els, src, t, np.concatenate([q0, v0]), rtol, atol, max_steps, h_max)
    n = system.n_dof
    Q = np.ascontiguousarray(Y[:, :n].T)
    V = np.ascontiguousarray(Y[:, n:].T)
    vals, U, W = _inputs_at(src, t, len(system.bases))
    Acc = _accelerations(mats, els, src, Q, V, vals, U, W)
    derived, units = _derived_outputs(system, els, outputs, t, Q, V, Acc, U, W)
    return TimeResponse(time=t, dofs=system.dofs, displacement=Q, velocity=V, acceleration=Acc, outputs=derived,
                        output_units=units, dof_kinds=system.dof_kinds, method="nonlinear", hold="linear",
                        model=system.name, info={**stats, "rtol": rtol, "atol": atol,
                                                 "nonlinear_elements": els.labels})


def _check_tolerances(rtol, atol) -> None:
    for name, v in [("rtol", rtol), ("atol", atol)]:
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ParameterError(f"{name}: must be a positive number, got {v!r}")
    if rtol < 1e-13:
        raise ParameterError(f"rtol: {rtol:g} is below what double precision can deliver (use >= 1e-13)")


def _linear_part(system) -> SimpleNamespace:
    """Dense M⁻¹, K, C, K_b, C_b (copies: the nonlinear elements take their linear parts out)."""
    n, nb = system.n_dof, len(system.bases)
    M = np.asarray(system.dense("mass_matrix"), float)
    try:
        Minv = np.linalg.inv(M)
    except np.linalg.LinAlgError:
        raise ModelError("the mass matrix is singular") from None
    return SimpleNamespace(Minv=Minv, K=np.array(system.dense("stiffness_matrix"), float),
                           C=np.array(system.dense("damping_matrix"), float),
                           Kb=np.array(system.base_stiffness, float).reshape(n, nb),
                           Cb=np.array(system.base_damping, float).reshape(n, nb))


def _pack_elements(system, elements, mats) -> SimpleNamespace:
    """Arrays of the element laws for the compiled right-hand side; a replaced linear element
    is taken out of K/C (and K_b/C_b) once."""
    n, nb = system.n_dof, len(system.bases)
    kinds, pars, gs, hs, f0s, labels = [], [], [], [], [], []
    replaced = set()
    for e in elements:
        g, h, linear = e.vectors(system)
        for el in linear:
            if (el.name, el.kind) in replaced:
                continue
            replaced.add((el.name, el.kind))
            if el.kind == "spring":
                mats.K -= el.value * np.outer(g, g)
                mats.Kb += el.value * np.outer(g, h)
            else:
                mats.C -= el.value * np.outer(g, g)
                mats.Cb += el.value * np.outer(g, h)
        p = e.parameters()
        kinds.append(e.kind)
        pars.append(p)
        gs.append(g)
        hs.append(h)
        f0s.append(float(_force_law(e.kind, p, 0.0, 0.0)))
        labels.append(e.label())
    e_par = np.zeros((len(pars), max(len(p) for p in pars)))
    for i, p in enumerate(pars):
        e_par[i, : len(p)] = p
    n_switch = int(sum(int(p[0]) if k == PIECEWISE else (1 if k in (GAP, BILINEAR) else 0) for k, p in zip(kinds, pars)))
    return SimpleNamespace(kinds=kinds, pars=pars, labels=labels, f0s=f0s, e_par=e_par,
                           e_kind=np.array(kinds, dtype=np.int64), e_g=np.array(gs, float).reshape(len(gs), n),
                           e_h=np.array(hs, float).reshape(len(hs), nb), e_f0=np.array(f0s, float), n_switch=n_switch)


def _pack_sources(system, t, forces, base) -> SimpleNamespace:
    """The input sources (compiled shapes or sampled tables), the force channels that map them
    onto dofs, and the source of each base."""
    n, nb = system.n_dof, len(system.bases)
    src_code, src_par, src_tab, ch_src, ch_vec = [], [], [], [], []
    sampled = False

    def add_source(value, what):
        nonlocal sampled
        code, par, tab = _source(value, t, what)
        sampled |= tab is not None
        src_code.append(code)
        src_par.append(par)
        src_tab.append(tab if tab is not None else np.zeros(t.size))
        return len(src_code) - 1

    def add_channel(i, value, what):
        ch_src.append(add_source(value, what))
        v = np.zeros(n)
        v[i] = 1.0
        ch_vec.append(v)

    if isinstance(forces, dict):
        for label, value in forces.items():
            add_channel(system.dof_index(str(label), where="forces"), value, f"forces[{label!r}]")
    elif forces is not None:
        arr = np.asarray(forces, float)
        if arr.ndim == 1 and n == 1:
            arr = arr[None, :]
        if arr.shape != (n, t.size):
            raise SignalError(f"forces: array has shape {arr.shape}, expected ({n}, {t.size})")
        for i in range(n):
            add_channel(i, arr[i], f"forces[{system.dofs[i]!r}]")
    base_src = -np.ones(max(nb, 0), dtype=np.int64)
    for name, value in (base or {}).items():
        j = system.base_index(str(name), where="base")
        if isinstance(value, dict):
            if "acceleration" in value or set(value) - {"displacement"}:
                raise SignalError(f"base[{name!r}]: the nonlinear integrator takes base displacement only")
            value = value["displacement"]
        if isinstance(value, exc.BaseAcceleration):
            raise SignalError(f"base[{name!r}]: the nonlinear integrator takes base displacement only")
        base_src[j] = add_source(value, f"base[{name!r}]")
    ns = len(src_code)
    sp = np.zeros((max(ns, 1), max([len(p) for p in src_par] + [1])))
    for i, p in enumerate(src_par):
        sp[i, : len(p)] = p
    st = np.zeros((max(ns, 1), t.size))
    for i, tab in enumerate(src_tab):
        st[i] = tab
    return SimpleNamespace(codes=src_code, sc=np.array(src_code, dtype=np.int64), sp=sp, st=st, ch_src=ch_src,
                           chs=np.array(ch_src, dtype=np.int64), chv=np.array(ch_vec, float).reshape(len(ch_vec), n),
                           base_src=base_src, sampled=sampled)


def _integrate(n, mats, els, src, t, y0, rtol, atol, max_steps, h_max):
    """Run the compiled Dormand–Prince integrator; (Y (n_t, 2n), step statistics)."""
    from ._dopri import get_integrator, tableau, workspace

    integrate = get_integrator()
    TC, TA, TB, TE, TP = tableau()
    Y = np.empty((t.size, 2 * n))
    work, stages = workspace(n, len(src.codes), mats.Kb.shape[1], els.n_switch)
    status, n_steps, n_rej, nfev, t_reached = integrate(
        n, mats.Minv, mats.K, mats.C, src.sc, src.sp, src.st, t, src.chs, src.chv, src.base_src, mats.Kb, mats.Cb,
        els.e_kind, els.e_par, els.e_g, els.e_h, els.e_f0, y0, t,
        float(rtol), float(atol), int(max_steps), h_max, TC, TA, TB, TE, TP, els.n_switch, Y, work, stages)
    if status == 1:
        raise SolverError(
            f"nonlinear integrator: max_steps = {max_steps} reached at t = {t_reached:.6g} s of {t[-1]:.6g} s "
            f"(rtol = {rtol:g}); raise max_steps, loosen rtol, or check for a very stiff contact")
    if status == 2:
        raise SolverError(
            f"nonlinear integrator: step size underflow at t = {t_reached:.6g} s (rtol = {rtol:g}, atol = {atol:g}): "
            "the tolerance cannot be met (a discontinuous or unstable model?)")
    if not np.all(np.isfinite(Y)):
        raise SolverError("nonlinear integrator: the response overflowed (an unstable model or input)")
    return Y, {"n_steps": int(n_steps), "n_rejected": int(n_rej), "n_function_evaluations": int(nfev)}


def _inputs_at(src, t, nb):
    """Source values, base displacements U and rates W at the output times (exact for shapes,
    the samples themselves otherwise; a sampled rate is the right limit of its slope)."""
    from ._dopri import eval_sources

    ns = len(src.codes)
    vals = np.zeros((ns, t.size))
    rates = np.zeros((ns, t.size))
    if ns:
        need_rate = np.zeros(ns, dtype=np.int64)
        need_rate[src.base_src[src.base_src >= 0]] = 1
        eval_sources(src.sc, src.sp, src.st, t, t, vals, rates, need_rate)
    U = np.zeros((nb, t.size))
    W = np.zeros((nb, t.size))
    for j in range(nb):
        s_ = src.base_src[j]
        if s_ >= 0:
            U[j], W[j] = vals[s_], rates[s_]
            if src.codes[s_] == exc.CODE_SAMPLED:
                slope = np.diff(src.st[s_]) / np.diff(t)
                W[j, :-1] = slope
                W[j, -1] = slope[-1]
    return vals, U, W


def _element_motion(els, i, Q, V, U, W):
    nb = U.shape[0]
    d = els.e_g[i] @ Q + (els.e_h[i] @ U if nb else 0.0)
    dd = els.e_g[i] @ V + (els.e_h[i] @ W if nb else 0.0)
    return d, dd


def _accelerations(mats, els, src, Q, V, vals, U, W):
    """q'' = M⁻¹ (F + K_b u + C_b u' − K q − C q' − Σ g (f(δ, δ') − f(0, 0))) at the output points."""
    G = -(mats.K @ Q) - (mats.C @ V)
    for c, s_ in enumerate(src.ch_src):
        G += np.outer(src.chv[c], vals[s_])
    if U.shape[0]:
        G += mats.Kb @ U + mats.Cb @ W
    for i in range(len(els.kinds)):
        d, dd = _element_motion(els, i, Q, V, U, W)
        G -= np.outer(els.e_g[i], _force_law(els.kinds[i], els.pars[i], d, dd) - els.f0s[i])
    return mats.Minv @ G


def _derived_outputs(system, els, outputs, t, Q, V, Acc, U, W):
    """Nonlinear element deformation/rate/force by label; every other name as in the linear path."""
    from ._outputs import output_rows

    derived, units = {}, {}
    nl_by_label = {lab: i for i, lab in enumerate(els.labels)}
    linear_names = []
    for name in list(outputs or []):
        base_name, _, what = str(name).rpartition(".")
        key, q = (name, None) if name in nl_by_label else (base_name, what)
        if key in nl_by_label and (q is None or q in _ELEMENT_OUTPUTS):
            i = nl_by_label[key]
            d, dd = _element_motion(els, i, Q, V, U, W)
            vals = {"deformation": d, "deformation_rate": dd,
                    "force": _force_law(els.kinds[i], els.pars[i], d, dd) - els.f0s[i]}
            for qq in ([q] if q else ["deformation", "force"]):
                derived[f"{key}.{qq}"] = np.asarray(vals[qq], float)
                units[f"{key}.{qq}"] = {"deformation": "m", "deformation_rate": "m/s", "force": "N"}[qq]
        else:
            linear_names.append(name)
    for r in output_rows(system, linear_names):
        y = np.zeros(t.size)
        for R, arr in ((r.rq, Q), (r.rv, V), (r.ra, Acc)) + (((r.ru, U), (r.rw, W)) if U.shape[0] else ()):
            if R is not None:
                y += R @ arr
        derived[r.name] = y
        units[r.name] = r.unit
    return derived, units


#: ``analysis.time.simulate`` reaches this solver through the elements it is given, so that
#: module never imports this one (this one builds on it).
NonlinearElement.solver = staticmethod(simulate_nonlinear)
