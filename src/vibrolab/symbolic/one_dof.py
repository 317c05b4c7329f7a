"""The energy method for one coordinate, as the course writes it.

For a conservative system T + V = const, so (Rao, *Mechanical Vibrations*, 5th ed., §2.2
"conservation of energy" and §2.5 "Rayleigh's energy method"; Inman, *Engineering
Vibration*, 4th ed., §1.4 "Modeling and energy methods")::

    d/dt (T + V) = 0  →  (m_eq q̈ + k_eq q) q̇ = 0  →  divide by q̇  →  m_eq q̈ + k_eq q = 0
    ω_n = √(k_eq / m_eq)

With viscous damping the energy decays at the rate of twice Rayleigh's dissipation function,
d/dt (T + V) = −2D (D = ½ c q̇²; Meirovitch, *Fundamentals of Vibrations*, Rayleigh's
dissipation function), which adds c_eq q̇.  The coordinate may be an angle (pendulum,
torsional disc, pulley); when gravity enters, the static deflection cancels against the
weight at the equilibrium ∂V/∂q = 0 (vertical spring–mass, Rao §2.2, "equation of motion of
a spring–mass system in vertical position").  A nonlinear equation (pendulum at large angle)
is linearised about the equilibrium (:func:`.taylor.linearize`).

Course examples: :func:`pendulum`, :func:`torsional_disc`, :func:`mass_pulley`,
:func:`vertical_spring_mass`; :func:`energy_method` for your own T and V.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .._fields import in_hz
from ..exceptions import ModelError


@dataclass(frozen=True, eq=False)
class EnergyMethod:
    """One-coordinate energy-method derivation (SymPy objects) and its result."""

    name: str
    coordinate: object  # q(t)
    kinetic_energy: object
    potential_energy: object
    dissipation: object
    energy_rate: object  # Eq(d/dt(T + V), −2D), expanded
    divided: object  # Eq(..., 0): the balance divided by q̇ (before the static condition)
    static_equilibrium: object  # Eq(δ_st, …) or None
    nonlinear_equation: object  # Eq(..., 0) after the static condition (None if linear)
    equation: object  # Eq(m_eq q̈ + c_eq q̇ + k_eq (q − q₀), 0)
    equilibrium: object  # q₀
    equivalent_mass: object
    equivalent_damping: object
    equivalent_stiffness: object
    natural_frequency: object  # √(k_eq/m_eq) (rad/s when numbers are substituted)
    substitutions: dict = field(default_factory=dict)
    source: str = ""
    display: object = None  # energy.Coordinate for printing

    @property
    def is_linear(self) -> bool:
        return self.nonlinear_equation is None

    @property
    def damping_ratio(self):
        """ζ = c_eq / (2 √(k_eq m_eq))."""
        import sympy as sp

        return sp.simplify(self.equivalent_damping / (2 * sp.sqrt(self.equivalent_stiffness * self.equivalent_mass)))

    def _value(self, expr):
        import sympy as sp

        e = sp.sympify(expr).subs(self.substitutions)
        if e.free_symbols:
            return None
        v = complex(sp.N(e))
        return v.real if abs(v.imag) <= 1e-12 * max(abs(v), 1e-300) else v

    @property
    def is_stable(self):
        """True when k_eq/m_eq > 0, False when < 0 (an unstable equilibrium), None when
        k_eq = 0 (no restoring force: a rigid-body motion) or undecidable."""
        if self.equivalent_stiffness == 0:
            return None
        k = self._value(self.equivalent_stiffness)
        m = self._value(self.equivalent_mass)
        if k is None or m is None or isinstance(k, complex):
            import sympy as sp

            ratio = sp.simplify(self.equivalent_stiffness / self.equivalent_mass)
            return True if ratio.is_positive else (False if ratio.is_nonpositive else None)
        return bool(k / m > 0)

    @property
    def natural_frequency_value(self):
        """ω_n in rad/s at the substituted values; None if a symbol has no value or the
        equilibrium is unstable (k_eq/m_eq ≤ 0)."""
        if self.equivalent_stiffness == 0:
            return 0.0
        v = self._value(self.natural_frequency)
        if v is None or isinstance(v, complex) or not math.isfinite(v) or v <= 0:
            return None
        return float(v)

    natural_frequency_hz = in_hz("natural_frequency_value", "f_n = ω_n / 2π (Hz) at the substituted values, or None.")

    @property
    def divergence_rate(self):
        """λ = √(−k_eq/m_eq) (1/s) of an *unstable* equilibrium, else None.

        m_eq q̈ + k_eq q = 0 with k_eq/m_eq < 0 has the real roots ±λ: a small disturbance grows
        as e^{λt} (no oscillation, so no natural frequency; Inman, Engineering Vibration, 4th
        ed., §1.8, stability; the inverted pendulum λ = √(g/L))."""
        import sympy as sp

        if self.is_stable is not False:
            return None
        return sp.simplify(sp.sqrt(-self.equivalent_stiffness / self.equivalent_mass))

    @property
    def divergence_rate_value(self):
        """λ in 1/s at the substituted values; None when stable or a symbol has no value."""
        lam = self.divergence_rate
        v = None if lam is None else self._value(lam)
        return None if v is None or isinstance(v, complex) or not math.isfinite(v) else float(v)

    def to_text(self) -> str:
        from .render import energy_text

        return energy_text(self)

    def to_latex(self) -> str:
        from .render import energy_latex

        return energy_latex(self)

    def summary(self) -> str:
        return self.to_text()

    def to_dict(self) -> dict:
        from .render import energy_dict

        return energy_dict(self)

    def __repr__(self) -> str:
        return f"EnergyMethod(name={self.name!r}, equation={self.equation})"


def energy_method(kinetic_energy, potential_energy, coordinate, *, dissipation=0, equilibrium=0,
                  static_deflection=None, substitutions=None, name="", source="", display=None) -> EnergyMethod:
    """The course's energy method for one coordinate ``q = coordinate`` (a SymPy q(t)).

    ``static_deflection``: a symbol (δ_st) fixed by the static equilibrium
    ∂V/∂q = 0 at q = ``equilibrium`` — the weight cancels against the spring's static force.
    ``substitutions`` maps symbols to SI values for the numeric natural frequency.
    """
    import sympy as sp

    from .energy import Coordinate
    from .taylor import linearize

    q = coordinate
    if not (isinstance(q, sp.core.function.AppliedUndef) and len(q.args) == 1):
        raise ModelError(f"energy method: the coordinate must be a function of time such as x(t), got {q!r}")
    t = q.args[0]
    qd, qdd = q.diff(t), q.diff(t, 2)
    T, V, D = (sp.sympify(x) for x in (kinetic_energy, potential_energy, dissipation))
    rate = sp.expand(sp.diff(T + V, t))
    balance = sp.expand(rate + 2 * D)
    if balance == 0:
        raise ModelError(f"energy method ({name or 'system'}): T + V does not depend on the motion")
    a2, a1, a0 = sp.Dummy("qdd"), sp.Dummy("qd"), sp.Dummy("q")
    rep = {qdd: a2, qd: a1}
    e = balance.xreplace(rep).xreplace({q: a0})
    if sp.expand(e.subs(a1, 0)) != 0:
        raise ModelError(f"energy method ({name or 'system'}): d/dt(T + V) has terms without {qd}; "
                         "the energy method needs a conservative (or viscously damped) system")
    back = {a2: qdd, a1: qd, a0: q}
    divided_expr = sp.expand(sp.expand(e / a1).xreplace(back))
    divided = sp.Eq(divided_expr, 0)
    static = None
    reduced = divided_expr
    if static_deflection is not None:
        condition = sp.diff(V, q).subs(q, equilibrium)
        sol = sp.solve(sp.Eq(condition, 0), static_deflection)
        if not sol:
            raise ModelError(f"energy method ({name}): no static deflection {static_deflection} makes q = {equilibrium} an equilibrium")
        static = sp.Eq(static_deflection, sol[0])
        reduced = sp.expand(divided_expr.subs(static_deflection, sol[0]))
    m_eq, c_eq, k_eq, constant = linearize(reduced, q, about=equilibrium)
    if constant != 0:
        raise ModelError(f"energy method ({name or 'system'}): {q} = {equilibrium} is not an equilibrium "
                         f"(∂V/∂q there is {constant}, not 0)")
    # kept collected, as the course writes it: (J + m r²) θ̈ + k r² θ = 0
    linear = m_eq * qdd + c_eq * qd + k_eq * (q - equilibrium)
    nonlinear = None if sp.simplify(reduced - linear) == 0 else sp.Eq(reduced, 0)
    wn = sp.simplify(sp.sqrt(k_eq / m_eq))
    if display is None:
        fname = type(q).__name__
        letter, _, sub = fname.partition("_")
        display = Coordinate(fname, q, letter, sub)
    return EnergyMethod(
        name=name, coordinate=q, kinetic_energy=T, potential_energy=V, dissipation=D,
        energy_rate=sp.Eq(rate, sp.expand(-2 * D)), divided=divided, static_equilibrium=static,
        nonlinear_equation=nonlinear, equation=sp.Eq(linear, 0), equilibrium=equilibrium,
        equivalent_mass=m_eq, equivalent_damping=c_eq, equivalent_stiffness=k_eq, natural_frequency=wn,
        substitutions=dict(substitutions or {}), source=source, display=display,
    )


def energy_method_for_model(model) -> EnergyMethod:
    """The energy method on a one-dof :class:`~vibrolab.symbolic.energy.SymbolicModel`
    (free vibration: forces and base motions set to zero)."""
    import sympy as sp

    if len(model.coordinates) != 1:
        raise ModelError(f"model {model.system.name!r}: the energy method of one coordinate needs a 1-dof model, "
                         f"this one has {len(model.coordinates)} dofs (use method='lagrange')")
    pend = dict(model.system.metadata.get("pendulum") or {})
    if pend:  # the library's pendulum: derive it from first principles, large angle and all
        try:
            m, L, g = float(pend["mass_kg"]), float(pend["length_m"]), float(pend["gravity_m_s2"])
        except (KeyError, TypeError, ValueError):
            m = L = g = None
        M = float(model.system.dense("mass_matrix")[0, 0])
        K = float(model.system.dense("stiffness_matrix")[0, 0])
        if m and L and g and math.isclose(M, m * L * L, rel_tol=1e-12) and math.isclose(K, m * g * L, rel_tol=1e-12):
            return pendulum(mass=m, length=L, gravity=g, coordinate=model.coordinates[0].function,
                            display=model.coordinates[0])
    zero_u = {x: 0 for x in model.u + model.ud}
    T = model.to_time(model.kinetic_energy())
    V = model.to_time(sp.expand(model.potential_energy().subs(zero_u)))
    D = model.to_time(sp.expand(model.dissipation().subs(zero_u)))
    return energy_method(T, V, model.coordinates[0].function, dissipation=D,
                         substitutions=dict(model.symbols.values), name=model.system.name,
                         source="Rao, Mechanical Vibrations, 5th ed., §2.2 and §2.5 (energy method)",
                         display=model.coordinates[0])


# ---------------------------------------------------------------------- course examples
def _course_symbols(*pairs):
    """Positive symbols for (name, value-or-None) pairs, and the substitutions given."""
    import sympy as sp

    syms, subs = [], {}
    for name, value in pairs:
        s = sp.Symbol(name, positive=True)
        syms.append(s)
        if value is not None:
            v = float(value)
            if not math.isfinite(v) or v <= 0:
                raise ModelError(f"{name}: must be a positive number, got {value!r}")
            subs[s] = v
    return syms, subs


def pendulum(*, about=0, mass=None, length=None, gravity=None, coordinate=None, display=None) -> EnergyMethod:
    """Simple pendulum, mass m on a massless rod of length L, angle θ from the vertical.

    T = ½ m L² θ̇², V = m g L (1 − cos θ) → m L² θ̈ + m g L sin θ = 0, linearised about
    θ = 0: m L² θ̈ + m g L θ = 0, ω_n = √(g/L) (Rao, 5th ed., §2.2 simple pendulum;
    Inman, 4th ed., §1.4).
    """
    import sympy as sp

    t = sp.Symbol("t")
    th = sp.Function("theta", real=True)(t) if coordinate is None else coordinate
    t = th.args[0]
    (m, L, g), subs = _course_symbols(("m", mass), ("L", length), ("g", gravity))
    T = sp.Rational(1, 2) * m * L**2 * th.diff(t) ** 2
    V = m * g * L * (1 - sp.cos(th))
    where = "hanging" if about == 0 else f"about θ = {about}"
    return energy_method(T, V, th, equilibrium=about, substitutions=subs, name=f"simple pendulum ({where})",
                         source="Rao, Mechanical Vibrations, 5th ed., §2.2 (simple pendulum); Inman, Engineering Vibration, §1.4",
                         display=display)


def torsional_disc(*, inertia=None, stiffness=None) -> EnergyMethod:
    """Disc of polar mass moment of inertia J on a shaft of torsional stiffness k_t
    (k_t = G I₀ / l): T = ½ J θ̇², V = ½ k_t θ² → J θ̈ + k_t θ = 0, ω_n = √(k_t/J)
    (Rao, 5th ed., §2.3 "Free vibration of an undamped torsional system")."""
    import sympy as sp

    t = sp.Symbol("t")
    th = sp.Function("theta", real=True)(t)
    (J, kt), subs = _course_symbols(("J", inertia), ("k_t", stiffness))
    T = sp.Rational(1, 2) * J * th.diff(t) ** 2
    V = sp.Rational(1, 2) * kt * th**2
    return energy_method(T, V, th, substitutions=subs, name="torsional disc on a shaft",
                         source="Rao, Mechanical Vibrations, 5th ed., §2.3 (torsional system)")


def mass_pulley(*, coordinate="theta", mass=None, inertia=None, radius=None, stiffness=None, gravity=None) -> EnergyMethod:
    """Mass m hanging from a cord wound on a pulley (inertia J about its fixed axle,
    radius r); a spring k ties the mass to the floor.  No slip: x = r θ.

    With x measured down from static equilibrium and δ_st the spring's static deflection::

        T = ½ J θ̇² + ½ m (r θ̇)²,   V = ½ k (δ_st + r θ)² − m g r θ

    the static equilibrium gives k δ_st = m g, and (J + m r²) θ̈ + k r² θ = 0, so
    ω_n = √(k r² / (J + m r²)); in x: (m + J/r²) ẍ + k x = 0 — the same ω_n.
    This is the pulley example of the energy method (Rao, 5th ed., §2.5 Rayleigh's energy
    method, where the pulley's inertia adds to the mass; Inman, §1.4); vibrolab documents
    the variant with the spring on the mass (docs/eom.md).
    """
    import sympy as sp

    if coordinate not in ("theta", "x"):
        raise ModelError(f"mass_pulley: coordinate must be 'theta' or 'x', got {coordinate!r}")
    t = sp.Symbol("t")
    (m, J, r, k, g), subs = _course_symbols(("m", mass), ("J", inertia), ("r", radius), ("k", stiffness), ("g", gravity))
    dst = sp.Symbol("delta_st", positive=True)
    if coordinate == "theta":
        q = sp.Function("theta", real=True)(t)
        x, xd = r * q, r * q.diff(t)
        T = sp.Rational(1, 2) * J * q.diff(t) ** 2 + sp.Rational(1, 2) * m * xd**2
    else:
        q = sp.Function("x", real=True)(t)
        x, xd = q, q.diff(t)
        T = sp.Rational(1, 2) * J * (xd / r) ** 2 + sp.Rational(1, 2) * m * xd**2
    V = sp.Rational(1, 2) * k * (dst + x) ** 2 - m * g * x
    if {m, k, g} <= set(subs):
        subs[dst] = subs[m] * subs[g] / subs[k]
    return energy_method(T, V, q, static_deflection=dst, substitutions=subs,
                         name=f"mass–pulley with a spring on the mass (x = r θ, coordinate {coordinate})",
                         source="Rao, Mechanical Vibrations, 5th ed., §2.5 (Rayleigh's energy method); Inman, §1.4")


def vertical_spring_mass(*, mass=None, stiffness=None, gravity=None) -> EnergyMethod:
    """Mass m hanging on a spring k; x measured down from the static equilibrium, δ_st the
    static stretch: T = ½ m ẋ², V = ½ k (δ_st + x)² − m g x.  ∂V/∂x = 0 at x = 0 gives
    k δ_st = m g, so the weight cancels: m ẍ + k x = 0, ω_n = √(k/m) = √(g/δ_st)
    (Rao, 5th ed., §2.2, spring–mass system in vertical position)."""
    import sympy as sp

    t = sp.Symbol("t")
    x = sp.Function("x", real=True)(t)
    (m, k, g), subs = _course_symbols(("m", mass), ("k", stiffness), ("g", gravity))
    dst = sp.Symbol("delta_st", positive=True)
    T = sp.Rational(1, 2) * m * x.diff(t) ** 2
    V = sp.Rational(1, 2) * k * (dst + x) ** 2 - m * g * x
    if {m, k, g} <= set(subs):
        subs[dst] = subs[m] * subs[g] / subs[k]
    return energy_method(T, V, x, static_deflection=dst, substitutions=subs, name="vertical spring–mass with gravity",
                         source="Rao, Mechanical Vibrations, 5th ed., §2.2 (spring–mass in vertical position)")


#: Course examples by name (for ``vibrolab eom --example NAME``).
EXAMPLES = {
    "pendulum": pendulum,
    "torsional-disc": torsional_disc,
    "mass-pulley": mass_pulley,
    "vertical-spring-mass": vertical_spring_mass,
}


def __getattr__(name):
    """``course_example`` moved to :mod:`vibrolab.symbolic.examples`; the old import path works."""
    if name == "course_example":
        from .examples import course_example

        return course_example
    raise AttributeError(f"module 'vibrolab.symbolic.one_dof' has no attribute {name!r}")
