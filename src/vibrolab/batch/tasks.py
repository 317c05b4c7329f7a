"""What one batch chunk does: run the chosen analysis on a list of parameter sets.

Each function takes the batch spec and a chunk of tasks (dicts of SI parameter values, or
recordings for a fleet) and returns one row per task.  A task that fails becomes a row with
``status = "error"`` and its message; it never brings the batch down.  Cheap closed forms
(``sdof``) are evaluated vectorised over the whole chunk at once.
"""

from __future__ import annotations

import math
import traceback
import warnings

import numpy as np

from ..exceptions import VibrolabError


def run_chunk(spec, chunk: list[tuple[int, dict]]) -> list[dict]:
    """Rows for ``chunk`` = [(task_id, params), ...] (called in a worker process)."""
    fn = _ANALYSES[spec.analysis]
    if spec.analysis == "sdof":
        return fn(spec, chunk)
    if spec.analysis == "ride":
        rows = _ride_batched(spec, chunk)
        if rows is not None:
            return rows
    rows = []
    for task_id, params in chunk:
        row = {"task_id": task_id, **{f"in.{k}": v for k, v in params.items()}}
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                result = fn(spec, params)
            row.update(_keep(spec, result))
            row["status"] = "ok"
            row["error"] = ""
        except VibrolabError as exc:
            row.update(status="error", error=str(exc))
        except Exception as exc:  # a bug or a numerical failure: keep the batch going, record it
            last = traceback.extract_tb(exc.__traceback__)[-1]
            row.update(status="error", error=f"{type(exc).__name__}: {exc} ({last.filename.rsplit('/', 1)[-1]}:{last.lineno})")
        rows.append(row)
    return rows


def _keep(spec, result: dict) -> dict:
    if spec.outputs:
        result = {k: v for k, v in result.items() if any(k == o or k.startswith(o + "[") for o in spec.outputs)}
    return result


def _flatten(prefix: str, values, n: int | None = None) -> dict:
    vals = list(np.atleast_1d(np.asarray(values, dtype=float)))
    if n is not None:
        vals = vals[:n]
    return {f"{prefix}[{i}]": float(v) for i, v in enumerate(vals)}


def _model(spec, params):
    from ..io.model_file import load_model

    return load_model(spec.model, **params)


# ---------------------------------------------------------------------------- analyses
def _sdof(spec, chunk):
    """Closed forms of the SDOF module, vectorised over the chunk."""
    from .. import sdof

    ids = [t for t, _ in chunk]
    keys = sorted({k for _, p in chunk for k in p})
    opts = spec.options

    def col(name, default=None):
        vals = [p.get(name, opts.get(name, default)) for _, p in chunk]
        if any(v is None for v in vals):
            return None
        from .spec import to_si

        return np.array([to_si(name, v, spec.source) for v in vals], dtype=float)

    try:
        m, k = col("mass"), col("stiffness")
    except VibrolabError as exc:
        return [{"task_id": t, "status": "error", "error": str(exc)} for t in ids]
    if m is None or k is None:
        return [{"task_id": t, "status": "error", "error": "sdof batch needs mass and stiffness"} for t in ids]
    zeta = col("damping_ratio")
    with np.errstate(invalid="ignore", divide="ignore"):
        if zeta is None and col("damping") is not None:
            zeta = col("damping") / (2.0 * np.sqrt(k * m))
    if zeta is None:
        zeta = np.zeros(len(chunk))
    w = col("frequency")
    bad = ~(np.isfinite(m) & np.isfinite(k) & (m > 0) & (k > 0) & np.isfinite(zeta) & (zeta >= 0))
    rows = []
    good = ~bad
    mg, kg, zg = m[good], k[good], zeta[good]  # closed forms on the valid sets only
    wn = np.sqrt(kg / mg)
    vals = {
        "natural_frequency_hz": wn / (2 * math.pi),
        "damping_ratio": zg,
        "quality_factor": np.where(zg > 0, 1.0 / (2.0 * np.where(zg > 0, zg, 1.0)), np.inf),
    }
    if w is not None:
        r = w[good] / wn
        vals["frequency_ratio"] = r
        vals["magnification_factor"] = sdof.magnification_factor(r, zg)
        vals["transmissibility"] = sdof.transmissibility(r, zg)
    out = {}
    for key, v in vals.items():
        full = np.full(len(chunk), np.nan)
        full[good] = v
        out[key] = full
    for i, (t, p) in enumerate(chunk):
        row = {"task_id": t, **{f"in.{kk}": p.get(kk) for kk in keys}}
        if bad[i]:
            row.update(status="error", error=f"mass and stiffness must be positive and damping_ratio ≥ 0, got "
                                            f"mass={m[i]:g} kg, stiffness={k[i]:g} N/m, damping_ratio={zeta[i]:g}")
        else:
            row.update(_keep(spec, {kk: float(v[i]) for kk, v in out.items()}), status="ok", error="")
        rows.append(row)
    return rows


