"""Everything the model report shows, computed in one place: ``model_overview(system)``.

The report (``vibrolab report``) only lays out what this returns: the modes (with the modal
analysis' warnings), a frequency response, a time response under a default excitation, the ride
numbers of a vehicle and the symbolic equations of motion.  The defaults are those of
:mod:`vibrolab.analysis.defaults` (time grid, frequency band, all modes), so the report, the CLI
and batch choose alike:

* frequency response: receptance over :func:`~vibrolab.analysis.defaults.default_frequencies_hz`
  from the first base input to the comfort dofs, two more dofs and the suspension/tyre
  elements (a vehicle), or from the model's force dof (``metadata.default_force_dof``, else the
  last dof) to the first four dofs;
* time response on the default grid (twenty samples per period of the highest mode, ten
  periods of the lowest, capped at :data:`MAX_DURATION_S` and :data:`MAX_SAMPLES`):

  - models with base inputs cross a cosine bump (:func:`vibrolab.vehicle.road.bump`,
    :data:`BUMP_HEIGHT_M` × :data:`BUMP_LENGTH_M` at :data:`BUMP_SPEED_M_S`); each input sees it
    at its road position (``metadata.road_inputs``), the front one :data:`BUMP_DELAY_S` in;
  - models with ``metadata.default_force_dof``: a harmonic force (``force_amplitude_n``, at
    ``forcing_frequency_hz``, default 0.8 × the first natural frequency) from rest;
  - others: free response from 1 mm (1 mrad) initial displacement of the last dof;
* ride numbers (vehicles): ISO 8608 class C road (geometric-mean PSD) at 20 m/s,
  frequency-domain :func:`vibrolab.vehicle.ride.ride_random`;
* symbolic equations: :func:`vibrolab.symbolic.cache.equation_lines` (Lagrange derivation,
  cached per model), None above 12 dofs, for FE models (beam elements come as matrices) or for
  models it does not derive.

Finite-element models (:func:`~vibrolab.analysis.defaults.is_fe_model`: beam elements, or more
than 300 dofs) keep the modes that matter (:func:`~vibrolab.analysis.defaults.modes_that_matter`,
``modes_kept`` says which): the modes shown are those, the time grid and band resolve them, the
frequency response is the exact one up to 300 dofs and the truncated one with static correction
above (:func:`~vibrolab.analysis.truncated_frf.truncated_frequency_response`); the time response
is the truncated modal one with static correction
(:func:`~vibrolab.analysis.modal_reduction.reduced_time_response`) at the dofs shown; a beam
model's channels are its force dof and the translations of its named nodes.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

#: Default bump crossed by base-excited models (m, m, m/s, s before the front input meets it).
BUMP_HEIGHT_M = 0.05
BUMP_LENGTH_M = 0.5
BUMP_SPEED_M_S = 10.0
BUMP_DELAY_S = 0.2
#: Caps on the default time grid of the overview (a report, not a study).
MAX_DURATION_S = 60.0
MAX_SAMPLES = 200_000
#: Up to this many dofs × samples the overview simulates by the plain-numpy exact path
#: (``method="reference"``: one matrix exponential and a short loop, ~30 ms for 2,000 steps);
#: beyond, the compiled solver (whose first call costs ~0.4 s of loading) is faster.
REFERENCE_PATH_LIMIT = 12 * 20_000
#: Points of the default frequency response.
FRF_POINTS = 600
#: Ride case of the overview: ISO 8608 class and speed (m/s).
RIDE_ROAD_CLASS = "C"
RIDE_SPEED_M_S = 20.0
#: Above this many dofs the equations are not derived symbolically (the matrices are shown).
MAX_SYMBOLIC_DOFS = 12
#: Elements whose deformation a vehicle's FRF shows, when the model has them.
VEHICLE_ELEMENTS = ("suspension", "suspension_front", "suspension_front_left", "tyre", "tyre_front", "tyre_front_left")


@dataclass(frozen=True)
class ModelOverview:
    """The results a model report lays out (see the module docstring for the defaults).

    ``base_motion`` maps each base input to its displacement (m) on ``time_response.time``;
    ``equations`` is ``(latex lines, plain lines)`` of the symbolic derivation or None."""

    model_name: str
    kind: str
    modes: object
    mode_warnings: tuple
    frf: object
    time_response: object
    excitation: str
    base_motion: dict = field(default_factory=dict)
    ride: object = None
    equations: tuple | None = None
    notes: tuple = ()
    modes_kept: object = None

    def to_dict(self) -> dict:
        return {
            "model": self.model_name,
            "kind": self.kind,
            "modes": self.modes.to_dict(),
            "mode_warnings": list(self.mode_warnings),
            "frequency_response": self.frf.to_dict(),
            "time_response": self.time_response.to_dict(),
            "excitation": self.excitation,
            "ride": None if self.ride is None else self.ride.to_dict(),
            "equations": None if self.equations is None else list(self.equations[1]),
            "notes": list(self.notes),
            "modes_kept": None if self.modes_kept is None else self.modes_kept.to_dict(),
        }

    def summary(self) -> str:
        lines = [f"{self.model_name or 'model'} ({self.kind})", self.modes.summary(), f"time response: {self.excitation}"]
        if self.ride is not None:
            lines.append(self.ride.summary())
        return "\n".join(lines + list(self.mode_warnings) + list(self.notes))

    def plot(self, ax=None, **style):
        """The frequency response with the natural frequencies marked
        (:func:`vibrolab.plotting.modes.plot_frequency_response`); returns the Figure."""
        from ..plotting.modes import plot_frequency_response

        style.setdefault("resonances_hz", self.modes.natural_frequencies_hz)
        return plot_frequency_response(self.frf, ax=ax, **style)


def model_kind(system) -> str:
    """``metadata.kind``, else "vehicle" (road inputs), "base-excited" (bases) or "free"."""
    meta = system.metadata
    return str(meta.get("kind", "vehicle" if meta.get("road_inputs") else ("base-excited" if system.bases else "free")))


def model_overview(system, *, ride: bool = True, equations: bool = True) -> ModelOverview:
    """Modes, frequency response, default time response, ride numbers (vehicles) and symbolic
    equations of ``system`` (see the module docstring).  ``ride``/``equations`` False skip those."""
    from .defaults import is_fe_model as sel_fe, modes_that_matter
    from .modal import modal_analysis

    kind = model_kind(system)
    sel = modes_that_matter(system, excitation_frequency_hz=system.metadata.get("forcing_frequency_hz"))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        modes = modal_analysis(system, n_modes=sel.n_modes if sel.truncated else None)
    mode_warnings = tuple(sorted({str(w.message) for w in caught}))
    inputs, outputs = frf_channels(system, kind)
    frf = _overview_frf(system, overview_frequencies_hz(system, modes, selection=sel), inputs, outputs, sel)
    response, excitation, base, notes = default_time_response(system, kind, modes, selection=sel)
    metrics = ride_numbers(system) if ride and kind == "vehicle" else None
    eqs = None
    if equations and system.n_dof <= MAX_SYMBOLIC_DOFS and not sel_fe(system):
        from ..symbolic.cache import equation_lines

        eqs = equation_lines(system)
    notes = ((sel.note(),) if sel.truncated else ()) + tuple(notes)
    return ModelOverview(system.name, kind, modes, mode_warnings, frf, response, excitation, base, metrics, eqs, notes,
                         sel if sel.truncated else None)


def _overview_frf(system, f, inputs, outputs, sel):
    """The exact receptance, or above :data:`~vibrolab.analysis.defaults.MODES_ALL_UP_TO_DOFS` dofs
    the truncated one on the kept modes (static correction unless there is a rigid-body mode)."""
    from .defaults import MODES_ALL_UP_TO_DOFS
    from .frequency import frequency_response

    if sel.truncated and system.n_dof > MODES_ALL_UP_TO_DOFS:
        from .truncated_frf import truncated_frequency_response

        return truncated_frequency_response(system, f, n_modes=sel.n_modes, inputs=inputs, outputs=outputs,
                                            quantity="receptance", static_correction=sel.n_rigid == 0)
    return frequency_response(system, f, inputs=inputs, outputs=outputs, quantity="receptance")


def frf_channels(system, kind: str) -> tuple[list, list]:
    """(inputs, outputs) of the overview's frequency response (module docstring)."""
    meta = system.metadata
    if system.bases:
        outs = list(meta.get("comfort_dofs") or [])
        outs += [d for d in system.dofs if d not in outs][: max(0, 3 - len(outs))]
        names = {e.name for e in system.elements}
        for el in VEHICLE_ELEMENTS:
            if el in names and el not in outs and len(outs) < 5:  # an element named like a dof: once
                outs.append(el)
        return [system.bases[0]], outs
    dof = meta.get("default_force_dof") or system.dofs[-1 if kind != "forced" else 0]
    if "frame" in meta:  # a beam model: the force dof and the translations of the named nodes
        named = [d for d in system.dofs if d.rsplit(".", 1)[0] in meta["frame"].get("nodes", {})
                 and d.rsplit(".", 1)[1] in ("ux", "uy", "uz")]
        return [dof], list(dict.fromkeys([dof] + named))[:4]
    return [dof], list(system.dofs[:4])


