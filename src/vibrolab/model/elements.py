"""Elements as connectivity + a small local matrix, and their sparse assembly.

Every element touches a few dofs (and perhaps a few base inputs) and carries a small local
matrix over them; assembly scatters the local matrices into the global M, C, K, K_b, C_b
(COO triplets summed into CSR), so memory and time are linear in the model size.

* :class:`Element` — a spring or viscous damper with the one deformation rule
  δ = g·q + h·u (δ positive in extension).  g and h are stored sparsely, as index and
  coefficient arrays over the dofs/bases the element touches; the local matrix is the 1×1
  element matrix ``[value]`` mapped through g: ``value · g_loc g_locᵀ``.  Lagrange's
  equations with V = ½ k δ², D = ½ c δ̇² give K += k g gᵀ, K_b += −k g hᵀ (Rao, *Mechanical
  Vibrations*, 6th ed., §6.4–6.5; Meirovitch, *Fundamentals of Vibrations*, §6.2).
* :class:`MatrixElement` — a finite element given by its local mass, stiffness and damping
  matrices over named dofs (a beam: 4×4 over ``n3.uy, n3.rz, n4.uy, n4.rz``), optionally
  also over prescribed base inputs.  Over the local coordinates x = [q_l; u_l] the element's
  stiffness [[K_qq, K_qu], [K_uq, K_uu]] contributes K += K_qq and, moving the prescribed
  u to the right-hand side, K_b += −K_qu (and C, C_b likewise); the direct stiffness method
  (Cook, Malkus, Plesha & Witt, *Concepts and Applications of FEA*, 4th ed., §2.5 and §2.10
  "prescribed displacements").
* :class:`ElementTable` — a compact, columnar store of many spring/damper elements (a
  100,000-spring chain is a few arrays, not 100,000 objects).  It is a read-only sequence
  of :class:`Element`, made on access.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..exceptions import ModelError

ELEMENT_KINDS = ("spring", "damper")


def _ro(a, dtype=float) -> np.ndarray:
    if isinstance(a, np.ndarray) and a.dtype == dtype and a.ndim == 1 and not a.flags.writeable:
        return a  # already a read-only view (ElementTable slices): no copy
    arr = np.array(a, dtype=dtype, copy=True).reshape(-1)
    arr.setflags(write=False)
    return arr


def _dense_vector(indices, coefficients, n) -> np.ndarray:
    v = np.zeros(int(n))
    np.add.at(v, np.asarray(indices, dtype=np.int64), np.asarray(coefficients, dtype=float))
    v.setflags(write=False)
    return v


@dataclass(frozen=True, init=False, eq=False)
class Element:
    """A linear spring or viscous damper whose deformation is δ = g·q + h·u.

    g is stored sparsely: ``dof_indices`` (the dofs the element touches) with
    ``dof_coefficients``; h likewise over the base inputs (``base_indices``,
    ``base_coefficients``).  δ is the motion of the second end minus that of the first.

    Parameters
    ----------
    name : str
        The element's name (an output name of the time and frequency analyses).
    kind : str
        ``"spring"`` or ``"damper"``.
    value : float
        Stiffness (N/m, or N·m/rad for a torsional spring) or damping coefficient
        (N·s/m, N·m·s/rad).
    dof_vector, base_vector : (n_dof,) and (n_base,) array, optional
        The legacy dense form of g and h (deprecated: prefer the sparse fields or
        :meth:`System.deformation_matrices`, which stay O(nnz) for large models).
    ends : tuple of str, optional
        The two attachment names as the user wrote them.
    torsional : bool, optional
        Marks rotational elements.
    dof_indices, dof_coefficients : array of int and array of float, optional
        The non-zeros of g.
    base_indices, base_coefficients : array of int and array of float, optional
        The non-zeros of h.
    n_dof, n_base : int, optional
        Sizes of q and u (needed with the sparse form).

    Raises
    ------
    ModelError
        An unknown ``kind``, or g (h) given neither densely nor as indices and coefficients
    of the same length.

    Notes
    -----
    The element contributes K += k g gᵀ and K_b += −k g hᵀ (dampers likewise to C, C_b); see
    :class:`System`.

    Examples
    --------
    >>> import vibrolab as vl
    >>> s = vl.load_model("quarter-car-2dof")
    >>> tyre = s.element("tyre")
    >>> tyre.kind, tyre.value, tyre.ends
    ('spring', 160000.0, ('wheel', 'road'))
    >>> tyre.dof_coefficients.tolist(), tyre.base_coefficients.tolist()   # δ = u_road − q_wheel
    ([-1.0], [1.0])
    """

    name: str
    kind: str
    value: float
    ends: tuple = ("", "")
    torsional: bool = False
    dof_indices: np.ndarray = field(default=None)
    dof_coefficients: np.ndarray = field(default=None)
    base_indices: np.ndarray = field(default=None)
    base_coefficients: np.ndarray = field(default=None)
    n_dof: int = 0
    n_base: int = 0

    def __init__(self, name, kind, value, dof_vector=None, base_vector=None, ends=("", ""), torsional=False, *,
                 dof_indices=None, dof_coefficients=None, base_indices=None, base_coefficients=None,
                 n_dof=None, n_base=None):
        if kind not in ELEMENT_KINDS:
            raise ModelError(f"element {name!r}: kind must be one of {ELEMENT_KINDS}, got {kind!r}")
        if dof_vector is not None:
            g = np.asarray(dof_vector, dtype=float).reshape(-1)
            n_dof = g.size if n_dof is None else n_dof
            dof_indices = np.flatnonzero(g)
            dof_coefficients = g[dof_indices]
        if base_vector is not None:
            h = np.asarray(base_vector, dtype=float).reshape(-1)
            n_base = h.size if n_base is None else n_base
            base_indices = np.flatnonzero(h)
            base_coefficients = h[base_indices]
        if dof_indices is None or n_dof is None:
            raise ModelError(f"element {name!r}: give dof_vector, or dof_indices, dof_coefficients and n_dof")
        s = object.__setattr__
        s(self, "name", name)
        s(self, "kind", kind)
        s(self, "value", float(value))
        s(self, "ends", tuple(ends))
        s(self, "torsional", bool(torsional))
        s(self, "dof_indices", _ro(dof_indices, np.int64))
        s(self, "dof_coefficients", _ro(dof_coefficients))
        s(self, "base_indices", _ro(() if base_indices is None else base_indices, np.int64))
        s(self, "base_coefficients", _ro(() if base_coefficients is None else base_coefficients))
        s(self, "n_dof", int(n_dof))
        s(self, "n_base", int(n_base or 0))
        if self.dof_indices.size != self.dof_coefficients.size or self.base_indices.size != self.base_coefficients.size:
            raise ModelError(f"element {name!r}: indices and coefficients differ in length")

    # ------------------------------------------------------------------ dense views (legacy)
    @property
    def dof_vector(self) -> np.ndarray:
        """g as a dense read-only (n_dof,) array (made on demand)."""
        return _dense_vector(self.dof_indices, self.dof_coefficients, self.n_dof)

    @property
    def base_vector(self) -> np.ndarray:
        """h as a dense read-only (n_base,) array (made on demand)."""
        return _dense_vector(self.base_indices, self.base_coefficients, self.n_base)

    @property
    def local_matrix(self) -> np.ndarray:
        """value · g_loc g_locᵀ over :attr:`dof_indices` (the 1×1 element matrix mapped by g)."""
        g = self.dof_coefficients
        return self.value * np.outer(g, g)

    # ------------------------------------------------------------------ outputs
    def deformation(self, displacement, base_displacement=None):
        """δ(t) = g·q(t) + h·u(t) for q shaped (n_dof, …) and u (n_base, …)."""
        q = np.asarray(displacement)
        d = self.dof_coefficients @ q[self.dof_indices]
        if base_displacement is not None and self.base_indices.size:
            d = d + self.base_coefficients @ np.asarray(base_displacement)[self.base_indices]
        return d

    def force(self, displacement, base_displacement=None):
        """Element force value·δ (a spring's tension; for a damper pass velocities)."""
        return self.value * self.deformation(displacement, base_displacement)

    def __eq__(self, other):
        if not isinstance(other, Element):
            return NotImplemented
        return (self.name, self.kind, self.value, self.ends, self.torsional, self.n_dof, self.n_base) == \
            (other.name, other.kind, other.value, other.ends, other.torsional, other.n_dof, other.n_base) and \
            np.array_equal(self.dof_vector, other.dof_vector) and np.array_equal(self.base_vector, other.base_vector)

    def __hash__(self):
        return hash((self.name, self.kind, self.value))

    def __repr__(self):
        return f"Element({self.name!r}, {self.kind!r}, value={self.value:g}, ends={self.ends})"


class ElementTable(Sequence):
    """Many spring/damper elements in columnar form; a read-only sequence of :class:`Element`.

    g of element e is ``g_coef[g_ptr[e]:g_ptr[e+1]]`` over dofs ``g_idx[...]`` (CSR rows);
    h likewise.  Memory is O(number of elements + non-zeros).
    """

    __slots__ = ("names", "kinds", "values", "ends", "torsional", "g_ptr", "g_idx", "g_coef",
                 "h_ptr", "h_idx", "h_coef", "n_dof", "n_base")

    def __init__(self, names, kinds, values, ends, torsional, g_ptr, g_idx, g_coef, h_ptr, h_idx, h_coef,
                 n_dof, n_base):
        self.names = tuple(names)
        self.kinds = tuple(kinds)
        self.values = _ro(values)
        self.ends = tuple(ends)
        self.torsional = _ro(torsional, bool)
        self.g_ptr, self.g_idx, self.g_coef = _ro(g_ptr, np.int64), _ro(g_idx, np.int64), _ro(g_coef)
        self.h_ptr, self.h_idx, self.h_coef = _ro(h_ptr, np.int64), _ro(h_idx, np.int64), _ro(h_coef)
        self.n_dof, self.n_base = int(n_dof), int(n_base)

    @classmethod
    def from_elements(cls, elements, n_dof: int, n_base: int) -> "ElementTable":
        els = list(elements)
        g_ptr = np.cumsum([0] + [e.dof_indices.size for e in els])
        h_ptr = np.cumsum([0] + [e.base_indices.size for e in els])
        cat = (lambda xs, dt: np.concatenate(xs).astype(dt) if xs else np.zeros(0, dt))
        return cls([e.name for e in els], [e.kind for e in els], [e.value for e in els], [e.ends for e in els],
                   [e.torsional for e in els], g_ptr, cat([e.dof_indices for e in els], np.int64),
                   cat([e.dof_coefficients for e in els], float), h_ptr,
                   cat([e.base_indices for e in els], np.int64), cat([e.base_coefficients for e in els], float),
                   n_dof, n_base)

    def __len__(self) -> int:
        return len(self.names)

    def __getitem__(self, i):
        if isinstance(i, slice):
            return tuple(self[j] for j in range(*i.indices(len(self))))
        n = len(self)
        if i < 0:
            i += n
        if not 0 <= i < n:
            raise IndexError(i)
        a, b = self.g_ptr[i], self.g_ptr[i + 1]
        c, d = self.h_ptr[i], self.h_ptr[i + 1]
        return Element(self.names[i], self.kinds[i], self.values[i], ends=self.ends[i],
                       torsional=bool(self.torsional[i]), dof_indices=self.g_idx[a:b],
                       dof_coefficients=self.g_coef[a:b], base_indices=self.h_idx[c:d],
                       base_coefficients=self.h_coef[c:d], n_dof=self.n_dof, n_base=self.n_base)

    def renamed(self, rename) -> "ElementTable":
        """A copy with every name passed through ``rename(name) -> name``."""
        t = object.__new__(ElementTable)
        for s in self.__slots__:
            setattr(t, s, getattr(self, s))
        t.names = tuple(rename(x) for x in self.names)
        return t

    def deformation_matrices(self, kind: str | None = None):
        """(G, H, values) of the elements of ``kind`` (all if None): G (n_el, n_dof) and
        H (n_el, n_base) scipy.sparse CSR with δ = G q + H u."""
        import scipy.sparse as sp

        rows = np.arange(len(self)) if kind is None else np.flatnonzero(np.asarray(self.kinds) == kind)
        G = sp.csr_matrix((self.g_coef, self.g_idx, self.g_ptr), shape=(len(self), self.n_dof))
        H = sp.csr_matrix((self.h_coef, self.h_idx, self.h_ptr), shape=(len(self), self.n_base))
        if kind is not None:
            G, H = G[rows], H[rows]
        return G, H, np.asarray(self.values)[rows]

    def __repr__(self):
        return f"ElementTable({len(self)} elements)"


def deformation_matrices(elements, n_dof: int, n_base: int, kind: str | None = None):
    """(G, H, values) for any sequence of :class:`Element` (see :meth:`ElementTable.deformation_matrices`)."""
    if not isinstance(elements, ElementTable):
        elements = ElementTable.from_elements(elements, n_dof, n_base)
    return elements.deformation_matrices(kind)


@dataclass(frozen=True, eq=False)
class MatrixElement:
    """A finite element by its local matrices over named dofs (and prescribed base inputs).

    ``dofs``/``bases`` are labels; ``dof_indices``/``base_indices`` their positions in the
    System.  ``stiffness`` and ``damping`` are over the local coordinates [dofs…, bases…]
    (square, n_local = len(dofs) + len(bases)); ``mass`` is over the dofs only.  Matrices
    need not be symmetric (gyroscopic damping, circulatory stiffness).
    """

    name: str
    dofs: tuple
    dof_indices: np.ndarray
    stiffness: np.ndarray | None = None
    mass: np.ndarray | None = None
    damping: np.ndarray | None = None
    bases: tuple = ()
    base_indices: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    kind: str = "matrix"

    def __post_init__(self):
        s = object.__setattr__
        s(self, "dofs", tuple(self.dofs))
        s(self, "bases", tuple(self.bases))
        s(self, "dof_indices", _ro(self.dof_indices, np.int64))
        s(self, "base_indices", _ro(self.base_indices, np.int64))
        nq, nl = len(self.dofs), len(self.dofs) + len(self.bases)
        for attr, size in (("stiffness", nl), ("damping", nl), ("mass", nq)):
            a = getattr(self, attr)
            if a is None:
                continue
            a = np.array(a, dtype=float, copy=True)
            if a.shape != (size, size):
                over = "dofs" if attr == "mass" else "dofs followed by bases"
                raise ModelError(f"element {self.name!r}: {attr} must be {size}×{size} (over its {over}), "
                                 f"got shape {a.shape}")
            if not np.all(np.isfinite(a)):
                raise ModelError(f"element {self.name!r}: {attr} contains NaN or infinite entries")
            a.setflags(write=False)
            s(self, attr, a)

    def __repr__(self):
        return f"MatrixElement({self.name!r}, dofs={list(self.dofs)}, bases={list(self.bases)})"


def _pairs(ptr_a, idx_a, coef_a, ptr_b, idx_b, coef_b, weights):
    """COO triplets (i, j, w_e·a_i·b_j) of Σ_e w_e a_e b_eᵀ for CSR rows a_e, b_e — the
    outer products of every element, vectorised (no Python loop, O(Σ nnz_a·nnz_b))."""
    ca, cb = np.diff(ptr_a), np.diff(ptr_b)
    per = ca * cb
    total = int(per.sum())
    e = np.repeat(np.arange(len(per)), per)
    p = np.arange(total) - np.repeat(np.cumsum(per) - per, per)
    cbe = cb[e]
    ia = ptr_a[:-1][e] + p // np.maximum(cbe, 1)
    ib = ptr_b[:-1][e] + p % np.maximum(cbe, 1)
    return idx_a[ia], idx_b[ib], weights[e] * coef_a[ia] * coef_b[ib]


def _spring_matrices(table: ElementTable, kind: str, sparse: bool):
    """Σ value·g gᵀ (CSR or dense) and the dense Σ −value·g hᵀ for the elements of ``kind``."""
    n, nb = table.n_dof, table.n_base
    sel = np.asarray(table.kinds) == kind
    w = np.where(sel, table.values, 0.0)
    gp, gi, gc = table.g_ptr, table.g_idx, table.g_coef
    i, j, v = _pairs(gp, gi, gc, gp, gi, gc, w)
    if sparse:
        import scipy.sparse as sp

        A = sp.coo_matrix((v, (i, j)), shape=(n, n)).tocsr()
    else:
        A = np.bincount(i * n + j, weights=v, minlength=n * n).reshape(n, n).astype(float)  # empty weights give int64
    i, b, v = _pairs(gp, gi, gc, table.h_ptr, table.h_idx, table.h_coef, -w)
    B = np.bincount(i * nb + b, weights=v, minlength=n * nb).reshape(n, nb).astype(float) if nb else np.zeros((n, 0))
    return A, B


def assemble(n: int, nb: int, inertia, elements, matrix_elements=(), *, sparse: bool):
    """Global M, C, K (CSR, or dense when ``sparse`` is False) and dense K_b, C_b (n, nb).

    Linear in size: springs/dampers scatter value·g gᵀ and matrix elements their local
    matrices as COO triplets, summed into CSR (duplicates add); the dense path (small
    models) sums the same triplets with ``np.bincount`` and needs no scipy.
    """
    table = elements if isinstance(elements, ElementTable) else ElementTable.from_elements(elements, n, nb)
    K, Kb = _spring_matrices(table, "spring", sparse)
    C, Cb = _spring_matrices(table, "damper", sparse)
    inertia = np.asarray(inertia, dtype=float)
    if sparse:
        import scipy.sparse as sp

        M = sp.diags(inertia).tocsr()
    else:
        M = np.diag(inertia)
    if matrix_elements:
        M, C, K = _scatter_matrix_elements(matrix_elements, M, C, K, Kb, Cb, sparse)
    return M, C, K, Kb, Cb


def _scatter_matrix_elements(matrix_elements, M, C, K, Kb, Cb, sparse):
    """Add the local matrices of :class:`MatrixElement` s (base rows/columns into K_b, C_b)."""
    n = M.shape[0]
    extra = {"K": ([], [], []), "C": ([], [], []), "M": ([], [], [])}
    for me in matrix_elements:
        q, b = me.dof_indices, me.base_indices
        nq = len(q)
        for key, a in (("K", me.stiffness), ("C", me.damping), ("M", me.mass)):
            if a is None:
                continue
            r, c, d = extra[key]
            r.append(np.repeat(q, nq))
            c.append(np.tile(q, nq))
            d.append(a[:nq, :nq].ravel())
            if key != "M" and len(b):
                np.add.at(Kb if key == "K" else Cb, (q[:, None], b[None, :]), -a[:nq, nq:])
    mats = {"K": K, "C": C, "M": M}
    for key, (r, c, d) in extra.items():
        if not r:
            continue
        i, j, v = np.concatenate(r), np.concatenate(c), np.concatenate(d)
        if sparse:
            import scipy.sparse as sp

            mats[key] = (mats[key] + sp.coo_matrix((v, (i, j)), shape=(n, n))).tocsr()
        else:
            mats[key] = mats[key] + np.bincount(i * n + j, weights=v, minlength=n * n).reshape(n, n).astype(float)
    return mats["M"], mats["C"], mats["K"]
