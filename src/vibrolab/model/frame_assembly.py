"""Vectorised sparse assembly of a :class:`~vibrolab.model.frame.Frame` (see frame.py)."""

from __future__ import annotations

import numpy as np

from ..exceptions import ModelError
from .beam import plane_frame_matrices, space_frame_matrices
from .system import System

ROTATIONS = {"rx", "ry", "rz"}


def _mesh(frame):
    """All nodes (user and interior) with positions, and per beam its element node pairs."""
    names = list(frame.nodes)
    pos = [frame.nodes[n] for n in names]
    index = {n: i for i, n in enumerate(names)}
    groups = []
    for b in frame.beams:
        if b.n_elements == 1:  # the common case of big frames: no interior nodes
            groups.append((b, [index[b.start]], [index[b.end]]))  # lists: no array per beam
            continue
        p0, p1 = frame.nodes[b.start], frame.nodes[b.end]
        inner = [f"{b.name}.{i}" for i in range(1, b.n_elements)]
        for i, label in enumerate(inner, start=1):
            index[label] = len(names)
            names.append(label)
            pos.append(p0 + (p1 - p0) * i / b.n_elements)
        chain = np.array([index[b.start]] + [index[x] for x in inner] + [index[b.end]])
        groups.append((b, chain[:-1], chain[1:]))
    return names, np.array(pos), groups


def _block_assemble(a, c, matrices, n_nodes, nd):
    """Global CSR matrices (all node dofs) from element matrices (n_el, 2nd, 2nd) joining
    nodes ``a`` → ``c``.  The direct stiffness method summed per node block: the 4 n_el
    (node, node) blocks are sorted once by key and summed with ``add.reduceat`` into a BSR
    matrix (Cook et al., *Concepts and Applications of FEA*, 4th ed., §2.5 — assembly is the
    sum of element blocks at their node pairs); one sort of 4 n_el keys serves every matrix,
    instead of sorting (2nd)² n_el triplets per matrix."""
    import scipy.sparse as sp

    br = np.concatenate([a, a, c, c]).astype(np.int64)
    bc = np.concatenate([a, c, a, c]).astype(np.int64)
    key = br * n_nodes + bc
    order = np.argsort(key, kind="stable")
    ks = key[order]
    starts = np.flatnonzero(np.r_[True, ks[1:] != ks[:-1]])
    uk = ks[starts]
    rows, cols = uk // n_nodes, (uk % n_nodes).astype(np.int32)
    indptr = np.searchsorted(rows, np.arange(n_nodes + 1)).astype(np.int32)
    m = len(key)
    gather = sp.csr_matrix((np.ones(m), order, np.r_[starts, m]), shape=(len(starts), m))  # sums each key's blocks
    out = []
    for e in matrices:
        blocks = np.concatenate([e[:, :nd, :nd], e[:, :nd, nd:], e[:, nd:, :nd], e[:, nd:, nd:]])
        data = np.asarray(gather @ blocks.reshape(m, nd * nd)).reshape(-1, nd, nd)
        out.append(sp.bsr_matrix((data, cols, indptr), shape=(n_nodes * nd, n_nodes * nd)).tocsr())
    return out


def assemble_frame(frame) -> System:
    """Sparse M, K (and C, K_b, C_b for supports that follow a base) of ``frame``."""
    if not frame.beams:
        raise ModelError(frame._ctx("frame has no beams"))
    from ..validation import require_size

    nd = len(frame.node_dofs)
    require_size(sum(b.n_elements for b in frame.beams) * (2 * nd) ** 2, "beam element matrix entries",
                 limit=2**25, what="matrix entries", where=frame._ctx(frame.name or "frame"), error=ModelError)
    names, pos, groups = _mesh(frame)
    labels = [f"{n}.{d}" for n in names for d in frame.node_dofs]
    known = set(labels)
    unknown = [s for s in frame.supports if s not in known]
    if unknown:
        raise ModelError(frame._ctx(f"support on unknown dof {unknown[0]!r}"))
    held = np.array([lab in frame.supports for lab in labels])
    free_index = np.full(len(labels), -1)
    free_index[~held] = np.arange(int((~held).sum()))
    dofs = [lab for lab, h in zip(labels, held) if not h]
    n = len(dofs)
    if n == 0:
        raise ModelError(frame._ctx("every dof is supported; nothing can move"))
    bases = sorted({b for b in frame.supports.values() if b})
    parts = list(_grouped_element_matrices(frame, groups, pos))
    a = np.concatenate([p[2] for p in parts])
    c = np.concatenate([p[3] for p in parts])
    ke = np.concatenate([p[0] for p in parts])
    K, M = _block_assemble(a, c, (ke, np.concatenate([p[1] for p in parts])), len(names), nd)
    free = np.flatnonzero(~held)
    K, M = K[free][:, free], M[free][:, free]
    K, M, C = _point_parts(frame, K, M, dofs)
    kb = _base_stiffness(frame, labels, free_index, a, c, ke, bases, n)
    alpha, beta = frame.rayleigh
    if alpha or beta:
        C = (C if C.nnz else None, alpha * M if alpha else None, beta * K if beta else None)
        C = sum(x for x in C if x is not None)
    kinds = ["rotation" if d.rsplit(".", 1)[1] in ROTATIONS else "translation" for d in dofs]
    sections = {}  # one dict per distinct section object
    for b in frame.beams:
        if id(b.section) not in sections:
            sections[id(b.section)] = b.section.to_dict()
    meta = {"frame": {"dimension": frame.dimension, "nodes": {k: v.tolist() for k, v in frame.nodes.items()},
                      "beams": [{"name": b.name, "start": b.start, "end": b.end, "n_elements": b.n_elements,
                                 "theory": b.theory, "mass": b.mass, "section": sections[id(b.section)]}
                                for b in frame.beams],
                      "supports": dict(frame.supports),
                      # point parts, for drawings (report schematic): [node, kg, kg·m²], [dof, dof | None, value]
                      "masses": [[node, float(m), float(j)] for node, m, j in frame.masses],
                      "springs": [[a, b, float(k)] for a, b, k in frame.springs],
                      "dampers": [[a, b, float(c)] for a, b, c in frame.dampers]}}
    # one System construction (System.replace would validate and copy the matrices again)
    return System(dofs=tuple(dofs), mass_matrix=M, stiffness_matrix=K, damping_matrix=C, dof_kinds=tuple(kinds),
                  bases=tuple(bases), base_stiffness=kb, base_damping=np.zeros((n, len(bases))) if bases else None,
                  name=frame.name, metadata=meta)


