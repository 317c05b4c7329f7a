"""``equations_of_motion(system)``: the symbolic EOM of a lumped model, with the working.

Three routes, one result (Rao, *Mechanical Vibrations*, 6th ed., §6.3 Newton's second law,
§6.7 Lagrange's equations; §2.2.2 and §2.5 for the energy method of one coordinate):

* ``"newton"``   — the free-body diagram of each mass (:mod:`.newton`);
* ``"lagrange"`` — T, V, D and Lagrange's equations (:mod:`.lagrange`);
* ``"energy"``   — for one coordinate the course's d/dt(T + V) = 0 (:mod:`.one_dof`), for
  more coordinates Lagrange's equations (the energy method generalised).

All give M q̈ + C q̇ + K q = f(t) with f = F(t) + K_b u(t) + C_b u̇(t), and
:meth:`EquationsOfMotion.numeric` evaluates M, C, K at the model's parameter values — the
same numbers the assembled :class:`~vibrolab.model.system.System` simulates.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..exceptions import ModelError

METHODS = ("lagrange", "newton", "energy")


@dataclass(frozen=True, eq=False)
class EquationsOfMotion:
    """Symbolic equations of motion of a System (SymPy objects) and their derivation.

    ``equations`` are SymPy ``Eq`` per coordinate in the standard form
    (M q̈ + C q̇ + K q)_i = f_i(t).  ``derivation`` holds the method's working: the
    free-body equations (Newton), the Lagrange terms per coordinate, or the energy-method
    steps.  ``substitutions`` maps every parameter symbol to its SI value.
    """

    name: str
    method: str
    dofs: tuple
    coordinates: tuple  # q_i(t), SymPy applied functions
    bases: tuple
    base_motions: tuple  # u_b(t)
    forces: tuple  # F_i(t) (0 where no force is applied)
    kinetic_energy: object
    potential_energy: object
    dissipation: object
    mass_matrix: object
    damping_matrix: object
    stiffness_matrix: object
    base_stiffness: object
    base_damping: object
    forcing: object
    equations: tuple
    derivation: tuple  # method-specific working (see class docstring)
    substitutions: dict
    sources: dict = field(default_factory=dict)  # symbol -> parameter name
    units: dict = field(default_factory=dict)  # symbol -> SI unit
    notes: tuple = ()
    energy_method: object = None  # EnergyMethod for a one-coordinate model
    time: object = None  # the SymPy symbol t
    _model: object = None

    # ------------------------------------------------------------------ numbers
    def numeric(self):
        """(M, C, K) as float arrays at the parameter values (SI)."""
        from .energy import _evaluate

        t = self._model.symbols
        return (_evaluate(self.mass_matrix, t), _evaluate(self.damping_matrix, t), _evaluate(self.stiffness_matrix, t))

    def numeric_base(self):
        """(K_b, C_b) as float arrays, shape (n_dof, n_base)."""
        from .energy import _evaluate

        t = self._model.symbols
        return _evaluate(self.base_stiffness, t), _evaluate(self.base_damping, t)

    @property
    def coordinate_display(self) -> tuple:
        return tuple(c.display_name() for c in self._model.coordinates)

    # ------------------------------------------------------------------ output
    def to_text(self, brief: bool = False) -> str:
        """Plain text: energies, the method's working, the standard form, M, C, K, f and the
        parameter table (``brief``: energies, equations and parameters only)."""
        from .render import eom_text

        return eom_text(self, brief=brief)

    def to_latex(self) -> str:
        from .render import eom_latex

        return eom_latex(self)

    def summary(self) -> str:
        return self.to_text()

    def equation_lines(self) -> tuple[list[str], list[str]]:
        """The standard-form equations one per coordinate, in the course's order
        (q̈, q̇, q terms = f): (LaTeX strings, one-line plain strings) — for reports."""
        from .render import eom_lines

        return eom_lines(self)

    def to_dict(self) -> dict:
        from .render import eom_dict

        return eom_dict(self)

    def __repr__(self) -> str:
        return f"EquationsOfMotion(name={self.name!r}, method={self.method!r}, dofs={list(self.dofs)})"


def equations_of_motion(system, method: str = "lagrange", *, forces="all") -> EquationsOfMotion:
    """Derive the equations of motion of a lumped model symbolically (SymPy).

    Parameters
    ----------
    system : System
        Any lumped model (builder, model file or library); at most
        ``vibrolab.symbolic.energy.MAX_SYMBOLIC_DOFS`` dofs.
    method : str, optional
        ``"lagrange"`` (default), ``"newton"`` or ``"energy"``.
    forces : str or sequence of str, optional
        ``"all"`` (a force or moment F_i(t) on every dof), ``()`` for none, or dof labels.

    Returns
    -------
    EquationsOfMotion
        Symbolic ``mass_matrix``, ``damping_matrix``, ``stiffness_matrix`` (SymPy matrices in
        the element names), ``kinetic_energy``, ``potential_energy``, ``dissipation``, the
        equations; ``numeric()`` gives (M, C, K) with the model's values; ``to_text()``,
        ``to_latex()``.

    Raises
    ------
    ModelError
        Too many dofs, an unknown method or force dof.

    Notes
    -----
    Lagrange's equations d/dt(∂T/∂q') − ∂T/∂q + ∂V/∂q + ∂D/∂q' = F with T = ½ Σ m q'²,
    V = ½ Σ k δ², D = ½ Σ c δ'² (Rao, *Mechanical Vibrations*, 6th ed., §6.7).

    Examples
    --------
    >>> import vibrolab as vl
    >>> eom = vl.equations_of_motion(vl.load_model("quarter-car-2dof"))
    >>> eom.stiffness_matrix.tolist()
    [[k_suspension, -k_suspension], [-k_suspension, k_suspension + k_tyre]]
    >>> eom.mass_matrix.tolist()
    [[m_body, 0], [0, m_wheel]]
    >>> M, C, K = eom.numeric()
    >>> K.tolist()
    [[16000.0, -16000.0], [-16000.0, 176000.0]]
    """
    from .energy import symbolic_model
    from .lagrange import lagrange_expressions, lagrange_terms
    from .newton import free_body_equations
    from .standard import standard_form

    method = str(method).lower()
    if method not in METHODS:
        raise ModelError(f"method: must be one of {list(METHODS)}, got {method!r}")
    import sympy as sp

    model = symbolic_model(system, forces=forces)
    energy = None
    tt = model.to_time
    if method == "newton":
        fbd = free_body_equations(model)
        working = tuple(sp.Eq(tt(e.lhs), tt(e.rhs), evaluate=False) for e in fbd)
        form = standard_form([e.lhs - e.rhs for e in fbd], model)
    else:
        working = tuple(tuple(tt(x) for x in terms) for terms in lagrange_terms(model))
        form = model.cache.get("lagrange_form") or standard_form(lagrange_expressions(model), model)
        if method == "energy" and len(model.coordinates) == 1:
            from .one_dof import energy_method_for_model

            energy = energy_method_for_model(model)
    forcing = sp.ImmutableMatrix(form.forcing.applyfunc(tt))
    lhs = (form.mass_matrix * sp.Matrix(model.qdd) + form.damping_matrix * sp.Matrix(model.qd)
           + form.stiffness_matrix * sp.Matrix(model.q))
    equations = tuple(sp.Eq(tt(sp.expand(lhs[i])), forcing[i, 0], evaluate=False) for i in range(lhs.shape[0]))
    table = model.symbols
    return EquationsOfMotion(
        name=system.name,
        method=method,
        dofs=tuple(system.dofs),
        coordinates=tuple(c.function for c in model.coordinates),
        bases=tuple(system.bases),
        base_motions=tuple(b.function for b in model.base_inputs),
        forces=tuple(model.forces),
        kinetic_energy=tt(model.kinetic_energy()),
        potential_energy=tt(model.potential_energy()),
        dissipation=tt(model.dissipation()),
        mass_matrix=form.mass_matrix,
        damping_matrix=form.damping_matrix,
        stiffness_matrix=form.stiffness_matrix,
        base_stiffness=form.base_stiffness,
        base_damping=form.base_damping,
        forcing=forcing,
        equations=equations,
        derivation=working,
        substitutions=dict(table.values),
        sources=dict(table.sources),
        units=dict(table.units),
        notes=model.notes,
        energy_method=energy,
        time=model.t,
        _model=model,
    )


def assembled_matrices(system):
    """(M, C, K, K_b, C_b) of the System as dense arrays (for comparisons)."""
    return (system.dense("mass_matrix"), system.dense("damping_matrix"), system.dense("stiffness_matrix"),
            np.asarray(system.base_stiffness), np.asarray(system.base_damping))
