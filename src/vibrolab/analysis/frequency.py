"""Frequency response functions: receptance, mobility, accelerance, transmissibility.

For harmonic motion q = Q e^{iωt} the equations M q'' + C q' + K q = F + K_b u + C_b u' give

    (K − ω² M + iω C) Q = F + (K_b + iω C_b) U

(Ewins, *Modal Testing*, 2nd ed., §2.3; Rao, *Mechanical Vibrations*, 6th ed., §6.14).
The receptance is Q/F (or Q/U, the motion transmissibility, for a base input); mobility and
accelerance multiply it by iω and (iω)² = −ω² (Ewins §2.1, Table 2.1).

Inputs are dof labels (a unit force, or a unit moment on a rotation) and base names (a unit
base displacement).  Outputs are dof labels, rigid-body point names (``system.points[name] @
q``) and element names, whose output is the element deformation δ = g·Q + h·U — suspension
travel, tyre deflection — including the base term h·U for base inputs.

The solve is exact on every path; which one runs is chosen from the model's structure
(see :mod:`vibrolab.analysis._frf_paths` and :func:`choose_path`).
"""

from __future__ import annotations

import numpy as np

from ..exceptions import ModelError, ParameterError
from . import _frf_paths as paths
from .eigen import _is_sparse, bandwidths, is_symmetric
from .frequency_result import FrequencyResponse  # noqa: F401  (the result; importable from here as before)

QUANTITIES = {"receptance": 0, "mobility": 1, "accelerance": 2}
METHODS = ("auto", "direct", "banded", "banded-loop", "sparse", "modal", "modal-lowrank", "state-space")
#: Largest FRF result (complex values: frequencies × outputs × inputs) built in memory.
MAX_RESULT_VALUES = 2**24
#: With at least this many frequencies a dense non-proportional model uses complex modes
#: (one 2n×2n eigen-solution) instead of an LU per frequency, after a check against it.
STATE_SPACE_MIN_FREQUENCIES = 50
#: Up to this bandwidth the LAPACK tridiagonal solver (zgtsv) is used.
VECTORISED_BANDWIDTH = 1
#: Largest number of non-proportional dashpots handled by the low-rank (Woodbury) path.
MAX_LOWRANK = 32
#: Largest model for which a dense eigen-decomposition is tried for the modal paths.
MAX_MODAL_DOFS = 1500


# ---------------------------------------------------------------------------- inputs/outputs
def _names(value, default, name: str, where: str = "frequency response"):
    """The names given for ``name`` (``inputs``/``outputs``) as a tuple; one name listed twice is
    refused (it would be a second copy of the same row or column, as if it were another)."""
    if value is None:
        return tuple(default)
    if isinstance(value, str):
        return (value,)
    names = tuple(str(v) for v in value)
    seen = set()
    for v in names:
        if v in seen:
            raise ParameterError(f"{where}: {name} lists {v!r} twice; give each name once")
        seen.add(v)
    return names


def require_result_size(system, f, inputs, outputs, where: str) -> int:
    """Refuse, before solving, an FRF of more than :data:`MAX_RESULT_VALUES` complex values, or
    more solved values per frequency (dofs × inputs) than that."""
    from ..validation import require_size

    cost = (f"{MAX_RESULT_VALUES * 16 / 2**30:g} GiB of complex values; pass fewer frequencies, inputs or outputs "
            "- they default to every dof")
    require_size(system.n_dof * len(inputs), f"dofs × inputs = {system.n_dof:,} × {len(inputs):,}", MAX_RESULT_VALUES,
                 what="solved values per frequency", where=where, cost=cost)
    return require_size(f.size * len(outputs) * len(inputs),
                        f"frequency_hz × outputs × inputs = {f.size:,} × {len(outputs):,} × {len(inputs):,}",
                        MAX_RESULT_VALUES, what="FRF values", where=where, cost=cost)


