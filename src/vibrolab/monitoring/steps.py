"""The named steps of :func:`vibrolab.monitoring.diagnose.diagnose`, each with a small result.

``diagnose`` is this pipeline (docs/monitoring.md, "How the rules work"):

1. :func:`prepare_recording` — pick the channel, its units, refuse NaN/constant records;
2. :func:`machine_for` — the machine description, or one shaft with the given bearing;
3. :func:`nominal_speed` — given > stored in the file > machine file (:class:`SpeedEstimate`);
4. :func:`track_orders` — resample at constant shaft angle when the speed varies;
5. :func:`check_record_length` — the resolution must separate FTF/1× sidebands;
6. :func:`spectra` — one rfft shared by everything; the Hann amplitude spectrum
   (:func:`vibrolab.signal.spectrum.hann_spectrum_from_rfft`) and the kinematic-fit check;
7. :func:`refine_speed` — from the 1× line (±2 %);
8. :func:`severity_step` — velocity r.m.s. 10–1000 Hz and its zone;
9. :func:`shaft_step` / :func:`gear_step` — the shaft-speed, electrical and gear rules;
10. bearing evidence and the verdict: :mod:`.bearing_evidence`, :mod:`.verdict`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace

import numpy as np

from ..exceptions import ParameterError, SignalError, VibrolabWarning
from ..signal.integrate import integrate_spectrum
from ..signal.record import Signal
from ..signal.spectrum import hann_spectrum_from_rfft
from .faults import bearing_frequencies
from .machine import Bearing, Machine, Shaft, check_speed
from .rules import RuleResult, RuleThresholds, electrical_rule, find_peak, gear_rule, shaft_rules
from .severity import DEFAULT_CLASS, Severity, acceleration_scale, classify_severity, velocity_rms

__all__ = [
    "Recording", "SpeedEstimate", "Spectra", "SeverityStep",
    "prepare_recording", "machine_for", "nominal_speed", "track_orders", "check_record_length",
    "spectra", "refine_speed", "severity_step", "shaft_step", "gear_step", "minimum_duration_s",
    "kinematic_fit_warning", "SpeedFix", "wide_speed_search",
]


def _warn(msg: str, notes: list) -> None:
    warnings.warn(msg, VibrolabWarning, stacklevel=4)
    notes.append(msg)


def minimum_duration_s(resolution_hz: float) -> float:
    """Record length needed for a frequency resolution Δf: T = 1/Δf (DFT bin spacing)."""
    return 1.0 / resolution_hz


# ----------------------------------------------------------------------------- 1. recording
@dataclass(frozen=True)
class Recording:
    """The one channel analysed, with its sampling rate, units and what the file said."""

    x: np.ndarray
    fs: float
    channel: str
    unit: str
    source: str
    metadata: dict
    notes: tuple[str, ...] = ()
    fs_doubt: str | None = None  # the sampling rate does not fit what the format lists


def _pick_channel(signal: Signal, channel, machine: Machine | None):
    if channel is None and machine is not None:
        channel = machine.measurement.get("channel")
    if channel is None and (signal.metadata or {}).get("format") == "CWRU":
        channel = "DE"
    if channel is None:
        if signal.n_channels > 1:
            warnings.warn(
                f"{signal.source}: {signal.n_channels} channels, diagnosing the first ({signal.channels[0]}); choose one with channel=",
                VibrolabWarning, stacklevel=4,
            )
        channel = 0
    idx = signal.index(channel)
    return np.asarray(signal.data[idx], dtype=float), signal.channels[idx], signal.units[idx]


def _fs_doubt(signal: Signal) -> str | None:
    """A message when the rate analysed differs from the rate the file's format lists for it."""
    meta = signal.metadata or {}
    listed = meta.get("fs_listed_hz")
    if listed is None or math.isclose(float(listed), signal.fs, rel_tol=1e-6):
        return None
    return meta.get("fs_doubt") or (
        f"{signal.source}: read at fs = {signal.fs:g} Hz, but {meta.get('format', 'the format')} lists {float(listed):g} Hz "
        f"for this record; every frequency is off by a factor {float(listed) / signal.fs:g} and the kinematic lines will not fit"
    )


