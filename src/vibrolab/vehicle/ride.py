"""Ride analysis: a vehicle model driven over a road at a speed, and the ride metrics.

Road → base inputs.  A wheel at longitudinal position x_j (m, + forward of the body reference
point) and lateral position y_j (+ left) travelling at speed v sees the road height
u_j(t) = h(v·t + x_j, y_j): the rear wheels follow the front ones by the wheelbase over v
(and over a random road the left and right tracks are the two tracks of the profile).  The
positions come from ``system.metadata["road_inputs"]`` = {base: {"x": …, "y": …}} of the
library vehicles; a model without it has every base at x = y = 0.

Ride metrics (:class:`RideMetrics`), each the textbook quantity of ride studies (Gillespie,
*Fundamentals of Vehicle Dynamics*, ch. 5; Wong, *Theory of Ground Vehicles*, 4th ed., ch. 7;
Mitschke & Wallentowitz, *Dynamik der Kraftfahrzeuge*):

* comfort: ISO 2631-1 Wk-weighted r.m.s. vertical acceleration of the seat/passenger dofs
  (``metadata["comfort_dofs"]``) or else the body heave; VDV, crest factor, MTVV, comfort band
  (time path); body pitch/roll angle and We-weighted angular acceleration where present;
* suspension working space: r.m.s. and peak of the dynamic deformation of every element named
  ``suspension…`` (the relative travel, about the static position);
* road holding: dynamic tyre load r.m.s. over the static load for every element that touches a
  road input (``tyre…``), and wheel lift-off — the total (static + dynamic) contact force
  reaching zero.  The linear model keeps pulling on the road after lift-off, so results past
  that point are only indicative; a warning says so.

Two paths: :func:`ride_time_response` (time simulation over a road profile; any road) and
:func:`ride_random` (frequency domain, ISO 8608 class PSD; exact r.m.s., fast).  They are
checked against each other in ``tests/crosscheck/test_ride_freq_vs_time.py``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from .._deprecation import renamed_arguments
from .._fields import constant, json_dict
from ..validation import require_speed
from ..exceptions import ModelError, ParameterError, VibrolabWarning
from .comfort import (apply_weighting, comfort_band, crest_factor, mtvv, vibration_dose_value,
                      weighted_rms, weighting_magnitude)
from .layout import WheelInput, body_rotations, comfort_dofs, iso8608_random_profile_for, wheel_inputs  # noqa: F401
from .road import N_MAX, N_MIN, ProfileRoad, Road, SineRoad, iso8608_psd, track_coherence

#: Standard gravity (m/s², CGPM 1901) for static loads.
GRAVITY = 9.80665
#: Run-up (s) simulated before t = 0 when the road does not start at zero height.
LEAD_IN = 5.0


# ---------------------------------------------------------------------- vehicle layout
def _element_names(system):
    names = []
    for e in system.elements:
        if e.name not in names:
            names.append(e.name)
    return names


def suspension_elements(system) -> list[str]:
    """Elements named ``suspension…`` (else every element not touching a base)."""
    names = _element_names(system)
    sus = [n for n in names if n.startswith("suspension")]
    if sus:
        return sus
    return [n for n in names if not any(np.any(e.base_vector) for e in system.elements if e.name == n)]


def contact_elements(system) -> list[str]:
    """Elements touching a road input: the tyres (or the suspension of a 1-dof quarter car)."""
    return [n for n in _element_names(system)
            if any(e.base_vector.size and np.any(e.base_vector) for e in system.elements if e.name == n)]


def static_forces(system, names, gravity: float = GRAVITY) -> dict[str, float]:
    """Static tension (N) of each named element under gravity (−g on every translation dof,
    all translations vertical as in the vehicle models; rotations carry no weight about their
    centre of mass).  K q_s = −g·M·e, δ_s = g·q_s, F_s = k δ_s."""
    M, K = system.dense("mass_matrix"), system.dense("stiffness_matrix")
    e = np.array([1.0 if k == "translation" else 0.0 for k in system.dof_kinds])
    try:
        q = np.linalg.solve(K, -gravity * M @ e)
    except np.linalg.LinAlgError:
        raise ModelError(f"model {system.name!r}: stiffness matrix is singular; no static equilibrium for the tyre loads") from None
    out = {}
    for n in names:
        k = sum(el.value for el in system.elements if el.name == n and el.kind == "spring")
        g = next(el.dof_vector for el in system.elements if el.name == n)
        out[n] = float(k * (g @ q))
    return out


@renamed_arguments(speed="speed_m_s")
def road_base_inputs(road: Road, system, speed_m_s: float, time) -> dict[str, np.ndarray]:
    """Base displacement of every road input: u_j(t) = h(v t + x_j, y_j)."""
    v = _speed(speed_m_s)
    t = np.asarray(time, dtype=float)
    return {w.base: np.asarray(road.height(v * t + w.x, w.y), dtype=float) for w in wheel_inputs(system)}


def _speed(speed) -> float:
    return require_speed(speed, "speed", "m/s")


# ---------------------------------------------------------------------- results
#: Headline keys of the frequency-domain result shown beside a time-domain one.
FREQUENCY_DOMAIN_KEYS = ("weighted_rms_acceleration_m_s2", "vdv_m_s1_75", "suspension_travel_rms_m",
                         "suspension_travel_peak_m", "dynamic_tyre_load_ratio_rms", "lift_off_fraction",
                         "comfort_band", "notes")


@dataclass(frozen=True)
class RideMetrics:
    """Ride comfort, suspension travel and road holding of one vehicle/road/speed case.

    Returned by :func:`ride`, :func:`ride_time_response`, :func:`ride_random` and
    :func:`ride_assessment`.  Headline values are the first comfort dof, the largest travel
    and the largest tyre-load ratio; per-channel detail is in ``comfort``, ``suspension``,
    ``tyres`` and ``rotations``.

    Parameters
    ----------
    method : str
        ``"time"`` (simulation of a profile) or ``"frequency"`` (random response to a road
        PSD; VDV and peaks are then Gaussian estimates over ``duration``).
    speed : float
        m/s.
    duration : float
        s.
    road : dict
        The road's description.
    comfort_dof : str
        The dof whose acceleration is weighted.
    weighted_rms_acceleration : float
        a_w, m/s² (ISO 2631-1 Wk).
    vdv : float
        Vibration dose value, m/s^1.75.
    crest_factor, mtvv : float or None
        Peak/r.m.s. and maximum transient vibration value (m/s², 1 s running r.m.s.); None on
        the frequency path.
    suspension_travel_rms, suspension_travel_peak : float
        m.
    dynamic_tyre_load_ratio_rms : float
        r.m.s. dynamic over static tyre load.
    wheel_lift_off : bool
        Whether the dynamic load exceeds the static one (frequency path: the ratio reaches 1/3).
    lift_off_fraction : float
        Fraction of the time with lift-off.
    comfort, suspension, tyres, rotations : dict, optional
        Per-channel metrics.
    model : str, optional
        The vehicle's name.
    series : dict, optional
        Time histories (time path) or PSDs (frequency path) for plotting.
    frequency_domain : RideMetrics, optional
        The frequency-path result attached by :func:`ride_assessment`.

    Examples
    --------
    >>> import vibrolab as vl
    >>> car = vl.load_model("quarter-car-2dof")
    >>> m = vl.ride_random(car, 20.0, road_class="C")
    >>> m.method, m.comfort_dof, round(m.weighted_rms_acceleration, 3), round(m.suspension_travel_rms * 1e3, 2)
    ('frequency', 'body', 1.16, 12.1)
    """

    method: str
    speed: float
    duration: float
    road: dict
    comfort_dof: str
    weighted_rms_acceleration: float
    vdv: float
    crest_factor: float | None
    mtvv: float | None
    suspension_travel_rms: float
    suspension_travel_peak: float
    dynamic_tyre_load_ratio_rms: float
    wheel_lift_off: bool
    lift_off_fraction: float
    comfort: dict = field(default_factory=dict)
    suspension: dict = field(default_factory=dict)
    tyres: dict = field(default_factory=dict)
    rotations: dict = field(default_factory=dict)
    model: str = ""
    series: dict = field(default_factory=dict, repr=False, compare=False)
    #: The frequency-domain result for the same road's PSD, beside a time-domain result.
    frequency_domain: "RideMetrics | None" = field(default=None, repr=False, compare=False)

    @property
    def comfort_band(self) -> str:
        return comfort_band(self.weighted_rms_acceleration)

    #: JSON key -> attribute (``to_dict`` adds the notes and the frequency-domain twin)
    JSON_KEYS = {
        "model": "model",
        "method": "method",
        "speed_m_s": "speed",
        "duration_s": "duration",
        "road": "road",
        "comfort_dof": "comfort_dof",
        "weighting": constant("Wk"),
        "weighted_rms_acceleration_m_s2": "weighted_rms_acceleration",
        "vdv_m_s1_75": "vdv",
        "crest_factor": "crest_factor",
        "mtvv_m_s2": "mtvv",
        "comfort_band": "comfort_band",
        "suspension_travel_rms_m": "suspension_travel_rms",
        "suspension_travel_peak_m": "suspension_travel_peak",
        "dynamic_tyre_load_ratio_rms": "dynamic_tyre_load_ratio_rms",
        "wheel_lift_off": "wheel_lift_off",
        "lift_off_fraction": "lift_off_fraction",
        "comfort": "comfort",
        "suspension": "suspension",
        "tyres": "tyres",
        "rotations": "rotations",
    }

    def to_dict(self) -> dict:
        d = json_dict(self, self.JSON_KEYS)
        if self.method == "frequency":
            d["notes"] = ("frequency-domain random response: r.m.s. values exact for the road PSD; VDV, peak travel "
                          "and lift-off fraction are Gaussian estimates over duration_s")
        if self.frequency_domain is not None:
            fd = self.frequency_domain.to_dict()
            d["frequency_domain"] = {k: fd[k] for k in FREQUENCY_DOMAIN_KEYS}
        return d

    def summary(self) -> str:
        lines = [f"{self.model or 'model'} at {self.speed:g} m/s on {self.road.get('name', self.road.get('type', 'road'))} ({self.method} domain)",
                 f"  weighted r.m.s. acceleration ({self.comfort_dof}, Wk): {self.weighted_rms_acceleration:.4g} m/s²  [{self.comfort_band}]",
                 f"  VDV: {self.vdv:.4g} m/s^1.75",
                 f"  suspension travel r.m.s. / peak: {self.suspension_travel_rms:.4g} / {self.suspension_travel_peak:.4g} m",
                 f"  dynamic tyre load r.m.s. / static: {self.dynamic_tyre_load_ratio_rms:.4g}"
                 + ("  (wheel lift-off)" if self.wheel_lift_off else "")]
        if self.frequency_domain is not None:
            f = self.frequency_domain
            lines.append(f"  frequency domain: weighted r.m.s. {f.weighted_rms_acceleration:.4g} m/s², travel r.m.s. "
                         f"{f.suspension_travel_rms:.4g} m, tyre load ratio {f.dynamic_tyre_load_ratio_rms:.4g}")
        return "\n".join(lines)

    def to_dataframe(self):
        """The per-channel metrics as a long table: one row per (group, channel, quantity) with
        its ``value``; groups are ``comfort``, ``suspension``, ``tyres``, ``rotations``, and the
        headline numbers of :meth:`to_dict` come first as group ``"ride"`` (channel "")."""
        import pandas as pd

        d = self.to_dict()
        rows = [("ride", "", k, v) for k, v in d.items()
                if not isinstance(v, (dict, list)) and k not in ("model", "method", "comfort_dof", "weighting", "notes")]
        for group in ("comfort", "suspension", "tyres", "rotations"):
            for channel, values in (d.get(group) or {}).items():
                rows += [(group, channel, k, v) for k, v in values.items()]
        return pd.DataFrame(rows, columns=["group", "channel", "quantity", "value"])

    def plot(self, ax=None, **style):
        """Time histories or PSDs (:func:`vibrolab.plotting.ride.plot_ride`); returns the Figure."""
        from ..plotting.ride import plot_ride

        return plot_ride(self, ax=ax, **style)


# ---------------------------------------------------------------------- time path
def _simulate(system, t, base, outputs):
    """Dof displacement and acceleration (n_dof, n_t) and derived outputs for base displacements.

    Uses the exact solver of :func:`vibrolab.analysis.time.simulate` (issue 4); element
    deformations and forces come from its derived outputs (``"<element>.deformation"``,
    ``"<element>.force"`` — the spring and damper of a strut together, with the base velocity of
    its piecewise-linear input).
    """
    from ..analysis.time import simulate

    res = simulate(system, t, base=base, outputs=outputs)
    return np.asarray(res.displacement), np.asarray(res.acceleration), {k: np.asarray(v) for k, v in res.outputs.items()}


@renamed_arguments(speed="speed_m_s")
def default_duration(road: Road, system, speed_m_s: float) -> float:
    """Time to drive over the road's features plus 3 s to settle (random roads: 30 s; sine
    roads: 10 s plus 10 wavelengths)."""
    if getattr(road, "is_random", False):
        return 30.0
    if isinstance(road, SineRoad):  # endless: 10 s to settle plus 10 wavelengths
        return 10.0 + 10.0 * road.wavelength / speed_m_s
    xs = [w.x for w in wheel_inputs(system)]
    extent = max(road.length_needed(), 1.0) - min(xs) + max(0.0, max(xs))
    return extent / speed_m_s + 3.0


@renamed_arguments(speed="speed_m_s")
def ride_time_response(system, road: Road, speed_m_s: float, *, duration: float | None = None,
                       fs: float = 1000.0, gravity: float = GRAVITY, keep_series: bool = True) -> RideMetrics:
    """Simulate a vehicle over a road at constant speed and compute the ride metrics.

    Parameters
    ----------
    system : System
        A vehicle model.
    road : Road
        A road (:func:`bump`, :class:`SineRoad`, :func:`iso8608_road`, :func:`read_road_csv`, ...).
    speed_m_s : float
        v, m/s (> 0).
    duration : float, optional
        s (default: long enough for the road's features and the decay after them).
    fs : float, optional
        Simulation and evaluation rate, Hz (>= 500 Hz keeps the digital Wk filter within
        1–2 % of the standard's analogue magnitude up to 80 Hz).
    gravity : float, optional
        m/s², for the static tyre loads.
    keep_series : bool, optional
        Keep the time histories for plotting.

    Returns
    -------
    RideMetrics

    Raises
    ------
    ParameterError
        A non-positive speed, duration or rate, or too many samples.

    Notes
    -----
    At t = 0 the reference point is at road distance 0.  A road that does not start at zero
    height (a random road) is driven onto during a lead-in run-up that is not part of the
    metrics.  Weighting Wk and VDV/MTVV as ISO 2631-1:1997 (REFERENCE §6.1–6.2).

    Examples
    --------
    A 10 mm, 10 m sine road at 10 m/s (1 Hz); the steady state gives
    a_w = Wk(1 Hz)·ω²·T_body·A/√2 = 0.299 m/s² (T_body from the 2-dof closed form):

    >>> import vibrolab as vl
    >>> car = vl.load_model("quarter-car-2dof")
    >>> m = vl.ride_time_response(car, vl.SineRoad(0.01, 10.0), 10.0, duration=20.0)
    >>> m.method, f"{m.weighted_rms_acceleration:.2f}", f"{m.suspension_travel_rms * 1e3:.1f}"
    ('time', '0.30', '9.0')
    """
    v = _speed(speed_m_s)
    if duration is None:
        duration = default_duration(road, system, v)
    duration = float(duration)
    if not math.isfinite(duration) or duration <= 0:
        raise ParameterError(f"duration: must be positive, got {duration!r} s")
    if fs <= 0 or not math.isfinite(fs):
        raise ParameterError(f"fs: must be positive, got {fs!r} Hz")
    n_t = int(round(duration * fs)) + 1
    if n_t > 5_000_000:
        raise ParameterError(f"duration × fs = {n_t} samples is too many; shorten the duration or lower fs")
    t = np.arange(n_t) / fs
    _check_road_extent(road, system, v, duration)
    wavelength = getattr(road, "wavelength", None)
    if wavelength and v / wavelength > fs / 2:  # sampled below Nyquist: the road is aliased (issue #15)
        warnings.warn(f"road: a {wavelength:g} m wavelength at {v:g} m/s excites {v / wavelength:.3g} Hz, above half "
                      f"the sample rate ({fs / 2:g} Hz); the time response is aliased (raise fs)", VibrolabWarning, stacklevel=2)
    base = road_base_inputs(road, system, v, t)
    sus_names = suspension_elements(system)
    tyre_names = contact_elements(system)
    outputs = [f"{n}.deformation" for n in sus_names] + [f"{n}.force" for n in tyre_names]
    q, qdd, qdd_full, out, n_lead = _drive(system, road, v, t, fs, base, outputs)

    def weighted(i, name):  # weight over the run-up too, so the filter has settled at t = 0
        return apply_weighting(qdd_full[i], fs, name)[n_lead:]

    series = {"time_s": t, "base": base}
    cdofs = comfort_dofs(system)
    comfort = _comfort_channels(system, cdofs, qdd, weighted, fs, series)
    rotations = _rotation_channels(system, q, qdd, weighted, series)
    suspension = {}
    for n in sus_names:
        delta = out[f"{n}.deformation"]
        suspension[n] = {"travel_rms_m": float(weighted_rms(delta)), "travel_peak_m": float(np.max(np.abs(delta)))}
        series.setdefault("travel", {})[n] = delta
    tyres, any_lift = _tyre_channels(system, tyre_names, out, t, gravity, series)
    c0 = comfort[cdofs[0]]
    return RideMetrics(
        method="time", speed=v, duration=duration, road=road.to_dict(), comfort_dof=cdofs[0],
        weighted_rms_acceleration=c0["weighted_rms_acceleration_m_s2"], vdv=c0["vdv_m_s1_75"],
        crest_factor=c0["crest_factor"], mtvv=c0["mtvv_m_s2"],
        suspension_travel_rms=max((s["travel_rms_m"] for s in suspension.values()), default=math.nan),
        suspension_travel_peak=max((s["travel_peak_m"] for s in suspension.values()), default=math.nan),
        dynamic_tyre_load_ratio_rms=max((s["dynamic_load_ratio_rms"] for s in tyres.values()), default=math.nan),
        wheel_lift_off=any_lift, lift_off_fraction=max((s["lift_off_fraction"] for s in tyres.values()), default=0.0),
        comfort=comfort, suspension=suspension, tyres=tyres, rotations=rotations, model=system.name,
        series=series if keep_series else {},
    )


def _drive(system, road, v, t, fs, base, outputs):
    """(q, q'' for t ≥ 0, q'' including the run-up, outputs, run-up samples).

    Drive-in: a road that does not start at zero height would be a step input at t = 0, so a
    LEAD_IN run-up on the same road is simulated, faded in over its first 2 s (half-cosine),
    and only t ≥ 0 is kept, where the road is exact and the start transient has died out."""
    if not any(abs(u[0]) > 0 for u in base.values()):
        q, qdd, out = _simulate(system, t, base, outputs)
        return q, qdd, qdd, out, 0
    n_lead = int(round(LEAD_IN * fs))
    tl = np.arange(-n_lead, t.size) / fs
    fade = np.clip((tl + LEAD_IN) / 2.0, 0.0, 1.0)
    fade = 0.5 * (1.0 - np.cos(np.pi * fade))
    full = {b: u * fade for b, u in road_base_inputs(road, system, v, tl).items()}
    q, qdd_full, out = _simulate(system, tl - tl[0], full, outputs)
    out = {k: val[..., n_lead:] for k, val in out.items()}
    return q[:, n_lead:], qdd_full[:, n_lead:], qdd_full, out, n_lead


def _comfort_channels(system, cdofs, qdd, weighted, fs, series) -> dict:
    """ISO 2631-1 Wk values of each comfort dof (Wk-weighted r.m.s., VDV, crest factor, MTVV)."""
    comfort = {}
    for d in cdofs:
        a = qdd[system.dof_index(d)]
        aw = weighted(system.dof_index(d), "Wk")
        comfort[d] = {"weighted_rms_acceleration_m_s2": float(weighted_rms(aw)),
                      "rms_acceleration_m_s2": float(weighted_rms(a)),
                      "vdv_m_s1_75": float(vibration_dose_value(aw, fs)),
                      "crest_factor": _finite(crest_factor(aw)),
                      "mtvv_m_s2": mtvv(aw, fs)}
        if d == cdofs[0]:
            series["acceleration"] = a
            series["weighted_acceleration"] = aw
    return comfort


def _rotation_channels(system, q, qdd, weighted, series) -> dict:
    """Pitch/roll angles and their (We-weighted) angular accelerations."""
    rotations = {}
    for d in body_rotations(system):
        i = system.dof_index(d)
        aw = weighted(i, "We")
        rotations[d] = {"rms_rad": float(weighted_rms(q[i])), "peak_rad": float(np.max(np.abs(q[i]))),
                        "acceleration_rms_rad_s2": float(weighted_rms(qdd[i])),
                        "weighted_rms_acceleration_rad_s2": float(weighted_rms(aw))}
        series[d] = q[i]
    return rotations


def _tyre_channels(system, tyre_names, out, t, gravity, series):
    """Dynamic tyre load against the static load, and lift-off (load reaching zero)."""
    tyres = {}
    static = static_forces(system, tyre_names, gravity)
    any_lift = False
    for n in tyre_names:
        force = out[f"{n}.force"]
        fs_ = static[n]
        ratio = float(weighted_rms(force) / abs(fs_)) if fs_ else math.nan
        total = fs_ + force
        lifted = total * np.sign(fs_) <= 0 if fs_ else np.zeros(t.size, bool)
        any_lift |= bool(np.any(lifted))
        tyres[n] = {"static_load_n": abs(fs_), "lift_off_dynamic_force_n": -fs_,
                    "dynamic_load_rms_n": float(weighted_rms(force)),
                    "dynamic_load_ratio_rms": ratio, "lift_off": bool(np.any(lifted)),
                    "lift_off_fraction": float(np.mean(lifted)),
                    "first_lift_off_s": float(t[np.argmax(lifted)]) if np.any(lifted) else None}
        series.setdefault("tyre_force", {})[n] = force
    if any_lift:
        warnings.warn("wheel lift-off: the tyre load reached zero; the linear model's response after that is only indicative",
                      VibrolabWarning, stacklevel=3)
    return tyres, any_lift


def _check_road_extent(road, system, speed, duration):
    """Warn when the vehicle drives past the end of a sampled profile (held at its end value)
    or round a periodic synthesised one more than once (the road then repeats)."""
    if not isinstance(road, ProfileRoad):
        return
    xs = [w.x for w in wheel_inputs(system)]
    reach = speed * duration + max(xs)
    if road.periodic:
        period = road.distance[-1] - road.distance[0] + road.spacing
        if speed * duration > period:
            warnings.warn(f"road {road.name!r}: {speed * duration:.0f} m driven on a profile that repeats every "
                          f"{period:.0f} m; synthesise a longer road", VibrolabWarning, stacklevel=3)
    elif reach > road.distance[-1] or min(xs) < road.distance[0]:
        warnings.warn(f"road {road.name!r}: the wheels reach {reach:.1f} m but the profile covers "
                      f"{road.distance[0]:g}–{road.distance[-1]:g} m; heights are held at the end values outside it",
                      VibrolabWarning, stacklevel=3)


def _finite(x):
    x = float(x)
    return x if math.isfinite(x) else None


# ---------------------------------------------------------------------- frequency path
@renamed_arguments(speed="speed_m_s")
def ride_frequency_grid(system, speed_m_s: float, n_min: float = N_MIN, n_max: float = N_MAX, points: int = 1200):
    """Log-spaced temporal frequencies v·n over the road band, refined around every damped mode."""
    v = _speed(speed_m_s)
    f_lo, f_hi = v * n_min, v * n_max
    grid = [np.geomspace(f_lo, f_hi, points)]
    try:
        from scipy.linalg import eigvals

        M, C, K = (system.dense(a) for a in ("mass_matrix", "damping_matrix", "stiffness_matrix"))
        n = M.shape[0]
        Minv = np.linalg.inv(M)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
        lam = eigvals(A)
        for s in lam[lam.imag > 0]:
            wn = abs(s)
            zeta = -s.real / wn if wn > 0 else 1.0
            fr = s.imag / (2 * math.pi)
            half = max(zeta, 1e-4) * wn / (2 * math.pi)
            grid.append(fr + half * np.linspace(-8, 8, 81))
    except (np.linalg.LinAlgError, ValueError):
        pass
    f = np.concatenate(grid)
    f = np.unique(f[(f >= f_lo) & (f <= f_hi)])
    return f


@renamed_arguments(speed="speed_m_s")
def road_input_psd(system, frequency_hz, speed_m_s: float, *, road_class="C", convention="geometric_mean",
                   reference_psd=None, waviness=2.0, track_width=None):
    """Cross-PSD matrix (n_base, n_base, n_f) of the road inputs at ``speed`` (m²/Hz).

    Temporal PSD of one track: G_u(f) = Gd(n)/v with n = f/v (ISO 8608 §; a profile at speed v
    maps distance to time, Newland ch. 5 for the change of variable).  Wheels on one track are
    delayed copies (delay −x_j/v); the two tracks (y of opposite sign) are linked by the
    isotropic-surface ρ(n) of :func:`vibrolab.vehicle.road.track_coherence`, with ``track_width``
    defaulting to the distance between the left and right wheels.
    """
    from ..analysis.random import delayed_input_psd

    v = _speed(speed_m_s)
    f = np.asarray(frequency_hz, dtype=float)
    wheels = wheel_inputs(system)
    n = f / v
    g = iso8608_psd(n, road_class, convention=convention, waviness=waviness, reference_psd=reference_psd) / v
    ys = np.array([w.y for w in wheels])
    groups = np.where(ys > 1e-9, 1, np.where(ys < -1e-9, -1, 0))
    if track_width is None:
        left, right = ys[ys > 1e-9], ys[ys < -1e-9]
        track_width = (left.mean() - right.mean()) if left.size and right.size else 0.0
    rho = track_coherence(n, track_width)
    # a wheel on the centre line (y = 0) is on the "same" track as everything else
    if np.any(groups == 0) and np.any(groups != 0):
        groups = np.where(groups == 0, 1, groups)
    delays = np.array([-w.x / v for w in wheels])
    return delayed_input_psd(f, g, delays, groups=groups, cross_coherence=rho)


def _davenport_peak(sigma, m0, m2, duration):
    """Expected largest |x| of a stationary Gaussian process over ``duration`` (Davenport 1964,
    *Proc. ICE* 28:187–196): σ(√(2 ln ν T) + γ/√(2 ln ν T)), ν = 2·(1/2π)√(m2/m0) counting both
    signs, γ = 0.5772."""
    if sigma <= 0 or m0 <= 0:
        return 0.0
    nu = 2.0 * math.sqrt(max(m2, 0.0) / m0) / (2 * math.pi)
    x = 2.0 * math.log(max(nu * duration, 1.0 + 1e-9))
    r = math.sqrt(x)
    return float(sigma * (r + 0.5772 / r)) if r > 0 else float(sigma)


@renamed_arguments(speed="speed_m_s")
def ride_random(system, speed_m_s: float, *, road_class="C", convention="geometric_mean", reference_psd=None,
                waviness=2.0, n_min=N_MIN, n_max=N_MAX, track_width=None, duration: float = 60.0,
                frequency_hz=None, gravity: float = GRAVITY, keep_series: bool = True) -> RideMetrics:
    """Ride metrics from the random response to an ISO 8608 road PSD (frequency domain).

    Parameters
    ----------
    system : System
        A vehicle model (library ``quarter-car-2dof``, ``half-car``, ``full-car``, or a file
        with ``kind = "vehicle"`` metadata).
    speed_m_s : float
        v, m/s (> 0).
    road_class : str, optional
        ISO 8608 class ``"A"`` … ``"H"``.
    convention, reference_psd, waviness, n_min, n_max : optional
        The road PSD, as in :func:`iso8608_road`.
    track_width : float, optional
        m: partially coherent left and right tracks (full car).
    duration : float, optional
        s, for the Gaussian VDV, peak and lift-off estimates (default 60).
    frequency_hz : array_like, optional
        The integration grid, Hz (default: fine near every mode).
    gravity : float, optional
        m/s², for the static tyre loads.
    keep_series : bool, optional
        Keep the PSDs for plotting.

    Returns
    -------
    RideMetrics

    Raises
    ------
    ParameterError
        A non-positive speed, an unknown class.

    Notes
    -----
    At speed v the road PSD in time is G(f) = Gd(f/v)/v.  r.m.s. values are the exact
    integrals √∫ W(f)² H(f)² G(f) df over [v·n_min, v·n_max] (Newland, *An Introduction to
    Random Vibrations*, 3rd ed., ch. 7; W the ISO 2631-1 weighting); VDV ≈ (3σ⁴T)^¼
    (fourth moment of a Gaussian); the peak travel is Davenport's expected maximum; the
    lift-off fraction is ½·erfc(1/(√2·ratio)), flagged at ratio 1/3 (the "3σ" limit).

    Examples
    --------
    Checked against √∫ Wk² ω⁴ T_body² G df evaluated independently with numpy:

    >>> import vibrolab as vl
    >>> car = vl.load_model("quarter-car-2dof")
    >>> m = vl.ride_random(car, 20.0, road_class="C")
    >>> round(m.weighted_rms_acceleration, 3), round(m.suspension_travel_rms, 5)
    (1.16, 0.0121)
    """
    from ..analysis.random import base_receptance, output_frf, random_response

    v = _speed(speed_m_s)
    f = ride_frequency_grid(system, v, n_min, n_max) if frequency_hz is None else np.asarray(frequency_hz, float)
    S = road_input_psd(system, f, v, road_class=road_class, convention=convention, reference_psd=reference_psd,
                       waviness=waviness, track_width=track_width)
    cdofs = comfort_dofs(system)
    rots = body_rotations(system)
    sus = suspension_elements(system)
    tyr = contact_elements(system)
    outputs = ([f"{d}:acceleration" for d in cdofs] + [d for d in rots] + [f"{d}:acceleration" for d in rots]
               + sus + [f"{n}:force" for n in tyr])
    Hq = base_receptance(system, f, list(system.bases))
    H = output_frf(system, f, outputs, list(system.bases), receptance=Hq)
    res = random_response(system, f, S, outputs=outputs, frf=H)
    wk2 = weighting_magnitude("Wk", f) ** 2
    we2 = weighting_magnitude("We", f) ** 2

    def integ(g):
        return float(math.sqrt(max(np.trapezoid(g, f), 0.0)))

    comfort = {}
    for d in cdofs:
        g = res.psd[res.outputs.index(f"{d}:acceleration")]
        aw = integ(wk2 * g)
        comfort[d] = {"weighted_rms_acceleration_m_s2": aw, "rms_acceleration_m_s2": integ(g),
                      "vdv_m_s1_75": (3.0 * aw ** 4 * duration) ** 0.25, "crest_factor": None, "mtvv_m_s2": None}
    rotations = {}
    for d in rots:
        ga = res.psd[res.outputs.index(f"{d}:acceleration")]
        rotations[d] = {"rms_rad": res[d], "acceleration_rms_rad_s2": integ(ga),
                        "weighted_rms_acceleration_rad_s2": integ(we2 * ga)}
    suspension = {}
    for n in sus:
        sig = res[n]
        peak = _davenport_peak(sig, res.spectral_moment(n, 0), res.spectral_moment(n, 2), duration)
        suspension[n] = {"travel_rms_m": sig, "travel_peak_m": peak}
    static = static_forces(system, tyr, gravity)
    tyres = {}
    for n in tyr:
        sig = res[f"{n}:force"]
        ratio = sig / abs(static[n]) if static[n] else math.nan
        p = 0.5 * math.erfc(1.0 / (math.sqrt(2.0) * ratio)) if ratio > 0 else 0.0
        tyres[n] = {"static_load_n": abs(static[n]), "lift_off_dynamic_force_n": -static[n], "dynamic_load_rms_n": sig, "dynamic_load_ratio_rms": ratio,
                    "lift_off": bool(ratio >= 1.0 / 3.0), "lift_off_fraction": p}
    road = {"type": "iso8608", "name": f"ISO 8608 class {str(road_class).upper() if reference_psd is None else 'custom'}",
            "road_class": str(road_class).upper() if reference_psd is None else "custom", "convention": convention,
            "reference_psd_m3": float(reference_psd) if reference_psd is not None else float(iso8608_psd([0.1], road_class, convention=convention)[0]),
            "waviness": waviness, "n_min_cycles_m": n_min, "n_max_cycles_m": n_max}
    c0 = comfort[cdofs[0]]
    series = {"frequency_hz": f, "psd": {o: res.psd[i] for i, o in enumerate(res.outputs)},
              "weighting_wk": np.sqrt(wk2)} if keep_series else {}
    lift_frac = max((t["lift_off_fraction"] for t in tyres.values()), default=0.0)
    return RideMetrics(
        method="frequency", speed=v, duration=float(duration), road=road, comfort_dof=cdofs[0],
        weighted_rms_acceleration=c0["weighted_rms_acceleration_m_s2"], vdv=c0["vdv_m_s1_75"],
        crest_factor=None, mtvv=None,
        suspension_travel_rms=max((s["travel_rms_m"] for s in suspension.values()), default=math.nan),
        suspension_travel_peak=max((s["travel_peak_m"] for s in suspension.values()), default=math.nan),
        dynamic_tyre_load_ratio_rms=max((t["dynamic_load_ratio_rms"] for t in tyres.values()), default=math.nan),
        wheel_lift_off=any(t["lift_off"] for t in tyres.values()), lift_off_fraction=lift_frac,
        comfort=comfort, suspension=suspension, tyres=tyres, rotations=rotations, model=system.name, series=series,
    )


@renamed_arguments(speed="speed_m_s")
def ride(system, road: Road, speed_m_s: float, *, duration=None, fs: float = 1000.0, seed=None, method: str = "auto"):
    """Ride metrics of a vehicle on a road at a speed: the one entry point.

    Parameters
    ----------
    system : System
        A vehicle model.
    road : Road or str
        A :class:`~vibrolab.vehicle.road.Road`, or an ISO 8608 class letter.
    speed_m_s : float
        v, m/s (> 0).
    duration : float, optional
        s.
    fs : float, optional
        Simulation rate, Hz (time path).
    seed : int, optional
        Seed for a class letter synthesised for the time path.
    method : str, optional
        ``"time"`` simulates the profile; ``"frequency"`` uses the road's PSD (ISO 8608
        roads only); ``"auto"`` (default) = time.

    Returns
    -------
    RideMetrics

    Raises
    ------
    ParameterError
        An unknown method, or ``"frequency"`` for a road without a PSD.

    Examples
    --------
    >>> import vibrolab as vl
    >>> car = vl.load_model("quarter-car-2dof")
    >>> m = vl.ride(car, "C", 20.0, method="frequency")
    >>> m.method, round(m.weighted_rms_acceleration, 3)
    ('frequency', 1.16)
    """
    v = _speed(speed_m_s)
    if isinstance(road, str):
        road = iso8608_random_profile_for(system, road, v, duration or 30.0, seed=seed)
    if method == "frequency":
        info = getattr(road, "psd_info", None)
        if not info:
            raise ParameterError("method='frequency' needs a random ISO 8608 road (a PSD); use the time path for this road")
        custom = info["road_class"] == "custom"
        return ride_random(system, v, road_class="C" if custom else info["road_class"],
                           convention=info["convention"] if not custom else "geometric_mean",
                           reference_psd=info["reference_psd_m3"] if custom else None, waviness=info["waviness"],
                           n_min=info["n_min_cycles_m"], n_max=info["n_max_cycles_m"],
                           track_width=info.get("track_width_m"), duration=duration or 60.0)
    if method not in ("auto", "time"):
        raise ParameterError(f"method: must be 'auto', 'time' or 'frequency', got {method!r}")
    return ride_time_response(system, road, v, duration=duration, fs=fs)


def __getattr__(name):  # moved to vibrolab.vehicle.assessment; old imports keep working
    if name in ("road_for_vehicle", "ride_assessment"):
        from . import assessment

        return getattr(assessment, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
