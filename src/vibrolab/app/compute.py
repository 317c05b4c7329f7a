"""What the workbench page shows, computed by the library for one model state.

A *state* is a plain dict the page keeps (and encodes in its URL fragment)::

    {"model": "quarter-car-2dof",                 # a key of the server's model catalogue
     "params": {"suspension.stiffness": "20 kN/m"},  # overrides: SI numbers or unit strings
     "frf": {"input": "road", "output": "body", "quantity": "receptance"},
     "excitation": {"kind": "bump", "amplitude": "50 mm", "frequency": "2 Hz"}}

:func:`compute_view` turns it into JSON-ready numbers: parameters with their slider ranges,
modes, the schematic with its animation, one FRF, a time response (with ISO 2631 comfort
numbers for vehicles) and, for one-dof models, the SDOF course curves with the worked
solution.  Nothing here is a second implementation: every number comes from
``vibrolab.analysis``, ``vibrolab.vehicle``, ``vibrolab.sdof`` and ``vibrolab.explain``.
"""

from __future__ import annotations

import math
import time as _time
import warnings
from dataclasses import dataclass

import numpy as np

from ..exceptions import VibrolabError
from ..model.parameters import parameter_dimension, parameter_unit

#: slider span: a decade either side of the default for stiffness/damping (log scale), ×0.2–5 else
LOG_SPAN, LINEAR_SPAN = 10.0, 5.0
#: frequencies in the FRF and points in the time response sent to the page
FRF_POINTS, TIME_POINTS = 300, 500
#: the page animates (and lists in the mode menu) at most this many modes; time steps are capped
MAX_ANIMATED_MODES, MAX_STEPS = 12, 4000
EXCITATIONS = ("impulse", "step", "harmonic", "bump", "road")


@dataclass(frozen=True)
class ModelChoice:
    """One entry of the server's catalogue: a library model name or a file the user opened."""

    key: str
    ref: object  # library name (str) or pathlib.Path
    label: str


def parse_overrides(base_system, params) -> tuple[dict, dict]:
    """(SI overrides, {name: one-line message}) for the page's parameter values."""
    from ..units import parse_quantity

    good, errors = {}, {}
    if not isinstance(params, dict):
        return good, {"params": "parameters must be an object of name: value"}
    known = dict(base_system.parameters)
    for name, value in params.items():
        if name not in known:
            errors[str(name)[:80]] = f"unknown parameter {str(name)[:80]!r}"
            continue
        dim = parameter_dimension(base_system, name)
        from ..units import DIMENSIONS

        try:
            v = parse_quantity(value, dim if dim in DIMENSIONS else "dimensionless", name=name)
        except VibrolabError as e:
            errors[name] = str(e)
            continue
        if v < 0 or (v == 0 and dim in ("mass", "inertia")):
            errors[name] = f"{name} must be {'positive' if dim in ('mass', 'inertia') else 'non-negative'}, got {v:g} {parameter_unit(base_system, name)}".rstrip()
            continue
        good[name] = v
    return good, errors


def parameter_table(base_system, system) -> list[dict]:
    """Slider specification per parameter: value, unit, default and range (log for k, c)."""
    rows = []
    for name, default in base_system.parameters.items():
        dim = parameter_dimension(base_system, name)
        field = name.rsplit(".", 1)[-1]
        log = field in ("stiffness", "damping") and default > 0
        if field in ("x", "y"):  # lever arms: a signed length, ± the largest |default|
            span = max(abs(default), 0.1)
            lo, hi = -2 * span, 2 * span
        elif log:
            lo, hi = default / LOG_SPAN, default * LOG_SPAN
        else:
            base = default if default > 0 else 1.0
            lo, hi = (base / LINEAR_SPAN if default > 0 else 0.0), base * LINEAR_SPAN
        rows.append({"name": name, "value": float(system.parameters.get(name, default)), "default": float(default),
                     "unit": parameter_unit(base_system, name), "dimension": dim, "min": float(lo), "max": float(hi), "log": bool(log)})
    return rows


def _modes(system):
    from ..analysis.modal import modal_analysis

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        modes = modal_analysis(system)
    notes = sorted({str(w.message) for w in caught})
    return modes, notes