def _modes(spec, params):
    from ..analysis.modal import modal_analysis

    from ..analysis.defaults import default_mode_count

    n = int(spec.options.get("n_modes", 6))
    system = _model(spec, params)
    at_size = default_mode_count(system.n_dof)  # above 300 dofs: the lowest modes by the sparse solver
    res = modal_analysis(system, n_modes=None if at_size is None else max(at_size, n))
    return {**_flatten("natural_frequencies_hz", res.natural_frequencies_hz, n), **_flatten("damping_ratios", res.damping_ratios, n)}


def _frf(spec, params):
    from ..analysis.frequency import frequency_response
    from ..units import parse_quantity

    o = spec.options
    system = _model(spec, params)
    if "fmin" not in o or "fmax" not in o:
        from ..analysis.defaults import default_frequency_range_hz

        low, high = default_frequency_range_hz(system)
    fmin = parse_quantity(o["fmin"], "frequency", name="fmin", where=spec.source) if "fmin" in o else low
    fmax = parse_quantity(o["fmax"], "frequency", name="fmax", where=spec.source) if "fmax" in o else high
    f = np.geomspace(fmin, fmax, int(o.get("points", 400)))
    inputs = o.get("inputs") or ([o["input"]] if "input" in o else None)
    outputs = o.get("outputs") or ([o["output"]] if "output" in o else None)
    res = frequency_response(system, f, inputs=inputs, outputs=outputs, quantity=o.get("quantity", "receptance"))
    mag = np.abs(np.asarray(res.values))
    row = {}
    for i, out in enumerate(res.outputs):
        for j, inp in enumerate(res.inputs):
            k = int(np.argmax(mag[i, j]))
            row[f"peak_magnitude[{out}/{inp}]"] = float(mag[i, j, k])
            row[f"peak_frequency_hz[{out}/{inp}]"] = float(f[k])
    return row


def _time(spec, params):
    from ..analysis.defaults import time_grid
    from ..analysis.time import simulate
    from ..grammars.excitation import parse_excitation

    o = spec.options
    system = _model(spec, params)
    grid = time_grid(system, duration=float(o["duration"]) if "duration" in o else None,
                     time_step=float(o["dt"]) if "dt" in o else None)
    t = grid.times()
    forces = {dof: parse_excitation(s, t, where=f"{spec.source}: options.forces.{dof}") for dof, s in dict(o.get("forces", {})).items()}
    base = {b: parse_excitation(s, t, where=f"{spec.source}: options.base.{b}") for b, s in dict(o.get("base", {})).items()}
    res = simulate(system, t, forces=forces or None, base=base or None)
    x = np.asarray(res.displacement)
    a = np.asarray(res.acceleration)
    row = {}
    for i, d in enumerate(system.dofs):
        row[f"peak_displacement[{d}]"] = float(np.abs(x[i]).max())
        row[f"rms_acceleration[{d}]"] = float(np.sqrt(np.mean(a[i] ** 2)))
    return row