def _resolve_inputs(system, inputs):
    """B0, B1 (n, n_in), base index per input (or −1), input unit per input."""
    n = system.n_dof
    B0 = np.zeros((n, len(inputs)))
    B1 = np.zeros((n, len(inputs)))
    base_idx = []
    units = []
    Kb, Cb = np.asarray(system.base_stiffness), np.asarray(system.base_damping)
    dof_index = {d: i for i, d in enumerate(system.dofs)}
    for j, name in enumerate(inputs):
        if name in dof_index:
            i = dof_index[name]
            B0[i, j] = 1.0
            base_idx.append(-1)
            units.append("N*m" if system.dof_kinds[i] == "rotation" else "N")
        elif name in system.bases:
            b = system.bases.index(name)
            B0[:, j] = Kb[:, b]
            B1[:, j] = Cb[:, b]
            base_idx.append(b)
            units.append("m")
        else:
            raise ModelError(
                f"frequency response: unknown input {name!r}; inputs are dofs {list(system.dofs)}"
                f" or base inputs {list(system.bases) or 'none'}"
            )
    return B0, B1, base_idx, units


#: An output name may say what it names, where a dof, a point and an element share one name (the
#: ``tmd`` model's dof and strut are both "absorber"): ``dof:absorber``, ``element:absorber``.
#: Unqualified, a dof wins over a point, a point over an element.
OUTPUT_KINDS = ("dof", "point", "element")


def _output_kind(name: str):
    kind, sep, rest = name.partition(":")
    return (kind, rest) if sep and kind in OUTPUT_KINDS else (None, name)


def _resolve_outputs(system, outputs):
    """Output rows R (sparse CSR, n_out × n), feedthrough H (n_out × n_base), output units."""
    import scipy.sparse as sp

    n = system.n_dof
    rows, cols, vals = [], [], []
    H = np.zeros((len(outputs), len(system.bases)))
    units = []
    element_names = {e.name for e in system.elements}
    dof_index = {d: i for i, d in enumerate(system.dofs)}
    for o, given in enumerate(outputs):
        kind, name = _output_kind(given)
        if name in dof_index and kind in (None, "dof"):
            i = dof_index[name]
            rows.append(o), cols.append(i), vals.append(1.0)
            units.append("rad" if system.dof_kinds[i] == "rotation" else "m")
            continue
        if name in system.points and kind in (None, "point"):
            vec = np.asarray(system.points[name], dtype=float)
            unit = "m"
        elif name in element_names and kind in (None, "element"):
            e = system.element(name)
            vec = np.asarray(e.dof_vector, dtype=float)
            if e.base_vector.size:
                H[o] = e.base_vector
            unit = "rad" if e.torsional else "m"
        else:
            raise ModelError(
                f"frequency response: unknown output {given!r}; outputs are dofs {list(system.dofs)}, "
                f"points {sorted(system.points) or 'none'} or elements {sorted(element_names) or 'none'}"
            )
        nz = np.flatnonzero(vec)
        rows.extend([o] * len(nz)), cols.extend(nz.tolist()), vals.extend(vec[nz].tolist())
        units.append(unit)
    R = sp.csr_matrix((vals, (rows, cols)), shape=(len(outputs), n))
    return R, H, units


def _unit(out_unit: str, in_unit: str, power: int) -> str:
    num = out_unit + ("" if power == 0 else "/s" if power == 1 else "/s^2")
    den = f"({in_unit})" if "*" in in_unit else in_unit
    return f"{num}/{den}"


# ---------------------------------------------------------------------------- structure
def _nonproportional_dampers(system, phi):
    """(d_p, G, c) when C = C_p + G diag(c) Gᵀ with C_p diagonal in the modes and few dampers."""
    dampers = [e for e in system.elements if e.kind == "damper" and e.value]
    if not dampers or len(dampers) > MAX_LOWRANK:
        return None
    G = np.column_stack([np.asarray(e.dof_vector, dtype=float) for e in dampers])
    c = np.array([e.value for e in dampers])
    C = system.damping_matrix
    U = phi.T @ G
    D = phi.T @ (C @ phi) - (U * c) @ U.T
    diag = np.diag(D).copy()
    scale = max(np.abs(phi.T @ (C @ phi)).max(initial=0.0), 1e-300)
    off = D - np.diag(diag)
    if np.abs(off).max(initial=0.0) > 1e-10 * scale:
        return None
    return diag, G, c