def _grouped_element_matrices(frame, groups, pos):
    """(K_e, M_e, start nodes, end nodes) per (theory, mass kind): one vectorised call for all
    the beams that share them (properties and orientations go in per element), so a frame of
    50,000 one-element beams costs a few array operations, not 50,000 calls."""
    by_kind = {}
    for b, a, c in groups:
        by_kind.setdefault((b.theory, b.mass), []).append((b, a, c))
    from itertools import chain

    for (theory, mass), items in by_kind.items():
        count = [len(x[1]) for x in items]
        a = np.fromiter(chain.from_iterable(x[1] for x in items), dtype=np.int64, count=sum(count))
        c = np.fromiter(chain.from_iterable(x[2] for x in items), dtype=np.int64, count=sum(count))
        table = np.array([(b.section.area, b.youngs_modulus, b.density, b.shear_modulus, b.section.shear_coefficient,
                           b.section.second_moment, b.section.second_moment_y, b.section.torsion_constant,
                           *b.orientation) for b, _, _ in items], dtype=float)
        table = np.repeat(table, count, axis=0)  # one row per element
        # an element's matrices depend on its properties and on end − start only: regular
        # meshes repeat a few distinct elements (a uniform beam: one), so each distinct row is
        # computed once and scattered by index
        key = np.column_stack([table, pos[c] - pos[a]])
        key, inv = _unique_rows(key)
        d = key[:, table.shape[1]:]
        common = dict(area=key[:, 0], youngs_modulus=key[:, 1], density=key[:, 2], shear_modulus=key[:, 3],
                      shear_coefficient=key[:, 4], theory=theory, mass=mass)
        if frame.dimension == 2:
            ke, me = plane_frame_matrices(np.zeros_like(d), d, second_moment=key[:, 5], **common)
        else:
            ke, me = space_frame_matrices(np.zeros_like(d), d, second_moment_y=key[:, 6], second_moment_z=key[:, 5],
                                          torsion_constant=key[:, 7], orientation=key[:, 8:11], **common)
        yield ke[inv], me[inv], a, c


def _unique_rows(x):
    """(distinct rows, index of each row's distinct row): a lexicographic sort of the columns
    (much faster than ``np.unique(axis=0)``, which sorts rows as opaque bytes)."""
    order = np.lexsort(x.T[::-1])
    xs = x[order]
    new = np.r_[True, np.any(xs[1:] != xs[:-1], axis=1)]
    inv = np.empty(len(x), dtype=np.int64)
    inv[order] = np.cumsum(new) - 1
    return xs[new], inv


def _element_matrices(frame, b, p0, p1):
    s = b.section
    common = dict(area=s.area, youngs_modulus=b.youngs_modulus, density=b.density, shear_modulus=b.shear_modulus,
                  shear_coefficient=s.shear_coefficient, theory=b.theory, mass=b.mass)
    if frame.dimension == 2:
        return plane_frame_matrices(p0, p1, second_moment=s.second_moment, **common)
    return space_frame_matrices(p0, p1, second_moment_y=s.second_moment_y, second_moment_z=s.second_moment,
                                torsion_constant=s.torsion_constant, orientation=b.orientation, **common)