def _real_shapes(modes) -> np.ndarray:
    phi = np.asarray(modes.mode_shapes)
    return phi.real if np.iscomplexobj(phi) else phi


def _schematic(system, modes) -> dict:
    from ..report import schematic

    lay = schematic.layout(system)
    k = MAX_ANIMATED_MODES
    payload = schematic.animation_payload(_real_shapes(modes)[:, :k], modes.natural_frequencies_hz[:k], lay, system)
    return {"svg": schematic.to_svg(lay, svg_id="schematic"), "animation": payload}


def _choose(value, options, default):
    return value if value in options else default


def frf_view(system, modes, options) -> dict:
    """One FRF (magnitude and phase) with its resonances, for the page's chosen pair."""
    from ..analysis.frequency import default_frequency_range, frequency_response

    options = options if isinstance(options, dict) else {}
    inputs = list(system.bases) + list(system.dofs)
    default_in = system.bases[0] if system.bases else system.metadata.get("default_force_dof", system.dofs[0])
    inp = _choose(options.get("input"), inputs, default_in)
    out = _choose(options.get("output"), list(system.dofs), system.dofs[0])
    quantity = _choose(options.get("quantity"), ("receptance", "mobility", "accelerance"), "receptance")
    f = default_frequency_range(system, FRF_POINTS)
    H = frequency_response(system, f, inputs=[inp], outputs=[out], quantity=quantity)
    h = np.asarray(H.values)[0, 0]
    fn = [float(x) for x in modes.natural_frequencies_hz if x > 0 and f[0] <= x <= f[-1]]
    return {"frequency_hz": f.tolist(), "magnitude": np.abs(h).tolist(), "phase_deg": np.degrees(np.angle(h)).tolist(),
            "input": inp, "output": out, "quantity": quantity, "unit": H.unit(out, inp),
            "inputs": inputs, "outputs": list(system.dofs), "resonances_hz": fn}


def _excitation_numbers(options, modes):
    from ..units import parse_quantity

    fn = [x for x in modes.natural_frequencies_hz if x > 0]
    f_default = fn[0] if fn else 1.0
    freq = options.get("frequency")
    amp = options.get("amplitude")
    f_hz = parse_quantity(freq, "frequency", name="excitation frequency") if freq not in (None, "") else f_default
    if not (math.isfinite(f_hz) and f_hz > 0):
        raise VibrolabError(f"excitation frequency must be positive, got {f_hz:g} Hz")
    return f_hz, amp, fn