def _modal_data(system):
    """All real modes (ω², Φ), or None when K/M are not symmetric or too large."""
    from .eigen import real_modes

    if system.n_dof > MAX_MODAL_DOFS:
        return None
    if not (is_symmetric(system.mass_matrix) and is_symmetric(system.stiffness_matrix)):
        return None
    w2, phi, _ = real_modes(system, None, "auto")
    # rigid-body modes keep their round-off ω² ≈ 0 (clipped at 0); nothing else is altered
    return np.clip(w2, 0.0, None), phi


def choose_path(system) -> str:
    """The exact FRF path for the model's structure (cheapest first):

    1. ``banded``: tridiagonal Z (chains, and sparse models after reverse Cuthill–McKee);
    2. ``modal``: damping diagonal in the real modes (proportional, Rayleigh, modal);
    3. ``modal-lowrank``: real modes + Woodbury for up to 32 non-proportional dashpots;
    4. ``banded-loop``: a band up to n/10; 5. ``sparse``: SuperLU; 6. ``direct``: dense —
    replaced by ``state-space`` (complex-mode superposition) for 50 or more frequencies when
    it matches the dense solve at five check frequencies.
    """
    return _plan(system)[0]


def _plan(system):
    M, C, K = system.mass_matrix, system.damping_matrix, system.stiffness_matrix
    n = system.n_dof
    if n <= 8:
        return "direct", None
    kl, ku = bandwidths(M, C, K)
    if max(kl, ku) <= VECTORISED_BANDWIDTH:
        return "banded", (None, kl, ku)
    perm = None
    if _is_sparse(K):
        perm = _rcm(M, C, K)
        kl2, ku2 = bandwidths(*(_permute(a, perm) for a in (M, C, K)))
        if max(kl2, ku2) <= VECTORISED_BANDWIDTH:
            return "banded", (perm, kl2, ku2)
        if max(kl2, ku2) < max(kl, ku):
            kl, ku = kl2, ku2
        else:
            perm = None
    kind = _damping_kind(system)
    md = _modal_data(system) if kind != "general" else None
    if md is not None:
        w2, phi = md
        from .modal import modal_damping

        d, proportional = modal_damping(system, phi)
        if proportional:
            return "modal", (w2, phi, d)
        lr = _nonproportional_dampers(system, phi)
        if lr is not None and is_symmetric(C, 1e-10):
            return "modal-lowrank", (w2, phi) + lr
    if max(kl, ku) <= n // 10:
        return "banded-loop", (perm, kl, ku)
    if _is_sparse(K):
        return "sparse", None
    return "direct", None


def _frobenius_inner(a, b) -> float:
    if _is_sparse(a) or _is_sparse(b):
        import scipy.sparse as sp

        return float(sp.csr_matrix(a).multiply(sp.csr_matrix(b)).sum())
    return float(np.vdot(np.asarray(a), np.asarray(b)).real)


def _is_rayleigh(C, M, K) -> bool:
    """Whether C = αM + βK to 1e-10 (least squares on the entries, O(nnz))."""
    cc = _frobenius_inner(C, C)
    if cc == 0.0:
        return True
    G = np.array([[_frobenius_inner(M, M), _frobenius_inner(M, K)], [_frobenius_inner(M, K), _frobenius_inner(K, K)]])
    rhs = np.array([_frobenius_inner(M, C), _frobenius_inner(K, C)])
    try:
        alpha, beta = np.linalg.solve(G, rhs)
    except np.linalg.LinAlgError:
        return False
    resid = C - alpha * M - beta * K
    return _frobenius_inner(resid, resid) <= 1e-20 * cc


def _damping_kind(system) -> str:
    """Cheap (O(nnz)) screen before any eigen-solution: ``"proportional"`` (none, Rayleigh,
    modal ratios), ``"lowrank"`` (a proportional part plus a few dashpot elements), or
    ``"general"``.  The modal paths verify proportionality again on the modes."""
    M, C, K = system.mass_matrix, system.damping_matrix, system.stiffness_matrix
    dampers = [e for e in system.elements if e.kind == "damper" and e.value]
    if system.modal_damping_ratios is not None and not dampers:
        return "proportional"
    if _is_rayleigh(C, M, K):
        return "proportional"
    if dampers and len(dampers) <= MAX_LOWRANK:
        G = np.column_stack([np.asarray(e.dof_vector, dtype=float) for e in dampers])
        c = np.array([e.value for e in dampers])
        rest = _minus_lowrank(C, G, c)
        if system.modal_damping_ratios is not None or _is_rayleigh(rest, M, K):
            return "lowrank"
    return "general"