def prepare_recording(signal, *, fs=None, channel=None, units=None, machine: Machine | None = None) -> Recording:
    """The channel to analyse (a Signal, or a 1-D array with ``fs``), checked."""
    notes: list[str] = []
    doubt = None
    if isinstance(signal, Signal):
        if fs is not None and not math.isclose(fs, signal.fs):
            signal = Signal(signal.data, float(fs), signal.channels, signal.units, signal.source,
                            dict(signal.metadata, fs_source="user", fs_doubt=None))
        doubt = _fs_doubt(signal)
        if doubt:
            warnings.warn(doubt, VibrolabWarning, stacklevel=3)
            notes.append(doubt)
        x, chan, unit = _pick_channel(signal, channel, machine)
        fs_v, source, meta = signal.fs, signal.source, dict(signal.metadata or {})
    else:
        if fs is None:
            raise SignalError("diagnose: an array needs its sampling rate fs (Hz)")
        x = np.asarray(signal, dtype=float)
        if x.ndim != 1:
            raise SignalError(f"diagnose: expected a one-channel array, got shape {x.shape}")
        chan, unit, fs_v, source, meta = "0", "", float(fs), "array", {}
    if units is not None:
        unit = units
    elif machine is not None and machine.measurement.get("units"):
        unit = str(machine.measurement["units"])
    if not np.all(np.isfinite(x)):
        raise SignalError(f"{source}: channel {chan} contains NaN or infinite samples")
    if x.size < 64 or np.ptp(x) == 0:
        raise SignalError(f"{source}: channel {chan} is {'constant' if x.size >= 64 else 'too short'}; nothing to diagnose")
    return Recording(x, float(fs_v), str(chan), unit, str(source), meta, tuple(notes), doubt)


# ----------------------------------------------------------------------------- 2. machine
def machine_for(machine: Machine | None, bearing: Bearing | str | None, speed_hz: float | None) -> Machine:
    """The machine to diagnose: the description given, plus ``bearing`` on its reference shaft."""
    if machine is None:
        if bearing is None and speed_hz is None:
            raise ParameterError("diagnose: give a machine description, or a bearing and a speed")
        machine = Machine(name="machine", shafts=(Shaft("shaft"),))
    if bearing is not None:
        from .machine import parse_bearing_spec

        b = parse_bearing_spec(bearing) if isinstance(bearing, str) else bearing
        names = {s.name for s in machine.shafts}
        b = replace(b, shaft=b.shaft if b.shaft in names else machine.reference_shaft or machine.shafts[0].name)
        machine = replace(machine, bearings=machine.bearings + (b,))
    return machine


# ----------------------------------------------------------------------------- 3. speed
@dataclass(frozen=True)
class SpeedEstimate:
    """Shaft speed before refinement, where it came from, and any doubt about it."""

    nominal_hz: float
    source: str
    notes: tuple[str, ...] = ()
    doubt: str | None = None
    file_hz: float | None = None  # the speed the recording itself stores, when it differs from the one used


def _file_speed(meta: dict):
    if meta.get("rpm"):
        return float(meta["rpm"]) / 60.0, f"RPM stored in the file ({meta['rpm']:g} rpm)"
    if meta.get("shaft_frequency_hz"):
        v = float(meta["shaft_frequency_hz"])
        return v, f"shaft rate stored in the file ({v:g} Hz)"
    return None, ""


def nominal_speed(rec: Recording, machine: Machine, speed_hz: float | None, *, has_profile: bool = False) -> SpeedEstimate:
    """Speed priority: given > stored in the file (CWRU RPM, MFPT rate) > the machine file."""
    file_speed, file_what = _file_speed(rec.metadata)
    notes: list[str] = []
    doubt = None
    if speed_hz is not None:
        nominal = check_speed(speed_hz, "speed")
        if file_speed and abs(nominal / file_speed - 1) > 0.01:
            doubt = f"given speed {nominal:.4g} Hz differs from the {file_what} by {100 * (nominal / file_speed - 1):+.1f} %"
            _warn(doubt, notes)
        return SpeedEstimate(nominal, "given", tuple(notes), doubt, file_speed if doubt else None)
    if file_speed:
        return SpeedEstimate(check_speed(file_speed, f"{rec.source}: speed"), file_what)
    ref = machine.reference_speed_hz
    has_tach = bool(machine.shafts and machine.reference_shaft and machine.shaft(None).tach_channel)
    if ref is None and (has_tach or has_profile):
        ref = 1.0  # placeholder: the tachometer / speed profile sets it in track_orders
    if ref is None:
        raise ParameterError(f"{machine.source}: no shaft speed (give the speed, e.g. \"1797 rpm\", or speed in the machine file)")
    return SpeedEstimate(check_speed(ref, f"{machine.source}: speed"), "machine description")


