"""Structural checks of a System: how many rigid-body (zero-frequency) modes it has.

The count is decided exactly from the elements wherever possible, never from eigenvalue
thresholds of K (a legitimately stiff/soft mix makes tiny but non-zero eigenvalues):

* every spring joins plain dofs (g = e_j − e_i or ±e_i): K is a weighted graph Laplacian
  plus ground terms, whose null space has one vector per group of dofs connected without a
  path to ground or a base — connected components, O(n);
* otherwise K = Σ k g gᵀ (+ matrix elements): its null space is what the springs' g vectors
  (geometric, O(1) numbers) miss, so rank of G decides (n ≤ 1500);
* a model given only by matrices falls back to the eigenvalues of M^{-1/2} K M^{-1/2}
  (a true zero comes out of ``eigvalsh`` at ~1e-16 of the largest; threshold 1e-11), or for
  large sparse matrices to the graph of K's non-zeros.
"""

from __future__ import annotations

import os
import warnings

import numpy as np

from ..exceptions import VibrolabWarning

#: Above this many dofs the dense rank/eigenvalue paths are not used.
DENSE_CHECK_MAX_DOFS = 1500


def _springs(system):
    vals = [e for e in system.elements if e.kind == "spring" and e.value > 0]
    return vals


def _all_simple(springs) -> bool:
    for e in springs:
        c = e.dof_coefficients
        if not ((c.size == 1 and abs(c[0]) == 1.0) or (c.size == 2 and c[0] == -c[1] and abs(c[0]) == 1.0)):
            return False
    return True


def _table_springs(table):
    """(dof index arrays of each positive spring, all simple?) straight from an ElementTable's
    columns — no Element objects, O(n)."""
    keep = np.flatnonzero((np.asarray(table.kinds) == "spring") & (table.values > 0))
    ptr, idx, coef = table.g_ptr, table.g_idx, table.g_coef
    counts = ptr[keep + 1] - ptr[keep]
    first = coef[ptr[keep]] if keep.size else np.zeros(0)
    second = coef[np.minimum(ptr[keep] + 1, len(coef) - 1)] if keep.size else np.zeros(0)
    simple = bool(np.all(((counts == 1) & (np.abs(first) == 1.0))
                         | ((counts == 2) & (first == -second) & (np.abs(first) == 1.0))))
    return keep, simple


def rigid_body_mode_count(system) -> int:
    """Number of rigid-body modes of ``system`` (dimension of the null space of K)."""
    n = system.n_dof
    table = system.elements
    if hasattr(table, "g_ptr") and not system.matrix_elements:
        keep, simple = _table_springs(table)
        if keep.size and simple:
            return _components_from_table(system, table, keep)
    springs = _springs(system)
    if springs and not system.matrix_elements and _all_simple(springs):
        return free_components(system, springs)
    if springs and n <= DENSE_CHECK_MAX_DOFS and not system.matrix_elements:
        G, _, values = system.deformation_matrices("spring")
        return n - int(np.linalg.matrix_rank(G[np.flatnonzero(values > 0)].toarray()))
    if n <= DENSE_CHECK_MAX_DOFS:
        K = system.dense("stiffness_matrix")
        M = system.dense("mass_matrix")
        Ks = 0.5 * (K + K.T)
        if not np.any(Ks):
            return n
        Li = np.linalg.inv(np.linalg.cholesky(M))
        w2 = np.linalg.eigvalsh(Li @ Ks @ Li.T)
        scale = max(np.abs(w2).max(), 1e-300)
        return int(np.sum(w2 <= 1e-11 * scale))
    return free_components(system, springs if not system.matrix_elements else [])


def _components_from_table(system, table, keep) -> int:
    n = system.n_dof
    ptr, idx = table.g_ptr, table.g_idx
    counts = ptr[keep + 1] - ptr[keep]
    two = keep[counts == 2]
    grounded_dofs = idx[ptr[keep[counts == 1]]]
    ncomp, lab = _connected(n, idx[ptr[two]], idx[ptr[two] + 1])
    grounded = np.zeros(ncomp, bool)
    grounded[lab[grounded_dofs]] = True
    return int(np.sum(~grounded))


#: Up to this many edges connected groups come from a union-find here (no scipy.sparse.csgraph
#: import, ~0.1 s of a small model's load); beyond, from scipy's compiled connected_components.
UNION_FIND_MAX_EDGES = 2000


def _connected(n: int, a, b):
    """(number of groups, group label per dof) of the undirected graph with edges a[i]–b[i]."""
    a, b = np.asarray(a, dtype=int), np.asarray(b, dtype=int)
    if a.size > UNION_FIND_MAX_EDGES:
        import scipy.sparse as sp
        from scipy.sparse.csgraph import connected_components

        return connected_components(sp.coo_matrix((np.ones(a.size), (a, b)), shape=(n, n)), directed=False)
    parent = list(range(n))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i, j in zip(a.tolist(), b.tolist()):
        ri, rj = root(i), root(j)
        if ri != rj:
            parent[ri] = rj
    roots = [root(i) for i in range(n)]
    labels = {r: k for k, r in enumerate(dict.fromkeys(roots))}
    return len(labels), np.array([labels[r] for r in roots], dtype=int)


def free_components(system, springs=None) -> int:
    """Connected groups of dofs (through springs) with no spring to ground or a base — the
    number of rigid-body modes when every spring joins plain dofs; for matrices, the graph
    of K's non-zeros with a non-zero row sum grounding a dof."""
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    n = system.n_dof
    springs = _springs(system) if springs is None else springs
    if springs:
        rows, cols, grounded_dofs = [], [], []
        for e in springs:
            nz = e.dof_indices
            if len(nz) == 1:
                grounded_dofs.append(nz[0])
            else:
                rows += [nz[0]] * (len(nz) - 1)
                cols += list(nz[1:])
        graph = sp.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
    else:  # matrices: off-diagonal entries connect, a non-zero row sum grounds
        K = sp.csr_matrix(system.stiffness_matrix)
        graph = K != 0
        rowsum = np.abs(np.asarray(K.sum(axis=1)).ravel())
        scale = abs(K).max() if K.nnz else 1.0
        grounded_dofs = list(np.flatnonzero(rowsum > 1e-9 * scale))
    ncomp, lab = connected_components(graph, directed=False)
    grounded = np.zeros(ncomp, bool)
    grounded[lab[np.asarray(grounded_dofs, dtype=int)]] = True
    return int(np.sum(~grounded))


def warn_rigid_body_modes(system, where: str) -> int:
    """Warn (VibrolabWarning) when K has rigid-body modes: some part has no stiffness to
    ground, so modal analysis will report zero-frequency modes.  Returns the count."""
    rigid = rigid_body_mode_count(system)
    if rigid:
        warnings.warn(
            f"{where}: stiffness matrix is singular: {rigid} rigid-body mode(s) at zero frequency "
            "(some part of the model has no stiffness to ground or to a base)",
            VibrolabWarning, stacklevel=caller_stacklevel())
    return rigid


def caller_stacklevel() -> int:
    """stacklevel pointing at the first frame outside vibrolab.io / .library / .model, so a
    warning names the user's ``load_model(...)`` line."""
    import sys

    pkg = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    inside = tuple(os.path.join(pkg, d) for d in ("io", "library", "model"))
    frame, level = sys._getframe(1), 1
    while frame is not None:
        fname = os.path.abspath(frame.f_code.co_filename)
        if not fname.startswith(inside):
            return level
        frame, level = frame.f_back, level + 1
    return 2