def _minus_lowrank(C, G, c):
    if _is_sparse(C):
        import scipy.sparse as sp

        Gs = sp.csr_matrix(G)
        return C - Gs @ sp.diags(c) @ Gs.T
    return np.asarray(C) - (G * c) @ G.T


def _rcm(M, C, K):
    import scipy.sparse as sp
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    pattern = (abs(sp.csr_matrix(K)) + abs(sp.csr_matrix(M)) + abs(sp.csr_matrix(C))).tocsr()
    pattern = pattern + pattern.T
    return np.asarray(reverse_cuthill_mckee(pattern.tocsr(), symmetric_mode=True))


def _permute(A, perm):
    if perm is None:
        return A
    if _is_sparse(A):
        return A.tocsr()[perm][:, perm]
    return np.asarray(A)[np.ix_(perm, perm)]


# ---------------------------------------------------------------------------- main entry
def frequency_response(system, frequency_hz, *, inputs=None, outputs=None, quantity: str = "receptance",
                       method: str = "auto") -> FrequencyResponse:
    """FRF matrix of a system at the given frequencies.

    Parameters
    ----------
    system : System
        The linear model.
    frequency_hz : array_like
        Frequencies f, Hz (finite, >= 0), shape (n_f,).
    inputs : sequence of str, optional
        Dof labels (unit force or moment) and base names (unit base displacement).
        Default: every dof.
    outputs : sequence of str, optional
        Dof labels, point names and element names (element deformation).  Default: every dof.
        Where names are shared, ``"dof:NAME"``, ``"point:NAME"`` or ``"element:NAME"`` says
        which is meant (unqualified: a dof, else a point, else an element).
    quantity : str, optional
        ``"receptance"`` (m/N), ``"mobility"`` (m/s/N) or ``"accelerance"`` (m/s²/N).
    method : str, optional
        ``"auto"`` (the fastest exact path for the structure) or one of ``"direct"`` (dense
        reference), ``"banded"``, ``"banded-loop"``, ``"sparse"``, ``"modal"`` (proportional
        damping only), ``"modal-lowrank"``, ``"state-space"`` (complex modes).

    Returns
    -------
    FrequencyResponse
        Complex ``values`` shaped (n_outputs, n_inputs, n_f).

    Raises
    ------
    ParameterError
        An unknown ``quantity``/``method``, a method that does not suit the model,
        frequencies that are negative, non-finite or not 1-D, or more than
        :data:`MAX_RESULT_VALUES` FRF values (frequencies × outputs × inputs).
        A name listed twice in ``inputs`` or in ``outputs``.
    ModelError
        An unknown input or output name.

    Notes
    -----
    H(ω) = (K − ω²M + iωC)⁻¹ (Ewins, *Modal Testing*, 2nd ed., §2.3; Rao, *Mechanical
    Vibrations*, 6th ed., §6.14); mobility is iωH and accelerance −ω²H (Ewins §2.1).

    Examples
    --------
    An SDOF m = 1 kg, k = 400 N/m, c = 4 N·s/m (ωn = 20 rad/s, ζ = 0.1): H(0) = 1/k and
    the amplitude at ωn is 1/(c ωn).

    >>> import math
    >>> import vibrolab as vl
    >>> s = vl.System.from_matrices(1.0, 400.0, damping=4.0, dofs=["x"])
    >>> frf = vl.frequency_response(s, [0.0, 20.0 / (2 * math.pi)])
    >>> frf.values.shape, frf.unit("x", "x")
    ((1, 1, 2), 'm/N')
    >>> abs(frf["x", "x"]).round(6).tolist()
    [0.0025, 0.0125]
    """
    if quantity not in QUANTITIES:
        raise ParameterError(f"quantity must be one of {list(QUANTITIES)}, got {quantity!r}")
    if method not in METHODS:
        raise ParameterError(f"method must be one of {list(METHODS)}, got {method!r}")
    f = _frequencies(frequency_hz)
    inputs = _names(inputs, system.dofs, "inputs")
    outputs = _names(outputs, system.dofs, "outputs")
    if not inputs or not outputs:
        raise ParameterError("frequency response: at least one input and one output are needed")
    require_result_size(system, f, inputs, outputs, "frequency response")
    B0, B1, base_idx, in_units = _resolve_inputs(system, inputs)
    R, H, out_units = _resolve_outputs(system, outputs)
    omega = 2.0 * np.pi * f
    path, data = _plan(system) if method == "auto" else _forced_plan(system, method)
    path, values = _solve(system, path, data, method == "auto", B0, B1, R, omega)
    return _response(system, f, values, inputs, outputs, quantity, path, base_idx, H, in_units, out_units)