def overview_frequencies_hz(system, modes=None, *, selection=None) -> np.ndarray:
    """The default band of :mod:`.defaults` (a decade below the lowest to three times the
    highest mode), :data:`FRF_POINTS` log-spaced points.  With ``modes`` the lower end is never
    below a decade under the lowest *elastic* mode of the modal analysis, whose rigid-body test
    is exact (a free model's numerically tiny ω of a rigid mode is not a mode to resolve)."""
    from .defaults import default_frequency_range_hz

    lo, hi = default_frequency_range_hz(system, selection=selection)
    if modes is not None:
        f1 = _first_mode_hz(modes, default=None)
        if f1 is not None:
            lo = max(lo, f1 / 10.0)
    return np.logspace(math.log10(lo), math.log10(hi), FRF_POINTS)


def _grid(system, modes, excitation_hz=None, min_duration: float = 0.0, selection=None):
    """Time samples on the default grid (ten periods of the lowest elastic mode of ``modes``),
    at least ``min_duration`` long and capped (module docstring); notes on what was changed."""
    from .defaults import PERIODS_OF_MODE_1, time_grid

    f1 = _first_mode_hz(modes, default=None)
    g = time_grid(system, excitation_frequency_hz=excitation_hz,
                  duration=None if f1 is None else PERIODS_OF_MODE_1 / f1,
                  selection=selection if selection is not None and selection.truncated else None)
    duration, dt, notes = max(g.duration, min_duration), g.time_step, list(g.notes)
    if duration > MAX_DURATION_S:
        duration = MAX_DURATION_S
        notes.append(f"duration capped at {MAX_DURATION_S:g} s")
    if duration / dt > MAX_SAMPLES:
        duration = MAX_SAMPLES * dt
        notes.append(f"duration capped at {MAX_SAMPLES} samples ({duration:.3g} s)")
    return np.arange(int(round(duration / dt)) + 1) * dt, tuple(notes)