# ----------------------------------------------------------------------------- 4. order tracking
def _shaft_angle(rec: Recording, signal, machine: Machine, speed_profile_hz):
    tach_name = machine.shaft(None).tach_channel if machine.shafts and machine.reference_shaft else None
    t = np.arange(rec.x.size) / rec.fs
    if speed_profile_hz is not None:
        from .order import shaft_angle_from_speed

        prof = np.asarray(speed_profile_hz, dtype=float)
        if prof.shape != rec.x.shape:
            raise SignalError(f"speed_profile_hz has {prof.size} values for {rec.x.size} samples")
        return shaft_angle_from_speed(prof, t), "speed profile"
    if tach_name is not None and isinstance(signal, Signal):
        from .order import shaft_angle_from_tach, tach_pulse_times

        try:
            tach = signal.channel(tach_name)
        except Exception:
            raise SignalError(f"{machine.source}: tachometer channel {tach_name!r} is not in {rec.source} (channels: {signal.channels})") from None
        ppr = machine.shaft(None).pulses_per_rev
        return shaft_angle_from_tach(tach_pulse_times(tach, rec.fs), t, pulses_per_rev=ppr), f"tachometer channel {tach_name!r}"
    return None, ""


def track_orders(rec: Recording, signal, machine: Machine, speed: SpeedEstimate, speed_profile_hz, order_tracking):
    """(recording, speed, tracked, refine) — resampled at constant shaft angle when the speed varies.

    With a tachometer or a speed profile the speed is their mean and is not refined from 1×;
    the record is order-tracked when the speed varies by more than 0.5 % (or as forced).
    """
    angle, what = _shaft_angle(rec, signal, machine, speed_profile_hz)
    if angle is None:
        return rec, speed, False, True
    from .order import order_track

    inst = np.gradient(angle) * rec.fs / (2 * np.pi)
    mean_speed = (angle[-1] - angle[0]) / (2 * np.pi) / (rec.x.size / rec.fs)
    variation = float(np.std(inst) / mean_speed)
    do_track = order_tracking if order_tracking is not None else variation > 0.005
    src = f"{what} (mean, variation {100 * variation:.2g} %)"
    speed = SpeedEstimate(check_speed(mean_speed, f"{what}: mean speed"), src, speed.notes, speed.doubt)
    if not do_track:
        return rec, speed, False, False
    spr = max(8, int(round(rec.fs / mean_speed)))
    ot = order_track(rec.x, rec.fs, angle, samples_per_rev=spr)
    note = f"order tracking: resampled at {spr} samples per revolution; frequencies are orders × {mean_speed:.4g} Hz"
    rec = replace(rec, x=ot.data, fs=spr * mean_speed, notes=rec.notes + (note,))
    speed = replace(speed, source=src + f", order-tracked at {spr} samples/rev")
    return rec, speed, True, False


# ----------------------------------------------------------------------------- 5. length
def check_record_length(rec: Recording, machine: Machine, speed_hz: float, resolution_hz: float | None) -> float:
    """Resolution needed (Hz); refuse a record too short to resolve it (Δf ≤ min(FTF, 1×)/8)."""
    ftfs = [bearing_frequencies(b, machine.with_speed(speed_hz).shaft_speed_hz(b.shaft)).ftf_hz for b in machine.bearings]
    needed = resolution_hz if resolution_hz is not None else min([speed_hz] + ftfs) / 8.0
    if not (needed > 0 and math.isfinite(needed)):
        raise ParameterError(f"resolution must be positive, got {needed!r} Hz")
    duration = rec.x.size / rec.fs
    t_min = minimum_duration_s(needed)
    if duration < t_min * (1 - 1e-9):
        raise SignalError(
            f"{rec.source}: channel {rec.channel} lasts {duration:.3g} s ({rec.x.size} samples at {rec.fs:g} Hz); the resolution "
            f"{needed:.3g} Hz needed here (sidebands at FTF/1x) requires at least {t_min:.3g} s "
            f"({math.ceil(t_min * rec.fs)} samples)"
        )
    return needed


# ----------------------------------------------------------------------------- 6. spectra
@dataclass(frozen=True)
class Spectra:
    """One rfft of the record (mean removed) and the Hann amplitude spectrum from it."""

    rfft: np.ndarray
    frequency_hz: np.ndarray
    acceleration: np.ndarray  # peak amplitude, recording units
    kinematic_doubt: str | None = None