def _point_parts(frame, K, M, dofs):
    import scipy.sparse as sp

    index = {d: i for i, d in enumerate(dofs)}
    n = len(dofs)
    dm = np.zeros(n)
    for node, mass, rot in frame.masses:
        if node not in frame.nodes:
            raise ModelError(frame._ctx(f"mass: unknown node {node!r}"))
        for d in frame.node_dofs:
            lab = f"{node}.{d}"
            if lab in index:
                dm[index[lab]] += rot if d in ROTATIONS else mass
    if np.any(dm):
        M = M + sp.diags(dm)
    parts = {"spring": [], "damper": []}
    for kind, items in (("spring", frame.springs), ("damper", frame.dampers)):
        for dof, to, value in items:
            ends = [dof] + ([to] if to else [])
            for e in ends:
                if e not in index:
                    raise ModelError(frame._ctx(f"{kind} on {e!r}: not a free dof of this frame"))
            g = np.zeros(n)
            g[index[dof]] = 1.0
            if to:
                g[index[to]] -= 1.0
            nz = np.flatnonzero(g)
            parts[kind].append((nz, value * np.outer(g[nz], g[nz])))

    def scatter(items):
        if not items:
            return sp.csr_matrix((n, n))
        r = np.concatenate([np.repeat(z, len(z)) for z, _ in items])
        c = np.concatenate([np.tile(z, len(z)) for z, _ in items])
        return sp.coo_matrix((np.concatenate([v.ravel() for _, v in items]), (r, c)), shape=(n, n)).tocsr()

    K = K + scatter(parts["spring"]) if parts["spring"] else K
    return K, M, scatter(parts["damper"])


def _base_stiffness(frame, labels, free_index, a, c, ke, bases, n):
    """K_b = −K_qu summed over the held dofs that follow each base (rigid support motion)."""
    if not bases:
        return None
    nd = len(frame.node_dofs)
    gdof = np.concatenate([a[:, None] * nd + np.arange(nd), c[:, None] * nd + np.arange(nd)], axis=1)
    r_all = np.repeat(gdof, gdof.shape[1], axis=1).ravel()
    c_all = np.tile(gdof, (1, gdof.shape[1])).ravel()
    k_all = ke.ravel()
    kb = np.zeros((n, len(bases)))
    follow = np.full(len(labels), -1)
    for lab, base in frame.supports.items():
        if base:
            follow[labels.index(lab)] = bases.index(base)
    fr, bc = free_index[r_all], follow[c_all]
    keep = (fr >= 0) & (bc >= 0)
    np.add.at(kb, (fr[keep], bc[keep]), -k_all[keep])
    return kb


def add_frame_to_model(frame, model):
    """Put ``frame``'s beams, supports, point masses, springs and dampers into a builder
    :class:`~vibrolab.model.builder.Model` as matrix elements (``Model.add_element``), so they
    combine with rigid bodies, masses, bases and everything else the builder offers.

    Held dofs are left out; a held dof that follows a base becomes that base's column
    (K_b = −K_qu, the builder's rule).  Returns the list of dof labels added."""
    names, pos, groups = _mesh(frame)
    nd = len(frame.node_dofs)
    labels = [f"{n}.{d}" for n in names for d in frame.node_dofs]
    extra = {}
    for node, mass, rot in frame.masses:
        for d in frame.node_dofs:
            extra[f"{node}.{d}"] = extra.get(f"{node}.{d}", 0.0) + (rot if d in ROTATIONS else mass)
    added = []
    for lab in labels:
        if lab not in frame.supports:
            kind = "rotation" if lab.rsplit(".", 1)[1] in ROTATIONS else "translation"
            model.add_dof(lab, kind=kind, inertia=extra.get(lab, 0.0))
            added.append(lab)
    for base in sorted({b for b in frame.supports.values() if b}):
        if base not in model._base_index:
            model.add_base(base)
    for b, a, c in groups:
        ke, me = _element_matrices(frame, b, pos[a], pos[c])
        for e in range(len(a)):
            local = [labels[a[e] * nd + k] for k in range(nd)] + [labels[c[e] * nd + k] for k in range(nd)]
            free = [lab for lab in local if lab not in frame.supports]
            bases = sorted({frame.supports[lab] for lab in local if frame.supports.get(lab)})
            coords = free + bases
            s = np.zeros((len(coords), len(local)))
            for i, lab in enumerate(local):
                target = lab if lab not in frame.supports else frame.supports[lab]
                if target in coords:
                    s[coords.index(target), i] = 1.0
            if not free:
                continue
            sf = s[: len(free)]
            model.add_element(f"{b.name}[{e + 1}]", free, stiffness=s @ ke[e] @ s.T, mass=sf @ me[e] @ sf.T,
                              bases=bases)
    for kind, items in (("spring", frame.springs), ("damper", frame.dampers)):
        for i, (dof, to, value) in enumerate(items, start=1):
            between = (dof, to or "ground")
            (model.add_spring if kind == "spring" else model.add_damper)(f"{kind}_{dof}_{i}", between, value)
    if any(frame.rayleigh):
        model.set_rayleigh_damping(*frame.rayleigh)
    return added