def _first_mode_hz(modes, default=1.0):
    """The lowest elastic natural frequency (Hz) of a modal result (rigid modes are 0 there)."""
    f = np.asarray(modes.natural_frequencies_hz, dtype=float)
    f = f[np.isfinite(f) & (f > 0)]
    return float(f.min()) if f.size else default


def _simulate(system, t, selection=None, shown=None, **inputs):
    """Exact time response, by the path that is cheaper at this size (:data:`REFERENCE_PATH_LIMIT`);
    for an FE model the truncated modal one at the ``shown`` dofs (module docstring)."""
    from .time import simulate

    if selection is not None and selection.truncated:
        from .modal_reduction import reduced_time_response

        return reduced_time_response(system, t, n_modes=selection.n_modes, dofs=shown, **inputs)
    small = system.n_dof * t.size <= REFERENCE_PATH_LIMIT and system.n_dof <= MAX_SYMBOLIC_DOFS
    return simulate(system, t, method="reference" if small else "exact", **inputs)


def default_time_response(system, kind: str, modes, *, selection=None):
    """(TimeResponse, description, base motion {base: array}, notes) — the module docstring's
    default excitation on the default grid."""

    meta = system.metadata
    shown = [d for d in frf_channels(system, kind)[1] if d in system.dofs] or list(system.dofs[:6])
    sel = dict(selection=selection, shown=shown)
    if system.bases:
        xs = [float((meta.get("road_inputs") or {}).get(b, {}).get("x", 0.0)) for b in system.bases]
        # the whole bump passes every input, then a second for the response to show
        crossing = BUMP_DELAY_S + (max(xs) - min(xs) + BUMP_LENGTH_M) / BUMP_SPEED_M_S + 1.0
        t, notes = _grid(system, modes, min_duration=crossing, selection=selection)
        base = bump_inputs(system, t, warn=kind == "vehicle")
        desc = (f"Cosine bump {BUMP_HEIGHT_M * 1000:.0f} mm high, {BUMP_LENGTH_M:.1f} m long, crossed at "
                f"{BUMP_SPEED_M_S:.0f} m/s" + (" (rear inputs delayed by wheelbase/speed)" if len(system.bases) > 1 else "")
                + ".")
        return _simulate(system, t, base=base, **sel), desc, base, notes
    if kind == "forced" and meta.get("default_force_dof"):
        dof = meta["default_force_dof"]
        force = float(meta.get("force_amplitude_n", 100.0))
        f_exc = float(meta.get("forcing_frequency_hz", 0.8 * _first_mode_hz(modes)))
        t, notes = _grid(system, modes, excitation_hz=f_exc, selection=selection)
        res = _simulate(system, t, forces={dof: force * np.sin(2 * math.pi * f_exc * t)}, **sel)
        desc = f"Harmonic force {force:g} N at {f_exc:.3g} Hz on {dof}, starting from rest (transient + steady state)."
        return res, desc, {}, notes
    t, notes = _grid(system, modes, selection=selection)
    res = _simulate(system, t, initial_displacement={system.dofs[-1]: 1e-3}, **sel)
    desc = f"Free response from an initial displacement of 1 mm (or 1 mrad) of {system.dofs[-1]}."
    return res, desc, {}, notes


def bump_inputs(system, t, *, warn: bool = True) -> dict:
    """Base displacement of every input crossing the default bump: u_j(t) = h(v t + x_j) with the
    front input reaching the bump :data:`BUMP_DELAY_S` after t = 0 (road positions from the
    model's ``road_inputs``; ``warn`` False silences the missing-position warning of a
    base-excited model that is not a vehicle)."""
    from ..vehicle.ride import road_base_inputs, wheel_inputs
    from ..vehicle.road import bump

    with warnings.catch_warnings():
        if not warn:
            warnings.simplefilter("ignore")
        wheels = wheel_inputs(system)
        front = max(w.x for w in wheels)
        road = bump(BUMP_HEIGHT_M, BUMP_LENGTH_M, start=front + BUMP_DELAY_S * BUMP_SPEED_M_S)
        return road_base_inputs(road, system, BUMP_SPEED_M_S, t)


def ride_numbers(system):
    """Frequency-domain ride metrics on an ISO 8608 class C road at 20 m/s."""
    from ..vehicle.ride import ride_random

    return ride_random(system, RIDE_SPEED_M_S, road_class=RIDE_ROAD_CLASS)