def _comb_count(f, a, f0: float, n: int = 8) -> int:
    """How many of the first ``n`` harmonics of ``f0`` stand out (snr ≥ 6, ±0.3 %)."""
    return sum(
        find_peak(f, a, k * f0, tolerance=0.003, significant_snr=6.0).significant for k in range(1, n + 1) if k * f0 < f[-1]
    )


def kinematic_fit_warning(f, a, speed_hz: float, fs: float) -> str | None:
    """A message when the shaft harmonics fit a speed 4×, 2×, ½× or ¼× the given one far better.

    With the right speed and sampling rate the first 8 harmonics of 1× usually stand out while a
    comb at ¼× only shows the integer orders among its members (2 of 8).  A full comb at ¼×, or
    a full comb at 2×/4× with hardly any line at 1×, means every frequency is scaled: the
    sampling rate (e.g. a 48 kHz record read as 12 kHz) or the speed is wrong.
    """
    s1 = _comb_count(f, a, speed_hz)
    for r in (0.25, 2.0, 4.0, 0.5):
        if r * speed_hz * 2 > f[-1]:
            continue
        sr = _comb_count(f, a, r * speed_hz)
        if (r == 0.25 and sr >= 7) or (r > 1 and sr >= 7 and s1 <= 3) or (r == 0.5 and sr >= 7 and s1 <= 3):
            return (
                f"the shaft harmonics fit a speed of {r * speed_hz:.4g} Hz ({r:g}× the {speed_hz:.4g} Hz used: "
                f"{sr}/8 harmonics vs {s1}/8): check the sampling rate (fs = {fs:g} Hz; e.g. 48 kHz read as 12 kHz) "
                "or the speed — the kinematic lines do not fit"
            )
    return None


def spectra(rec: Recording, speed_hz: float, notes: list) -> Spectra:
    X = np.fft.rfft(rec.x - rec.x.mean())  # shared by the spectrum, the severity, the kurtogram and the envelope
    f, acc = hann_spectrum_from_rfft(X, rec.x.size, rec.fs)
    msg = kinematic_fit_warning(f, acc, speed_hz, rec.fs)
    if msg:
        _warn(msg, notes)
    return Spectra(X, f, acc, msg)


# ----------------------------------------------------------------------------- 7. speed refinement
#: How far from the given/stored speed the 1× line is searched for at last (±20 %), and the
#: evidence asked there: the line strong (snr ≥ strong_snr), a local maximum, and its comb — at
#: least WIDE_MIN_COMB of its first 8 harmonics standing out (snr ≥ 6, ±0.3 %) and 2 more than any
#: other strong line of the window explains.  Chosen on CWRU 105/130/144/209 given speeds
#: −15 … +10 % off (comb 7–8/8 at the true 1×, ≤ 3/8 elsewhere in the window) and on the synthetic
#: records (five shaft harmonics: comb 5/8); docs/monitoring.md, "Speed more than 5 % off".
WIDE_SEARCH = 0.20
WIDE_MIN_COMB = 4


@dataclass(frozen=True)
class SpeedFix:
    """The refined speed, where it came from, and any doubt (``kind``: "", "corrected",
    "corrected_wide" or "ambiguous")."""

    hz: float
    source: str
    refined: bool
    doubt: str | None = None
    kind: str = ""


def _local_max(a, j: int) -> bool:
    return 0 < j < a.size - 1 and a[j] >= a[j - 1] and a[j] >= a[j + 1]


def wide_speed_search(f, a, nominal_hz: float, th: RuleThresholds):
    """(line Hz, comb count, ambiguous?) — the best-explained strong line within ±20 % of nominal.

    None when no strong line of the window has WIDE_MIN_COMB harmonics; ambiguous when another
    strong line explains nearly as many (within 2)."""
    df = float(f[1] - f[0])
    i0, i1 = np.searchsorted(f, [nominal_hz * (1 - WIDE_SEARCH), nominal_hz * (1 + WIDE_SEARCH)])
    seg = a[i0:i1]
    if seg.size < 3:
        return None
    cands = []
    for j in np.argsort(seg)[::-1][:12] + i0:  # the 12 largest bins of the window
        if not _local_max(a, int(j)):
            continue
        p = find_peak(f, a, float(f[j]), tolerance=0.0, min_bins=1.0)
        if p.snr < th.strong_snr:
            continue
        cands.append((_comb_count(f, a, p.found_hz), p.found_hz))
    if not cands:
        return None
    cands.sort(reverse=True)
    best_n, best_f = cands[0]
    if best_n < WIDE_MIN_COMB:  # a strong line without its harmonics is no evidence of another speed
        return None
    rivals = [n for n, fc in cands[1:] if abs(fc - best_f) > max(3 * df, 0.01 * best_f)]
    return best_f, best_n, bool(rivals) and max(rivals) > best_n - 2