def _ride(spec, params):
    """Ride metrics (vehicle issue): the frequency-domain random path for ISO 8608 roads
    (fast, exact RMS), time simulation for deterministic roads."""
    from ..units import parse_quantity
    from ..grammars import split_kind
    from ..vehicle.assessment import road_for_vehicle
    from ..vehicle.ride import ride

    o = spec.options
    system = _model(spec, params)
    speed = parse_quantity(params.get("speed", o.get("speed", "20 m/s")), "speed", name="speed", where=spec.source)
    road_spec = str(o.get("road", "iso8608:C"))
    method = o.get("method", "frequency" if split_kind(road_spec)[0] in ("iso8608", "iso") else "time")
    duration = o.get("duration")
    road = road_for_vehicle(road_spec, system, speed, duration=duration, seed=o.get("seed", 1),
                            where=f"{spec.source}: options.road")
    res = ride(system, road, speed, duration=duration, method=method)
    d = res.to_dict()
    return {k: v for k, v in d.items() if isinstance(v, (int, float, bool, str)) and k not in ("model", "method")}


def _ride_batched(spec, chunk):
    """A chunk of ride tasks on an ISO 8608 road in one batched frequency-domain solve
    (vehicle issue: ``ride_metrics_points``), when only element stiffness/damping and masses
    vary; None otherwise (then each task runs on its own)."""
    from ..units import parse_quantity
    from ..vehicle.sweep import ride_metrics_points

    from ..grammars.road import parse_iso_road

    o = spec.options
    if o.get("method", "frequency") != "frequency" or len(chunk) < 2:
        return None
    try:
        iso = parse_iso_road(str(o.get("road", "iso8608:C")), where=f"{spec.source}: options.road")
    except VibrolabError:
        return None  # the per-task path reports the bad road
    if iso is None:
        return None
    if any("speed" in p for _, p in chunk):
        return None
    try:
        from ..io.model_file import load_model

        system = load_model(spec.model)
        speed = parse_quantity(o.get("speed", "20 m/s"), "speed", name="speed", where=spec.source)
        res = ride_metrics_points(system, [p for _, p in chunk], speed_m_s=speed, road_class=iso.road_class,
                                  convention=iso.convention)
    except VibrolabError:
        return None  # let the per-task path report each task's own error
    if res is None:
        return None
    rows = []
    for i, (task_id, params) in enumerate(chunk):
        vals = {k: float(v[i]) for k, v in res.items()}
        ok = all(np.isfinite(x) for x in vals.values())
        row = {"task_id": task_id, **{f"in.{k}": v for k, v in params.items()}}
        row.update(_keep(spec, vals) if ok else {}, status="ok" if ok else "error",
                   error="" if ok else "non-finite ride metrics (singular system for these parameters?)")
        rows.append(row)
    return rows


def _diagnose(spec, params):
    """One recording of a fleet: read, diagnose, keep the top finding and the severity."""
    from ..io.signals import read_signal
    from ..monitoring.diagnose import diagnose
    from ..monitoring.machine import load_machine
    from ..units import parse_quantity

    p = dict(spec.options) | {k: v for k, v in params.items() if k != "recording"}
    rec = params["recording"]
    fs = parse_quantity(p["fs"], "frequency", name="fs", where=rec, require_unit=True) if p.get("fs") else None
    sig = read_signal(rec, fs=fs)
    machine = load_machine(p["machine"]) if p.get("machine") else None
    speed = parse_quantity(p["speed"], "frequency", name="speed", where=rec, require_unit=True) if p.get("speed") else None
    res = diagnose(sig, machine, channel=p.get("channel"), bearing=p.get("bearing"), speed_hz=speed)
    d = res.to_dict()
    findings = d.get("findings", [])
    top = findings[0] if findings else None
    sev = d.get("severity") or {}
    return {
        "top_fault": top["fault"] if top else "none",
        "top_component": top.get("component", "") if top else "",
        "top_confidence": float(top["confidence"]) if top else 0.0,
        "n_findings": len(findings),
        "velocity_rms_mm_s": sev.get("velocity_rms_mm_s"),
        "zone": sev.get("zone"),
        "speed_hz": d.get("speed_hz"),
    }


_ANALYSES = {"sdof": _sdof, "modes": _modes, "frf": _frf, "time": _time, "ride": _ride, "diagnose": _diagnose}
