"""Vectorised sparse assembly of a :class:`~vibrolab.model.frame.Frame` (see frame.py).

The direct stiffness method (Cook et al., *Concepts and Applications of FEA*, 4th ed., §2.5:
the global matrix is the sum of the element matrices at their dofs) done as whole-array
operations, with no Python loop per element:

1. the mesh: element end nodes as two index arrays (interior nodes of a beam in one go);
2. the sparsity pattern of the free-dof matrices, found once for K and M from the 4·n_el
   node-pair keys;
3. the element matrices of every beam that shares a theory and a mass kind, one vectorised
   call per chunk of elements (``beam.space_frame_blocks``), added at their places in the
   CSR data (``frame_scatter`` has this array work).
"""

from __future__ import annotations

from itertools import compress
from operator import attrgetter

import numpy as np

from ..exceptions import ModelError
from .beam import plane_frame_matrices, space_frame_matrices
from .frame_records import BeamRecords, NodePositions
from .frame_scatter import assemble_blocks, with_pattern
from .system import System, adopting_matrices

ROTATIONS = {"rx", "ry", "rz"}
#: Largest mesh assembled, in element-matrix entries (elements × (2 × dofs per node)²).  Measured
#: on the shared 2-core machine, CPU time and peak RSS of ``Frame.build``: at 2**23, a plane frame
#: of 233,000 elements builds in 1.1 s within 571 MB (a space frame: 58,000 elements); the old
#: 2**25 let a plane frame of 932,000 elements take 7.6 s and 2.0 GB, a space frame 1.5 GB.
MAX_ELEMENT_ENTRIES = 2**23


_COLUMNS = ("name", "start", "end", "n_elements", "theory", "mass", "section", "youngs_modulus", "density",
            "shear_modulus", "orientation")


def _beam_columns(frame):
    """Each beam attribute as a list: one C-level pass per attribute, no tuple per beam."""
    return {k: list(map(attrgetter(k), frame.beams)) for k in _COLUMNS}


def _mesh(frame, cols):
    """(node names, positions (n_nodes, dim), element start and end node indices, the beam of
    each element).  Nodes are the user's, then each beam's interior nodes ``<beam>.1 …`` in
    beam order, at p₀ + (p₁ − p₀)·i/n."""
    names = list(frame.nodes)
    index = {n: i for i, n in enumerate(names)}
    pos = np.array(list(frame.nodes.values()), dtype=float).reshape(len(names), frame.dimension)
    start = np.array(list(map(index.__getitem__, cols["start"])), dtype=np.int64)
    end = np.array(list(map(index.__getitem__, cols["end"])), dtype=np.int64)
    count = np.array(cols["n_elements"], dtype=np.int64)
    beam = np.repeat(np.arange(len(count)), count)
    if np.all(count == 1):  # the common case of big frames: no interior nodes
        return names, pos, start, end, beam
    multi = np.flatnonzero(count > 1)
    inner = count[multi] - 1
    first = np.zeros(len(count), dtype=np.int64)  # index of each beam's interior node 1
    first[multi] = len(names) + np.cumsum(inner) - inner
    names += [f"{cols['name'][k]}.{i}" for k in multi.tolist() for i in range(1, int(count[k]))]
    owner = np.repeat(multi, inner)
    i = np.arange(len(owner)) - (first[owner] - len(index)) + 1  # 1 … n−1 along each beam
    p0, p1 = pos[start[owner]], pos[end[owner]]
    pos = np.concatenate([pos, p0 + (p1 - p0) * i[:, None] / count[owner][:, None]])
    j = np.arange(len(beam)) - np.repeat(np.cumsum(count) - count, count)  # element number along its beam
    a = np.where(j == 0, start[beam], first[beam] + j - 1)
    c = np.where(j == count[beam] - 1, end[beam], first[beam] + j)
    return names, pos, a, c, beam