def refine_speed(sp: Spectra, speed: SpeedEstimate, th: RuleThresholds, notes: list) -> SpeedFix:
    """The speed from the 1× line (:class:`SpeedFix`).

    Within ±2 % when it stands out (snr ≥ 6).  Failing that, a *strong* line (snr ≥ 12) within
    ±5 % is taken as the 1× with a warning and a doubt (the speed given or stored does not fit
    the record: without this a 3 % speed error moves every bearing line out of its ±2 % band and
    a sideband can be named in place of the defect line).  Failing that, the ±20 % window is
    searched for a strong line whose harmonic comb clearly explains the spectrum
    (:func:`wide_speed_search`): taken with a larger doubt ("corrected_wide"); two combs that
    compete ("ambiguous"), or a given speed > 5 % from the recording's own with no 1× line
    confirming either, leave the speed doubtful and no bearing fault can be named.
    """
    f, a = sp.frequency_hz, sp.acceleration
    df = float(f[1] - f[0])

    def interior(p):  # a maximum at the edge of the window may be the skirt of a line outside it
        return _local_max(a, int(round(p.found_hz / df)))

    p1 = find_peak(f, a, speed.nominal_hz, tolerance=0.02, label="1x", significant_snr=th.significant_snr)
    if p1.snr >= th.fundamental_snr and interior(p1):
        return SpeedFix(p1.found_hz, speed.source + f", refined from the 1x line ({p1.deviation_percent:+.2f} %)", True)
    wide = find_peak(f, a, speed.nominal_hz, tolerance=0.05, label="1x", significant_snr=th.significant_snr)
    if wide.snr >= th.strong_snr and interior(wide):
        msg = (f"the 1x line is at {wide.found_hz:.4g} Hz, {wide.deviation_percent:+.1f} % from the speed "
               f"{speed.nominal_hz:.4g} Hz ({speed.source}); using it — check the speed")
        _warn(msg, notes)
        return SpeedFix(wide.found_hz, speed.source + f", corrected to the 1x line ({wide.deviation_percent:+.2f} %)", True, msg,
                        "corrected")
    found = wide_speed_search(f, a, speed.nominal_hz, th)
    if found is not None:
        fw, comb, ambiguous = found
        dev = 100 * (fw / speed.nominal_hz - 1)
        if not ambiguous:
            msg = (f"the 1x line is at {fw:.4g} Hz, {dev:+.1f} % from the speed {speed.nominal_hz:.4g} Hz ({speed.source}); "
                   f"its harmonics explain the spectrum ({comb}/8) — using it, with doubt: check the speed")
            _warn(msg, notes)
            return SpeedFix(fw, speed.source + f", corrected to the 1x line ({dev:+.2f} %, wide search)", True, msg, "corrected_wide")
        msg = (f"no clear 1x line within ±5 % of {speed.nominal_hz:.4g} Hz ({speed.source}); a strong line at {fw:.4g} Hz "
               f"({dev:+.1f} %, {comb}/8 harmonics) may be the shaft but is not clear — the speed is doubtful, "
               "no bearing fault is named")
        _warn(msg, notes)
        return SpeedFix(speed.nominal_hz, speed.source, False, msg, "ambiguous")
    if speed.file_hz and abs(speed.nominal_hz / speed.file_hz - 1) > 0.05:
        msg = (f"the given speed {speed.nominal_hz:.4g} Hz is {100 * (speed.nominal_hz / speed.file_hz - 1):+.1f} % from the "
               f"speed the recording stores ({speed.file_hz:.4g} Hz) and no 1x line confirms either — the speed is doubtful, "
               "no bearing fault is named")
        _warn(msg, notes)
        return SpeedFix(speed.nominal_hz, speed.source, False, msg, "ambiguous")
    _warn(
        f"no clear 1x line within ±2 % of {speed.nominal_hz:.4g} Hz (best snr {p1.snr:.1f}); speed not refined — "
        "check the speed and the sampling rate if the kinematic lines do not fit",
        notes,
    )
    return SpeedFix(speed.nominal_hz, speed.source, False)