def _response(system, f, values, inputs, outputs, quantity, method, base_idx, H, in_units, out_units):
    """The FrequencyResponse of receptances ``values`` (n_out, n_in, n_f) solved at ``f`` (Hz):
    adds the feedthrough of base motion into element deformations (δ = g·Q + h·U), converts to
    ``quantity`` (× (iω)^p: p = 1 mobility, 2 accelerance; Ewins, *Modal Testing*, 2nd ed., §2.7)
    and labels the units.  Shared by :func:`frequency_response` and the truncated modal FRF."""
    for j, b in enumerate(base_idx):
        if b >= 0 and np.any(H[:, b]):
            values[:, j, :] += H[:, b][:, None]
    power = QUANTITIES[quantity]
    if power:
        values = values * (1j * (2.0 * np.pi * f))[None, None, :] ** power
    units = [[_unit(ou, iu, power) for iu in in_units] for ou in out_units]
    flat = {u for row in units for u in row}
    return FrequencyResponse(
        frequency_hz=f,
        values=values,
        inputs=inputs,
        outputs=outputs,
        quantity=quantity,
        units=flat.pop() if len(flat) == 1 else units,
        method=method,
        model_name=system.name,
    )


def _frequencies(frequency_hz) -> np.ndarray:
    try:
        f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    except (TypeError, ValueError):
        raise ParameterError(f"frequency_hz must be numbers in Hz, got {frequency_hz!r}") from None
    if f.ndim != 1 or f.size == 0:
        raise ParameterError(f"frequency_hz must be a non-empty 1-D array, got shape {f.shape}")
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        bad = f[~np.isfinite(f) | (f < 0)][0]
        raise ParameterError(f"frequency_hz must be finite and non-negative, got {bad}")
    return f


def _forced_plan(system, method):
    """(path, data) for a solver the caller named, refusing one the model does not allow."""
    M, C, K = system.mass_matrix, system.damping_matrix, system.stiffness_matrix
    if method in ("banded", "banded-loop"):
        kl, ku = bandwidths(M, C, K)
        return method, (None, kl, ku)
    if method not in ("modal", "modal-lowrank"):
        return method, None
    md = _modal_data(system)
    if md is None:
        raise ParameterError(f"method={method!r} needs symmetric M and K with at most {MAX_MODAL_DOFS} dofs")
    w2, phi = md
    from .modal import modal_damping

    d, proportional = modal_damping(system, phi)
    if method == "modal":
        if not proportional:
            raise ParameterError(
                f"method='modal' needs proportional damping; model {system.name!r} has non-proportional "
                "damping (use method='auto' or 'modal-lowrank')"
            )
        return method, (w2, phi, d)
    lr = _nonproportional_dampers(system, phi)
    if lr is None:
        if not proportional:
            raise ParameterError(
                f"method='modal-lowrank' needs C = C_proportional + at most {MAX_LOWRANK} dashpot elements"
            )
        lr = (d, np.zeros((system.n_dof, 0)), np.zeros(0))
    return method, (w2, phi) + lr


