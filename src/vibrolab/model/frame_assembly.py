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
        p0, p1 = frame.nodes[b.start], frame.nodes[b.end]
        inner = [f"{b.name}.{i}" for i in range(1, b.n_elements)]
        for i, label in enumerate(inner, start=1):
            index[label] = len(names)
            names.append(label)
            pos.append(p0 + (p1 - p0) * i / b.n_elements)
        chain = np.array([index[b.start]] + [index[x] for x in inner] + [index[b.end]])
        groups.append((b, chain[:-1], chain[1:]))
    return names, np.array(pos), groups


def _scatter(rows, cols, data, n):
    import scipy.sparse as sp

    keep = (rows >= 0) & (cols >= 0)
    return sp.coo_matrix((data[keep], (rows[keep], cols[keep])), shape=(n, n)).tocsr()


def assemble_frame(frame) -> System:
    """Sparse M, K (and C, K_b, C_b for supports that follow a base) of ``frame``."""
    import scipy.sparse as sp

    if not frame.beams:
        raise ModelError(frame._ctx("frame has no beams"))
    from ..validation import require_size

    nd = len(frame.node_dofs)
    require_size(sum(b.n_elements for b in frame.beams) * (2 * nd) ** 2, "beam element matrix entries",
                 limit=2**25, what="matrix entries", where=frame._ctx(frame.name or "frame"), error=ModelError)
    names, pos, groups = _mesh(frame)
    labels = [f"{n}.{d}" for n in names for d in frame.node_dofs]
    unknown = [s for s in frame.supports if s not in labels]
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
    rows, cols, kd, md = [], [], [], []
    full_k = []
    for b, a, c in groups:
        ke, me = _element_matrices(frame, b, pos[a], pos[c])
        gdof = np.concatenate([a[:, None] * nd + np.arange(nd), c[:, None] * nd + np.arange(nd)], axis=1)
        r = np.repeat(gdof, gdof.shape[1], axis=1).ravel()
        q = np.tile(gdof, (1, gdof.shape[1])).ravel()
        rows.append(r), cols.append(q), kd.append(ke.ravel()), md.append(me.ravel())
    r_all, c_all = np.concatenate(rows), np.concatenate(cols)
    k_all, m_all = np.concatenate(kd), np.concatenate(md)
    fr, fc = free_index[r_all], free_index[c_all]
    K = _scatter(fr, fc, k_all, n)
    M = _scatter(fr, fc, m_all, n)
    K, M, C = _point_parts(frame, K, M, dofs)
    kb = _base_stiffness(frame, labels, free_index, r_all, c_all, k_all, bases, n)
    alpha, beta = frame.rayleigh
    if alpha or beta:
        C = C + alpha * M + beta * K
    kinds = ["rotation" if d.rsplit(".", 1)[1] in ROTATIONS else "translation" for d in dofs]
    system = System.from_matrices(M, K, C, dofs, name=frame.name, dof_kinds=kinds, bases=bases,
                                  base_stiffness=kb, base_damping=np.zeros((n, len(bases))) if bases else None)
    meta = {"frame": {"dimension": frame.dimension, "nodes": {k: v.tolist() for k, v in frame.nodes.items()},
                      "beams": [{"name": b.name, "start": b.start, "end": b.end, "n_elements": b.n_elements,
                                 "theory": b.theory, "mass": b.mass, "section": b.section.to_dict()}
                                for b in frame.beams],
                      "supports": dict(frame.supports),
                      # point parts, for drawings (report schematic): [node, kg, kg·m²], [dof, dof | None, value]
                      "masses": [[node, float(m), float(j)] for node, m, j in frame.masses],
                      "springs": [[a, b, float(k)] for a, b, k in frame.springs],
                      "dampers": [[a, b, float(c)] for a, b, c in frame.dampers]}}
    return system.replace(metadata=meta)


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

    return K + scatter(parts["spring"]), M, scatter(parts["damper"])


def _base_stiffness(frame, labels, free_index, r_all, c_all, k_all, bases, n):
    """K_b = −K_qu summed over the held dofs that follow each base (rigid support motion)."""
    if not bases:
        return None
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