def time_view(system, modes, options) -> dict:
    """Time response to the chosen excitation; ISO 2631 comfort numbers for vehicles."""
    from ..analysis.time import simulate
    from ..units import parse_quantity

    options = options if isinstance(options, dict) else {}
    kind = _choose(options.get("kind"), EXCITATIONS, "bump" if system.bases else "impulse")
    f_hz, amp, fn = _excitation_numbers(options, modes)
    vehicle = system.metadata.get("kind") == "vehicle"
    if vehicle and kind in ("bump", "road"):
        return _ride_view(system, kind, options)
    lowest = min(fn) if fn else 1.0
    highest = max(fn) if fn else 1.0
    duration = min(max(6.0 / lowest, 5.0 / f_hz if kind == "harmonic" else 0.0), 60.0)
    # the exact solver is exact at any step for the held input; the step only sets the plot's resolution
    dt = max(min(1.0 / (20.0 * max(highest, f_hz)), duration / 200.0), duration / MAX_STEPS)
    n = int(round(duration / dt))
    t = np.arange(n + 1) * dt
    if system.bases:
        name = system.bases[0]
        a = parse_quantity(amp, "length", name="amplitude") if amp not in (None, "") else 0.01
        u = {"impulse": np.where(t <= 4 * dt, a, 0.0), "step": np.full_like(t, a),
             "harmonic": a * np.sin(2 * np.pi * f_hz * t), "bump": np.where(t < 1 / f_hz, a * 0.5 * (1 - np.cos(2 * np.pi * f_hz * t)), 0.0),
             "road": a * np.sin(2 * np.pi * f_hz * t)}[kind]
        response = simulate(system, t, base={name: u})
        drive = f"{kind} base motion of {name}"
    else:
        name = system.metadata.get("default_force_dof", system.dofs[0])
        a = parse_quantity(amp, "force", name="amplitude") if amp not in (None, "") else 1.0
        if kind == "impulse":  # a unit-area rectangle one step long ≈ impulse a·dt … scaled to a N·s
            F = np.zeros_like(t)
            F[0] = 2.0 * a / dt
        else:
            F = {"step": np.full_like(t, a), "harmonic": a * np.sin(2 * np.pi * f_hz * t),
                 "bump": np.where(t < 1 / f_hz, a * 0.5 * (1 - np.cos(2 * np.pi * f_hz * t)), 0.0),
                 "road": a * np.sin(2 * np.pi * f_hz * t)}[kind]
        response = simulate(system, t, forces={name: F})
        drive = f"{kind} force on {name}"
    step = max(1, len(t) // TIME_POINTS)
    series = {d: response.displacement[i, ::step].tolist() for i, d in enumerate(system.dofs[:8])}
    return {"time_s": t[::step].tolist(), "series": series, "ylabel": "displacement [m or rad]", "series2": {},
            "quantity": "displacement", "description": drive,
            "kind": kind, "frequency_hz": f_hz, "comfort": None}


def _ride_view(system, kind, options) -> dict:
    from ..units import parse_quantity
    from ..vehicle.ride import ride_random, ride_time_response
    from ..vehicle.road import bump

    speed = options.get("speed")
    v = parse_quantity(speed, "speed", name="speed") if speed not in (None, "") else 20.0
    if not (math.isfinite(v) and v > 0):
        raise VibrolabError(f"speed must be positive, got {v:g} m/s")
    if kind == "bump":
        amp = options.get("amplitude")
        h = parse_quantity(amp, "length", name="bump height") if amp not in (None, "") else 0.05
        metrics = ride_time_response(system, bump(h, 0.5), v, fs=500.0)
        t = np.asarray(metrics.series["time_s"])
        desc = f"{h * 1e3:.4g} mm cosine bump at {v:.4g} m/s"
    else:
        metrics = ride_random(system, v, road_class=str(options.get("road_class", "C")))
        t = None
        desc = f"ISO 8608 class {options.get('road_class', 'C')} road at {v:.4g} m/s (random response)"
    series, travel = {}, {}
    if t is not None:
        step = max(1, len(t) // TIME_POINTS)
        for key, label in (("acceleration", "acceleration"), ("weighted_acceleration", "Wk-weighted acceleration")):
            if metrics.series.get(key) is not None:
                series[f"{metrics.comfort_dof} {label}"] = np.asarray(metrics.series[key])[::step].tolist()
        travel = {f"{k} travel": np.asarray(v_)[::step].tolist() for k, v_ in metrics.series.get("travel", {}).items()}
        t = t[::step].tolist()
    comfort = {"weighted_rms_acceleration_m_s2": metrics.weighted_rms_acceleration, "vdv_m_s1_75": metrics.vdv,
               "suspension_travel_rms_m": metrics.suspension_travel_rms,
               "dynamic_tyre_load_ratio_rms": metrics.dynamic_tyre_load_ratio_rms,
               "comfort_dof": metrics.comfort_dof, "method": metrics.method}
    return {"time_s": t or [], "series": series, "ylabel": "acceleration [m/s^2]", "series2": travel,
            "ylabel2": "suspension travel [m]", "quantity": "ride", "description": desc, "kind": kind,
            "frequency_hz": None, "comfort": comfort}


def sdof_view(system, options) -> dict | None:
    """The course view for a one-dof model: MF, phase and TR against r, and the worked solution."""
    if system.n_dof != 1:
        return None
    from .. import sdof as sdof_module
    from ..explain import explain_sdof

    m = float(np.asarray(system.dense("mass_matrix"))[0, 0])
    k = float(np.asarray(system.dense("stiffness_matrix"))[0, 0])
    c = float(np.asarray(system.dense("damping_matrix"))[0, 0])
    if not (m > 0 and k > 0):
        return None
    s = sdof_module.SDOF(m, k, damping=c)
    options = options if isinstance(options, dict) else {}
    f_op = options.get("frequency")
    from ..units import parse_quantity

    f_hz = parse_quantity(f_op, "frequency", name="operating frequency") if f_op not in (None, "") else 0.8 * s.natural_frequency_hz
    r = np.linspace(0.0, 3.0, 301)
    z = s.damping_ratio
    force = 1.0
    steady = s.steady_state(force, 2 * np.pi * f_hz)
    return {"frequency_ratio": r.tolist(),
            "magnification_factor": np.asarray(sdof_module.magnification_factor(r, z)).tolist(),
            "phase_deg": np.degrees(np.asarray(sdof_module.phase_angle(r, z))).tolist(),
            "transmissibility": np.asarray(sdof_module.transmissibility(r, z)).tolist(),
            "operating_ratio": float(f_hz / s.natural_frequency_hz), "operating_frequency_hz": float(f_hz),
            "damping_ratio": float(z), "natural_frequency_hz": float(s.natural_frequency_hz),
            "explain": explain_sdof(s, steady=steady)}


def compute_view(catalogue: dict, state) -> dict:
    """Everything the page shows for ``state``; user errors become field-level messages."""
    from ..io.model_file import load_model

    t0 = _time.perf_counter()
    state = state if isinstance(state, dict) else {}
    key = state.get("model")
    choice = catalogue.get(key) if isinstance(key, str) else None
    if choice is None:
        choice = next(iter(catalogue.values()))
    base = _base_system(choice)
    overrides, errors = parse_overrides(base, state.get("params", {}))
    try:
        system = load_model(choice.ref, **overrides) if overrides else base
    except VibrolabError as e:
        errors["params"] = str(e)
        system = base
    view = {"model": {"key": choice.key, "label": choice.label, "title": system.name, "dofs": list(system.dofs),
                      "bases": list(system.bases), "kind": system.metadata.get("kind", "")},
            "models": [{"key": c.key, "label": c.label} for c in catalogue.values()],
            "parameters": parameter_table(base, system), "errors": errors}
    modes, notes = _modes(system)
    view["modes"] = {"natural_frequencies_hz": [float(x) for x in modes.natural_frequencies_hz],
                     "damping_ratios": [float(x) for x in modes.damping_ratios], "notes": notes}
    view["schematic"] = _schematic(system, modes)
    for name, fn in (("frf", lambda: frf_view(system, modes, state.get("frf"))),
                     ("time", lambda: time_view(system, modes, state.get("excitation"))),
                     ("sdof", lambda: sdof_view(system, state.get("excitation")))):
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                view[name] = fn()
            if view[name] is not None:
                view[name]["notes"] = sorted({str(w.message) for w in caught})
        except VibrolabError as e:
            view[name] = None
            errors[name] = str(e)
    view["compute_ms"] = (_time.perf_counter() - t0) * 1e3
    return view


_BASE_CACHE: dict = {}


def _base_system(choice: ModelChoice):
    """The model at its defaults (cached: the page sends every state in full)."""
    from ..io.model_file import load_model

    key = (choice.key, str(choice.ref))
    if key not in _BASE_CACHE:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            _BASE_CACHE[key] = load_model(choice.ref)
    return _BASE_CACHE[key]


def export_model(catalogue: dict, state) -> str:
    """The edited model as TOML text (the file a user downloads)."""
    from ..io.model_file import apply_overrides, resolve_spec, save_model

    choice = catalogue.get(state.get("model")) or next(iter(catalogue.values()))
    overrides, errors = parse_overrides(_base_system(choice), state.get("params", {}))
    if errors:
        raise VibrolabError("; ".join(f"{k}: {v}" for k, v in errors.items()))
    spec, where, rest = resolve_spec(choice.ref, **overrides)
    if rest:
        spec = apply_overrides(spec, rest, where=where)
    return save_model(spec)


def report_html(catalogue: dict, state) -> str:
    """The full report of the current state as one self-contained HTML page."""
    from ..io.model_file import load_model
    from ..report.model_report import build_report

    choice = catalogue.get(state.get("model")) or next(iter(catalogue.values()))
    overrides, errors = parse_overrides(_base_system(choice), state.get("params", {}))
    if errors:
        raise VibrolabError("; ".join(f"{k}: {v}" for k, v in errors.items()))
    system = load_model(choice.ref, **overrides)
    return build_report(system, progress=False).to_html()