# ----------------------------------------------------------------------------- 8. severity
@dataclass(frozen=True)
class SeverityStep:
    severity: Severity | None
    velocity_rms_mm_s: float | None
    scale_to_m_s2: float


def severity_step(rec: Recording, sp: Spectra, machine: Machine, severity_class: str | None, notes: list) -> SeverityStep:
    """Overall velocity r.m.s. 10–1000 Hz (ISO 10816/20816 band) and its zone.

    Units the user or the file named must be an acceleration (any unit pint knows); a record
    whose units are unknown is assumed to be in m/s² — said in a warning and the notes.
    """
    unit = (rec.unit or "").strip()
    if unit.lower() in ("", "unknown"):
        scale = 1.0
        _warn(f"units of channel {rec.channel} are unknown; assumed m/s^2 for the severity (give the units, e.g. 'g')", notes)
    else:
        scale, _ = acceleration_scale(unit)
    hi = min(1000.0, 0.45 * rec.fs)
    if hi < 1000.0:
        notes.append(f"severity band limited to 10–{hi:g} Hz by the sampling rate {rec.fs:g} Hz")
    if rec.x.size / rec.fs < 0.1 or hi <= 10.0:
        return SeverityStep(None, None, scale)
    v = velocity_rms(rec.x, rec.fs, band_hz=(10.0, hi), scale=scale, spectrum=sp.rfft) * 1e3
    cls = severity_class or machine.measurement.get("severity") or DEFAULT_CLASS
    return SeverityStep(classify_severity(v, cls, band_hz=(10.0, hi)), v, scale)


# ----------------------------------------------------------------------------- 9. shaft and gear rules
def shaft_step(sp: Spectra, sev: SeverityStep, machine: Machine, speed_hz: float, th: RuleThresholds) -> list[RuleResult]:
    """Unbalance, misalignment, looseness per shaft and electrical per motor (velocity r.m.s. spectrum)."""
    f = sp.frequency_hz
    vel = integrate_spectrum(f, sp.acceleration * sev.scale_to_m_s2 * 1e3) / math.sqrt(2.0)  # mm/s r.m.s.
    band = (f >= 10.0) & (f <= 1000.0)
    fv, vv = f[band], vel[band]
    if fv.size <= 10:
        return []
    zone = sev.severity.zone if sev.severity else None
    overall = sev.velocity_rms_mm_s or float(np.sqrt(np.sum(vv**2)))
    out: list[RuleResult] = []
    for s in machine.shafts:
        if s.speed_hz is not None and 10 * s.speed_hz > 10.0:
            out += shaft_rules(fv, vv, s.speed_hz, overall, zone=zone, component=s.name, th=th)
    for m in machine.motors:
        fm = machine.shaft_speed_hz(m.shaft) if m.shaft else speed_hz
        out.append(electrical_rule(fv, vv, m.line_frequency_hz, fm, sev.velocity_rms_mm_s or 1.0, zone=zone, component=m.name, th=th))
    return out


def gear_step(sp: Spectra, machine: Machine, ff, fs: float, th: RuleThresholds, notes: list) -> list[RuleResult]:
    """GMF with sidebands for each mesh (checked once, on the gear that names its mate)."""
    out = []
    for name, g in ff.gears.items():
        if g.get("mates_with") and machine.gears and not any(gg.name == name and gg.meshes_with for gg in machine.gears):
            continue
        if g["gear_mesh_hz"] >= 0.45 * fs:
            notes.append(f"gear {name}: GMF {g['gear_mesh_hz']:.1f} Hz is above the usable band of fs = {fs:g} Hz; not checked")
            continue
        shafts = {g["shaft"]: g["shaft_hz"]}
        on_shaft = {g["shaft"]: name}
        if g.get("mates_with"):
            mate = ff.gears[g["mates_with"]]
            shafts[mate["shaft"]] = mate["shaft_hz"]
            on_shaft[mate["shaft"]] = g["mates_with"]
        out.append(gear_rule(sp.frequency_hz, sp.acceleration, g["gear_mesh_hz"], shafts, component=name, th=th, gear_on_shaft=on_shaft))
    return out