def assemble_frame(frame) -> System:
    """Sparse M, K (and C, K_b, C_b for supports that follow a base) of ``frame``."""
    if not frame.beams:
        raise ModelError(frame._ctx("frame has no beams"))
    from ..validation import require_size

    node_dofs = frame.node_dofs
    nd = len(node_dofs)
    cols = _beam_columns(frame)
    require_size(sum(cols["n_elements"]) * (2 * nd) ** 2, "beam element matrix entries",
                 limit=MAX_ELEMENT_ENTRIES, what="matrix entries", where=frame._ctx(frame.name or "frame"),
                 error=ModelError, cost=f"{MAX_ELEMENT_ENTRIES // (2 * nd) ** 2:,} elements of this frame, "
                                       "at most ~0.6 GB to build")
    names, pos, a, c, beam = _mesh(frame, cols)
    held = _held(frame, names)
    suffixes = [f".{d}" for d in node_dofs]  # node_dofs is a property: read once, not per node
    labels = [n + s for n in names for s in suffixes]
    keep = (~held).tolist()
    dofs = list(compress(labels, keep))
    n = len(dofs)
    if n == 0:
        raise ModelError(frame._ctx("every dof is supported; nothing can move"))
    bases = sorted({b for b in frame.supports.values() if b})
    follow = np.full(len(labels), -1)
    for lab, base in frame.supports.items():
        if base:
            follow[labels.index(lab)] = bases.index(base)
    K, M, kb = assemble_blocks(frame, cols, pos, a, c, beam, held, follow, len(bases))
    K, M, C = _point_parts(frame, K, M, dofs)
    alpha, beta = frame.rayleigh
    if (alpha or beta) and not (frame.masses or frame.springs or frame.dampers):  # C = αM + βK on K's pattern
        c = beta * K.data if beta else alpha * M.data
        if alpha and beta:
            c += alpha * M.data
        C = with_pattern(c, K.indices, K.indptr)
    elif alpha or beta:
        parts = [x for x in (C if C.nnz else None, alpha * M if alpha else None, beta * K if beta else None)
                 if x is not None]
        C = parts[0]
        for x in parts[1:]:
            C = C + x
    pattern = ["rotation" if d in ROTATIONS else "translation" for d in frame.node_dofs]
    kinds = list(compress(pattern * len(names), keep))
    # one System construction (System.replace would validate and copy the matrices again);
    # the matrices were made here for it alone, so it takes them without a copy
    with adopting_matrices():
        return System(dofs=tuple(dofs), mass_matrix=M, stiffness_matrix=K, damping_matrix=C,
                      dof_kinds=tuple(kinds), bases=tuple(bases), base_stiffness=kb,
                      base_damping=np.zeros((n, len(bases))) if bases else None, name=frame.name,
                      metadata=_metadata(frame, cols, pos))


def _held(frame, names):
    """(n_nodes·nd,) True where a support holds the dof."""
    nd = len(frame.node_dofs)
    index = {name: i for i, name in enumerate(names)}
    at = {d: k for k, d in enumerate(frame.node_dofs)}
    held = np.zeros(len(names) * nd, dtype=bool)
    for lab in frame.supports:
        node, _, d = lab.rpartition(".")
        if node not in index or d not in at:
            raise ModelError(frame._ctx(f"support on unknown dof {lab!r}"))
        held[index[node] * nd + at[d]] = True
    return held


def _metadata(frame, cols, pos):
    beams = BeamRecords(cols, cols["section"])  # column-wise: no dict per beam (frame_records.py)
    return {"frame": {"dimension": frame.dimension, "nodes": NodePositions(frame.nodes, pos[:len(frame.nodes)]),
                      "beams": beams, "supports": dict(frame.supports),
                      # point parts, for drawings (report schematic): [node, kg, kg·m²], [dof, dof | None, value]
                      "masses": [[node, float(m), float(j)] for node, m, j in frame.masses],
                      "springs": [[a, b, float(k)] for a, b, k in frame.springs],
                      "dampers": [[a, b, float(c)] for a, b, c in frame.dampers]}}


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

    n = len(dofs)
    if not (frame.masses or frame.springs or frame.dampers):
        return K, M, sp.csr_matrix((n, n))
    index = {d: i for i, d in enumerate(dofs)}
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


def add_frame_to_model(frame, model):
    """Put ``frame``'s beams, supports, point masses, springs and dampers into a builder
    :class:`~vibrolab.model.builder.Model` as matrix elements (``Model.add_element``), so they
    combine with rigid bodies, masses, bases and everything else the builder offers.

    Held dofs are left out; a held dof that follows a base becomes that base's column
    (K_b = −K_qu, the builder's rule).  Returns the list of dof labels added."""
    names, pos, a_all, c_all, _ = _mesh(frame, _beam_columns(frame))
    bounds = np.cumsum([0] + [b.n_elements for b in frame.beams])
    nd = len(frame.node_dofs)
    suffixes = [f".{d}" for d in frame.node_dofs]
    labels = [n + s for n in names for s in suffixes]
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
    for k, b in enumerate(frame.beams):
        a, c = a_all[bounds[k]:bounds[k + 1]], c_all[bounds[k]:bounds[k + 1]]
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
