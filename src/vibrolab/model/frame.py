"""Beam models: nodes, beams meshed into elements, supports, point masses and springs,
assembled sparse into a :class:`~vibrolab.model.system.System`.

>>> f = Frame("cantilever")
>>> f.add_node("root", (0.0, 0.0)); f.add_node("tip", (1.0, 0.0))
>>> f.add_beam("beam", "root", "tip", section=rectangle(0.02, 0.005), youngs_modulus=210e9,
...            density=7850.0, n_elements=10)
>>> f.support("root", "clamped"); f.add_mass("tip", 0.5)
>>> system = f.build()

Node dofs are ``<node>.ux``, ``<node>.uy``, ``<node>.rz`` in a plane frame and also
``<node>.uz``, ``<node>.rx``, ``<node>.ry`` in a space frame; the interior nodes of a beam
meshed into n elements are ``<beam>.1 … <beam>.(n−1)``.  A supported dof is removed (its row
and column dropped) or, when the support names a base input, becomes a prescribed motion
entering through K_b = −K_qu, C_b = −C_qu (direct stiffness method with prescribed
displacements, Cook et al., *Concepts and Applications of FEA*, 4th ed., §2.10).

Assembly scatters the element matrices (n_el, k, k) into COO triplets in one vectorised
pass and sums duplicates into CSR: O(nnz) memory, no dense per-element vectors.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from ..exceptions import ModelError, VibrolabWarning
from ..validation import require_int, require_positive
from .beam import MASS_KINDS, THEORIES, plane_frame_matrices, space_frame_matrices
from .section import Section, parse_section

__all__ = ["Frame", "SUPPORTS", "elements_needed"]

PLANE_DOFS = ("ux", "uy", "rz")
SPACE_DOFS = ("ux", "uy", "uz", "rx", "ry", "rz")
ROTATIONS = {"rx", "ry", "rz"}
SUPPORTS = {
    2: {"clamped": PLANE_DOFS, "pinned": ("ux", "uy"), "roller": ("uy",), "sliding": ("ux", "rz")},
    3: {"clamped": SPACE_DOFS, "pinned": ("ux", "uy", "uz"), "roller": ("uy",),
        "sliding": ("ux", "uz", "rx", "ry", "rz")},
}


def elements_needed(n_modes: int, *, tolerance: float = 0.01) -> int:
    """Cubic elements per span that keep the error of the ``n_modes``-th bending frequency
    below ``tolerance`` (consistent mass).  The h⁴ law measured on the pinned–pinned beam,
    relative error of mode n with N elements e ≈ 0.0624 (n/N)⁴ (0.39 % at N = 2n; checked in
    tests/continuous), solved for N; other end conditions converge at least as fast."""
    n_modes = require_int(n_modes, "n_modes", minimum=1)
    return int(np.ceil(n_modes * (0.0624 / tolerance) ** 0.25))


@dataclass
class _Beam:
    name: str
    start: str
    end: str
    section: Section
    youngs_modulus: float
    density: float
    shear_modulus: float | None
    n_elements: int
    theory: str
    mass: str
    orientation: tuple


@dataclass
class Frame:
    """A plane (``dimension=2``) or space (``dimension=3``) frame of beams; see the module."""

    name: str = ""
    dimension: int = 2
    where: str = ""
    nodes: dict = field(default_factory=dict)
    beams: list = field(default_factory=list)
    supports: dict = field(default_factory=dict)
    masses: list = field(default_factory=list)
    springs: list = field(default_factory=list)
    dampers: list = field(default_factory=list)
    rayleigh: tuple = (0.0, 0.0)
    _beam_names: set = field(default_factory=set, repr=False, compare=False)  # O(1) duplicate check

    def _ctx(self, what):
        return f"{self.where}: {what}" if self.where else what

    @property
    def node_dofs(self):
        return PLANE_DOFS if self.dimension == 2 else SPACE_DOFS

    def add_node(self, name: str, position) -> str:
        if self.dimension not in (2, 3):
            raise ModelError(self._ctx(f"frame dimension must be 2 or 3, got {self.dimension!r}"))
        if not isinstance(name, str) or not name or "." in name:
            raise ModelError(self._ctx(f"node name must be a non-empty name without '.', got {name!r}"))
        if name in self.nodes:
            raise ModelError(self._ctx(f"node {name!r}: duplicate name"))
        p = np.asarray(position, dtype=float).ravel()
        if p.size != self.dimension or not np.all(np.isfinite(p)):
            raise ModelError(self._ctx(f"node {name!r}: position needs {self.dimension} finite coordinates, got {position!r}"))
        self.nodes[name] = p
        return name

    def add_beam(self, name, start, end, *, section, youngs_modulus, density, shear_modulus=None,
                 poisson_ratio: float = 0.3, n_elements: int = 1, theory: str = "euler-bernoulli",
                 mass: str = "consistent", orientation=(0.0, 0.0, 1.0)) -> str:
        """A straight uniform beam from node ``start`` to ``end`` meshed into ``n_elements``.
        ``section``: a :class:`Section` or a shape spec (``"rect:b=20mm,h=5mm"``).
        ``shear_modulus`` defaults to E/(2(1+ν)) (isotropic)."""
        where = self._ctx(f"beam {name!r}")
        for node in (start, end):
            if node not in self.nodes:
                raise ModelError(f"{where}: unknown node {node!r}; known: {list(self.nodes)}")
        if start == end:
            raise ModelError(f"{where}: start and end are the same node {start!r}")
        if len(self._beam_names) != len(self.beams):  # beams appended directly: re-index
            self._beam_names = {b.name for b in self.beams}
        if name in self._beam_names or name in self.nodes:
            raise ModelError(f"{where}: duplicate name")
        if not isinstance(section, Section):
            section = parse_section(section, poisson_ratio=poisson_ratio, where=where)
        e = require_positive(youngs_modulus, "youngs_modulus", "Pa", where=where)
        g = e / (2 * (1 + poisson_ratio)) if shear_modulus is None else require_positive(
            shear_modulus, "shear_modulus", "Pa", where=where)
        if theory not in THEORIES:
            raise ModelError(f"{where}: theory must be one of {THEORIES}, got {theory!r}")
        if mass not in MASS_KINDS:
            raise ModelError(f"{where}: mass must be one of {MASS_KINDS}, got {mass!r}")
        self.beams.append(_Beam(name, start, end, section, e, require_positive(density, "density", "kg/m^3", where=where),
                                g, require_int(n_elements, "n_elements", minimum=1, maximum=10_000_000, where=where),
                                theory, mass, tuple(orientation)))
        self._beam_names.add(name)
        return name

    def support(self, node: str, kind="clamped", *, base: str | None = None, base_dof: str = "uy") -> None:
        """Hold dofs of ``node``: ``"clamped"``, ``"pinned"``, ``"roller"``, ``"sliding"`` or a
        list of dof names (``["ux", "uy"]``).  With ``base``, the held dof ``base_dof`` follows
        that base input (support motion, e.g. an earthquake along uy); the others stay at zero."""
        if node not in self.nodes:
            raise ModelError(self._ctx(f"support: unknown node {node!r}; known: {list(self.nodes)}"))
        codes = SUPPORTS[self.dimension]
        dofs = codes.get(kind) if isinstance(kind, str) else tuple(kind)
        if dofs is None or any(d not in self.node_dofs for d in dofs):
            raise ModelError(self._ctx(f"support {node!r}: unknown support {kind!r}; use one of "
                                       f"{', '.join(codes)} or a list of {', '.join(self.node_dofs)}"))
        if base == "ground":
            raise ModelError(self._ctx(f"support {node!r}: 'ground' is the fixed reference, not a base input; "
                                       "name the moving support (e.g. 'shaker')"))
        if base is not None and base_dof not in dofs:
            raise ModelError(self._ctx(f"support {node!r}: base_dof {base_dof!r} is not held by {kind!r}"))
        for d in dofs:
            self.supports[f"{node}.{d}"] = base if d == base_dof else None

    def add_mass(self, node: str, mass, *, rotary_inertia=0.0) -> None:
        """A point mass on the translations of ``node`` (kg) and a rotary inertia (kg·m²)."""
        where = self._ctx(f"mass at {node!r}")
        self.masses.append((node, require_positive(mass, "mass", "kg", allow_zero=True, where=where),
                            require_positive(rotary_inertia, "rotary_inertia", "kg*m^2", allow_zero=True, where=where)))

    def add_spring(self, dof: str, stiffness, *, to: str | None = None) -> None:
        """A spring on node dof ``"tip.uy"`` to ground (or to another dof ``to``)."""
        self.springs.append((dof, to, require_positive(stiffness, "stiffness", "N/m", where=self._ctx(f"spring at {dof!r}"))))

    def add_damper(self, dof: str, damping, *, to: str | None = None) -> None:
        self.dampers.append((dof, to, require_positive(damping, "damping", "N*s/m", where=self._ctx(f"damper at {dof!r}"))))

    def set_rayleigh_damping(self, alpha: float = 0.0, beta: float = 0.0) -> None:
        """C = α M + β K for the whole frame."""
        self.rayleigh = (require_positive(alpha, "alpha", "1/s", allow_zero=True),
                         require_positive(beta, "beta", "s", allow_zero=True))

    def build(self):
        """The System, assembled by one vectorised sparse scatter (fast for big meshes)."""
        from .frame_assembly import assemble_frame

        return assemble_frame(self)

    def add_to(self, model) -> list[str]:
        """Add this frame to a builder :class:`~vibrolab.model.builder.Model` as matrix
        elements (``Model.add_element``), to combine beams with rigid bodies, masses, springs
        and bases; ``model.build()`` then assembles everything.  Returns the dofs added."""
        from .frame_assembly import add_frame_to_model

        return add_frame_to_model(self, model)

    def warn_if_coarse(self, n_modes: int, *, tolerance: float = 0.01) -> None:
        """Warn when a beam has too few elements for ``n_modes`` bending modes."""
        need = elements_needed(n_modes, tolerance=tolerance)
        coarse = [b.name for b in self.beams if b.n_elements < need]
        if coarse:
            warnings.warn(f"beam {', '.join(repr(c) for c in coarse)}: too few elements for {n_modes} modes "
                          f"within {tolerance:.0%}; use at least {need} elements per span", VibrolabWarning,
                          stacklevel=2)
