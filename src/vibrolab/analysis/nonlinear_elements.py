"""Nonlinear elements of :func:`~vibrolab.analysis.nonlinear.simulate_nonlinear`: where each
acts and its force law.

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
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._docs import fill_doc
from ..exceptions import ModelError, ParameterError

#: where an element acts: the same for every element
WHERE_DOC = """on, name, replace, dof_vector, base_vector : optional
    Where it acts, as for every nonlinear element (see :func:`simulate_nonlinear`): an
    element name, a dof, a pair of dofs, or explicit g and h; its output name; whether it
    replaces the linear element named ``on``."""

#: what simulate_nonlinear raises for an element's bad parameter or place
RAISES_DOC = """Raises
------
ParameterError
    From :func:`simulate_nonlinear`: a negative or non-finite parameter.
ModelError
    From :func:`simulate_nonlinear`: an ``on`` that is neither an element nor a dof."""

#: the system of the examples: m = 1 kg, k = 400 N/m (ωn = 20 rad/s)
SETUP_DOC = """>>> import numpy as np
>>> import vibrolab as vl
>>> s = vl.System.from_matrices(1.0, 400.0, dofs=["x"])     # m = 1 kg, k = 400 N/m"""

_fill = fill_doc(
    element_where=WHERE_DOC,
    element_raises=RAISES_DOC,
    element_setup=SETUP_DOC,
)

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

    #: the solver ``analysis.time.simulate`` hands these elements to; set by
    #: :mod:`vibrolab.analysis.nonlinear` (which imports this module) to its ``simulate_nonlinear``
    solver = None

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


@_fill
@dataclass(frozen=True)
class CubicSpring(NonlinearElement):
    """A Duffing spring f = k1 δ + k3 δ³ (k1 adds to any linear spring already there).

    Parameters
    ----------
    %(element_where)s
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
    %(element_setup)s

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


@_fill
@dataclass(frozen=True)
class PiecewiseLinearSpring(NonlinearElement):
    """A piecewise-linear spring: slope ``stiffnesses[i]`` between ``breakpoints[i-1]`` and ``breakpoints[i]``.

    Parameters
    ----------
    %(element_where)s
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
    %(element_setup)s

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


@_fill
@dataclass(frozen=True)
class Gap(NonlinearElement):
    """A unilateral contact of stiffness k (and contact damping c) that closes past a gap.

    Parameters
    ----------
    %(element_where)s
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

    %(element_raises)s

    Notes
    -----
    The contact never pulls: f = k (δ − gap) + c δ' while closed (extension), 0 when open,
    taken relative to its value at δ = 0.

    Examples
    --------
    %(element_setup)s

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


@_fill
@dataclass(frozen=True)
class CoulombFriction(NonlinearElement):
    """Coulomb (dry) friction of level F, smoothed: f = F tanh(δ'/v_s).

    Parameters
    ----------
    %(element_where)s
    force : float
        Friction force F, N (>= 0).
    smoothing_velocity : float, optional
        v_s, m/s (> 0, default 1 mm/s): the law is smoothed over speeds of about v_s.

    %(element_raises)s

    Notes
    -----
    The free vibration of an SDOF with Coulomb friction decays linearly, by 4F/k per cycle
    (Rao, *Mechanical Vibrations*, 6th ed., §2.9).

    Examples
    --------
    %(element_setup)s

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


@_fill
@dataclass(frozen=True)
class BilinearDamper(NonlinearElement):
    """A damper with different rates in extension (rebound) and compression (jounce).

    Parameters
    ----------
    %(element_where)s
    rebound : float, optional
        c_rebound, N·s/m (>= 0), for δ' > 0.
    jounce : float, optional
        c_jounce, N·s/m (>= 0), for δ' < 0.

    %(element_raises)s

    Notes
    -----
    f = c_rebound δ' for δ' > 0, c_jounce δ' otherwise (vehicle dampers are usually stiffer
    in rebound).  Equal rates make it a linear damper, whose free decay over one damped
    period is e^(−ζωn τd) (Rao, *Mechanical Vibrations*, 6th ed., §2.6).

    Examples
    --------
    %(element_setup)s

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


@_fill
@dataclass(frozen=True)
class QuadraticDamper(NonlinearElement):
    """A quadratic (orifice) damper f = c2 ``abs(δ')`` δ'.

    Parameters
    ----------
    %(element_where)s
    coefficient : float, optional
        c2, N·s²/m² (>= 0).

    %(element_raises)s

    Notes
    -----
    Orifice flow: the force grows with the square of the speed.  A free mass pushed by a
    constant F reaches v(t) = √(F/c2) tanh(t √(F c2)/m).

    Examples
    --------
    %(element_setup)s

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