def _solve(system, path, data, auto, B0, B1, R, omega):
    """(path used, values (n_out, n_in, n_f)) — a dense plan with many frequencies on a
    mid-sized model is tried by complex modes first (accepted only when it checks out)."""
    M, C, K = system.mass_matrix, system.damping_matrix, system.stiffness_matrix
    if (path == "direct" and auto and len(omega) >= STATE_SPACE_MIN_FREQUENCIES
            and 16 < system.n_dof <= MAX_MODAL_DOFS):
        values = _state_space_checked(M, C, K, B0, B1, R, omega)  # None: not accepted
        if values is not None:
            return "state-space", values
    if path == "state-space":
        values = paths.solve_state_space(M, C, K, B0, B1, R, omega)
        _warn_if_not_exact(values, M, C, K, B0, B1, R, omega, system.name)
        return path, values
    if path == "direct":
        return path, paths.solve_dense(M, C, K, B0, B1, R, omega)
    if path in ("banded", "banded-loop"):
        perm, kl, ku = data
        Mp, Cp, Kp = (_permute(a, perm) for a in (M, C, K))
        b0, b1, Rp = (B0, B1, R) if perm is None else (B0[perm], B1[perm], R[:, perm])
        if path == "banded" and max(kl, ku) <= 1:
            return path, paths.solve_tridiagonal(Mp, Cp, Kp, b0, b1, Rp, omega)
        return path, paths.solve_banded_loop(Mp, Cp, Kp, kl, ku, b0, b1, Rp, omega)
    if path == "sparse":
        return path, paths.solve_sparse(M, C, K, B0, B1, R, omega)
    if path == "modal":
        w2, phi, d = data
        return path, paths.solve_modal(phi, w2, d, B0, B1, R, omega)
    w2, phi, d, G, c = data  # modal-lowrank
    if G.shape[1] == 0:
        return path, paths.solve_modal(phi, w2, d, B0, B1, R, omega)
    return path, paths.solve_modal_lowrank(phi, w2, d, G, c, B0, B1, R, omega)


def _state_space_checked(M, C, K, B0, B1, R, omega):
    """Complex-mode superposition, accepted only if it matches the dense LU solve to 1e-10
    (norm-wise) at five spread frequencies; None when it does not (e.g. a defective pencil
    from rigid-body modes or critical damping) — the caller then solves directly."""
    try:
        values = paths.solve_state_space(M, C, K, B0, B1, R, omega)
    except (np.linalg.LinAlgError, ValueError, ArithmeticError):
        return None
    except Exception as exc:  # SolverError from a singular frequency: let the direct path decide
        if type(exc).__name__ == "SolverError":
            return None
        raise
    idx = np.unique(np.linspace(0, len(omega) - 1, 5).round().astype(int))
    try:
        ref = paths.solve_dense(M, C, K, B0, B1, R, omega[idx])
    except Exception:
        return None
    got = values[:, :, idx]
    err = np.linalg.norm((got - ref).reshape(-1, len(idx)), axis=0)
    scale = np.linalg.norm(ref.reshape(-1, len(idx)), axis=0)
    if not np.all(np.isfinite(got)) or np.any(err > 1e-10 * scale):
        return None
    return values


def _warn_if_not_exact(values, M, C, K, B0, B1, R, omega, name):
    """A forced ``method="state-space"`` is exact only for a diagonalisable state matrix (not at
    a rigid-body Jordan block, critical damping or flutter): compare with the dense solve at
    five spread frequencies and warn above 1e-10 (issue 14 campaign: a free chain gave 3e-7)."""
    import warnings

    from ..exceptions import VibrolabWarning

    idx = np.unique(np.linspace(0, len(omega) - 1, 5).round().astype(int))
    try:
        ref = paths.solve_dense(M, C, K, B0, B1, R, omega[idx])
    except Exception:  # a singular frequency: nothing to compare against
        return
    err = np.linalg.norm((values[:, :, idx] - ref).reshape(-1, len(idx)), axis=0)
    scale = np.linalg.norm(ref.reshape(-1, len(idx)), axis=0)
    worst = float(np.max(err / np.where(scale > 0, scale, 1.0)))
    if not np.isfinite(worst) or worst > 1e-10:
        warnings.warn(f"model {name!r}: state-space FRF differs from the direct solve by {worst:.1e} (the state "
                      "matrix is defective or ill-conditioned, e.g. rigid-body modes); use method='direct' or 'auto'",
                      VibrolabWarning, stacklevel=3)


def default_frequency_range(system, n_points: int = 500):
    """Log-spaced frequencies (Hz) from a decade below the lowest to three times the highest
    non-zero natural frequency (:func:`vibrolab.analysis.defaults.default_frequencies_hz`)."""
    from .defaults import default_frequencies_hz

    return default_frequencies_hz(system, n_points)
