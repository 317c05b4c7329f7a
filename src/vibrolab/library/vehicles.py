"""Vehicle ride models: quarter cars, half cars (pitch plane), full cars, seated occupants.

Naming contract (the ride code depends on it): struts are a spring and a damper sharing one
name; bases are the road inputs ``road`` / ``road_<position>``; every spec carries metadata
``kind = "vehicle"``, ``road_inputs = {base: {"x": m forward of the CG, "y": m to the left}}``,
``wheelbase_m``, ``track_m`` (where applicable) and ``comfort_dofs`` (where comfort is read).

Sign conventions (``model/builder.py``): a body point at (x, y) moves z + x·θ + y·φ, x
positive forward, y positive to the left; heave z up.  So pitch θ > 0 lifts the front.

Parameter sources (``/work/shared/REFERENCE.md`` §6.4):

* quarter cars: the models issue's example (250 kg, 40 kg, 16 kN/m, 1.0 kN·s/m, 160 kN/m),
  inside the passenger-car range of §6.4 (MathWorks active-suspension example [S18]: 300 kg,
  60 kg, 16 kN/m, 1 kN·s/m, 190 kN/m);
* half and full cars: Jazar, *Vehicle Dynamics: Theory and Application*, Springer, full-car
  example ("Example 508"), as transcribed in a public MATLAB script [S21] ⚑ not checked against
  the book.  Its damper value, c = 5000 N·s/m per corner, is flagged ⚑ in REFERENCE.md as high:
  with Jazar's soft springs (10 and 13 kN/m on ≈ 210 kg per corner) it over-damps the body
  modes (ζ ≈ 1.7).  The default here is therefore c = 1000 N·s/m, the low end of the
  passenger-car range of REFERENCE.md §6.4 (cs 1–2.5 kN·s/m), which gives body-mode damping
  ratios of about 0.3, inside the usual 0.2–0.4; ``--set suspension.damping="5 kN*s/m"``
  restores Jazar's value;
* seats: a seat cushion plus occupant as one mass tuned to ≈ 4 Hz, the classic seated-human
  vertical resonance (Griffin, *Handbook of Human Vibration*, Academic Press 1990, ch. 5)
  ⚑ illustrative values, not from a measured seat.
"""

from __future__ import annotations

import math

from ._entries import Param, model, model_spec

# --- Jazar full-car set (REFERENCE.md §6.4, [S21] ⚑) ---------------------------------------
JAZAR = dict(
    body_mass=840.0, roll_inertia=820.0, pitch_inertia=1100.0,
    wheel_front_mass=53.0, wheel_rear_mass=76.0,
    a=1.4, b=1.47, left=0.7, right=0.75,
    suspension_front_stiffness=10e3, suspension_rear_stiffness=13e3,
    tyre_stiffness=200e3, suspension_damping=5000.0, anti_roll_bar_stiffness=10e3,
)
#: default strut damping of the half and full cars (see the module docstring: Jazar's 5000
#: N·s/m over-damps the body; 1000 N·s/m is the low end of REFERENCE.md §6.4's 1–2.5 kN·s/m)
CAR_DAMPING = 1000.0
JAZAR_SOURCE = ("Jazar, Vehicle Dynamics: Theory and Application (Springer), full-car example, as transcribed in "
                "a public MATLAB script (REFERENCE.md §6.4 [S21], flagged: not checked against the book; "
                "c = 5000 N*s/m looks high); strut damping 1000 N*s/m instead, the low end of the passenger-car "
                "range cs 1-2.5 kN*s/m of REFERENCE.md §6.4")
ISSUE_SOURCE = ("the models issue's quarter-car example (250 kg, 40 kg, 16 kN/m, 1.0 kN*s/m, 160 kN/m); "
                "within the passenger-car range of REFERENCE.md §6.4 (MathWorks active-suspension example [S18])")
SEAT = dict(seat_mass=80.0, seat_stiffness=50e3, seat_damping=1000.0)
SEAT_SOURCE = ("seat + occupant as one mass tuned to about 4 Hz, the seated-human vertical resonance "
               "(Griffin, Handbook of Human Vibration, 1990, ch. 5); illustrative values (flagged)")


def strut(name: str, a: str, b: str, stiffness: float, damping: float | None):
    """A Kelvin–Voigt strut: a spring and a damper sharing one name (``docs/conventions.md``)."""
    springs = [{"name": name, "between": [a, b], "stiffness": float(stiffness)}]
    dampers = [{"name": name, "between": [a, b], "damping": float(damping)}] if damping is not None else []
    return springs, dampers


def _vehicle_spec(title, description, bodies=None, dofs=None, parts=(), bases=(), metadata=None):
    springs = [spring for s, _ in parts for spring in s]
    dampers = [damper for _, d in parts for damper in d]
    return model_spec(title, description, bodies=bodies, dofs=dofs, springs=springs, dampers=dampers,
                      bases={b: {} for b in bases}, metadata={"kind": "vehicle", **(metadata or {})})


# ------------------------------------------------------------------------------ quarter cars
@model("quarter-car-1dof", "Quarter car, body only: sprung mass on the suspension strut over the road",
       params={
           "body_mass": Param(250.0, "mass", "sprung mass per corner"),
           "suspension_stiffness": Param(16e3, "stiffness", "suspension spring"),
           "suspension_damping": Param(1e3, "damping", "suspension damper"),
       }, source=ISSUE_SOURCE, category="vehicle")
def quarter_car_1dof(body_mass, suspension_stiffness, suspension_damping):
    """Quarter car, 1 dof (tyre taken as rigid)::

           ┌──────────┐
           │   body   │  m_s            dof "body" (m, up)
           └──┬────┬──┘
          k_s ╱    ┃ c_s              strut "suspension" (body–road)
              ╲    ┃
        ══════╧════╧══════  road      base "road"

    Body bounce f = √(k_s/m_s)/2π = 1.28 Hz with the defaults (Rao, *Mechanical Vibrations*,
    §2.2).
    """
    return _vehicle_spec(
        "Quarter car, 1 DOF", "Sprung mass on a suspension strut (spring + damper) over the road; tyre rigid.",
        dofs={"body": {"mass": body_mass}},
        parts=[strut("suspension", "body", "road", suspension_stiffness, suspension_damping)],
        bases=["road"],
        metadata={"road_inputs": {"road": {"x": 0.0, "y": 0.0}}, "comfort_dofs": ["body"]},
    )


@model("quarter-car-2dof", "Quarter car: body and wheel masses, suspension strut and tyre spring",
       params={
           "body_mass": Param(250.0, "mass", "sprung mass per corner"),
           "wheel_mass": Param(40.0, "mass", "unsprung mass (wheel, hub, brake)"),
           "suspension_stiffness": Param(16e3, "stiffness", "suspension spring"),
           "suspension_damping": Param(1e3, "damping", "suspension damper"),
           "tyre_stiffness": Param(160e3, "stiffness", "tyre vertical stiffness"),
       }, source=ISSUE_SOURCE, category="vehicle")
def quarter_car_2dof(body_mass, wheel_mass, suspension_stiffness, suspension_damping, tyre_stiffness):
    """Quarter car, 2 dof (the models issue's example)::

           ┌──────────┐
           │   body   │  m_s = 250 kg       dof "body"
           └──┬────┬──┘
          k_s ╱    ┃ c_s                   strut "suspension" (body–wheel)
              ╲    ┃
           ┌──┴────┴──┐
           │  wheel   │  m_u = 40 kg        dof "wheel"
           └────┬─────┘
            k_t ╱                           spring "tyre" (wheel–road)
                ╲
        ════════╧═════════  road            base "road"

    Undamped frequencies from det(K − ω² M) = 0 (Rao, *Mechanical Vibrations*, 6th ed.,
    §5.3): with the defaults 1.213 Hz (body bounce) and 10.56 Hz (wheel hop).
    """
    s, d = strut("suspension", "body", "wheel", suspension_stiffness, suspension_damping)
    return _vehicle_spec(
        "Quarter car, 2 DOF", "Body (sprung) and wheel (unsprung) masses; suspension strut; tyre spring to the road.",
        dofs={"body": {"mass": body_mass}, "wheel": {"mass": wheel_mass}},
        parts=[(s, d), strut("tyre", "wheel", "road", tyre_stiffness, None)],
        bases=["road"],
        metadata={"road_inputs": {"road": {"x": 0.0, "y": 0.0}}, "comfort_dofs": ["body"]},
    )


# ------------------------------------------------------------------------------ half cars
_HALF = {
    "body_mass": Param(JAZAR["body_mass"] / 2, "mass", "half the sprung mass (one side of the car)"),
    "pitch_inertia": Param(JAZAR["pitch_inertia"] / 2, "inertia", "half the body pitch inertia about the CG"),
    "a": Param(JAZAR["a"], "length", "CG to front axle"),
    "b": Param(JAZAR["b"], "length", "CG to rear axle"),
    "suspension_front_stiffness": Param(JAZAR["suspension_front_stiffness"], "stiffness", "front suspension spring"),
    "suspension_rear_stiffness": Param(JAZAR["suspension_rear_stiffness"], "stiffness", "rear suspension spring"),
    "suspension_damping": Param(CAR_DAMPING, "damping", "damper at each axle (Jazar's 5000 N*s/m over-damps)"),
}
_WHEELS = {
    "wheel_front_mass": Param(JAZAR["wheel_front_mass"], "mass", "front unsprung mass"),
    "wheel_rear_mass": Param(JAZAR["wheel_rear_mass"], "mass", "rear unsprung mass"),
    "tyre_stiffness": Param(JAZAR["tyre_stiffness"], "stiffness", "tyre vertical stiffness"),
}
_SEAT = {
    "seat_x": Param(0.3, "length", "seat position forward of the CG"),
    "seat_mass": Param(SEAT["seat_mass"], "mass", "seat cushion + occupant"),
    "seat_stiffness": Param(SEAT["seat_stiffness"], "stiffness", "seat cushion stiffness"),
    "seat_damping": Param(SEAT["seat_damping"], "damping", "seat cushion damping"),
}


def _half_metadata(a, b, comfort):
    return {
        "road_inputs": {"road_front": {"x": a, "y": 0.0}, "road_rear": {"x": -b, "y": 0.0}},
        "wheelbase_m": a + b,
        "comfort_dofs": comfort,
    }


def series(k1: float, k2: float) -> float:
    """Springs in series: 1/k = 1/k1 + 1/k2 (Rao, *Mechanical Vibrations*, §1.7.3)."""
    return k1 * k2 / (k1 + k2)


@model("half-car-2dof", "Half car, bounce and pitch of the body on two ride springs (no axle masses)",
       params={**_HALF, "tyre_stiffness": _WHEELS["tyre_stiffness"]}, source=JAZAR_SOURCE, category="vehicle")
def half_car_2dof(body_mass, pitch_inertia, a, b, suspension_front_stiffness, suspension_rear_stiffness,
                  suspension_damping, tyre_stiffness):
    """Half car, 2 dof (bounce z, pitch θ); each strut carries the *ride rate*, the suspension
    and tyre springs in series (Gillespie, *Fundamentals of Vehicle Dynamics*, §5)::

                 body.rear (x=−b)      CG       body.front (x=+a)
           ┌─────────●──────────────────┼────────────●─────────┐   dofs body.heave, body.pitch
           └─────────┬──────────────────┴────────────┬─────────┘
             k_r, c_r ╱┃                    k_f, c_f ╱┃        struts suspension_rear/front
                      ╲┃                             ╲┃
           ═══════════╧╧════════ road_rear ══════════╧╧════ road_front

    Bounce/pitch frequencies: roots of the 2×2 characteristic equation
    m J ω⁴ − (m k_θθ + J k_zz) ω² + (k_zz k_θθ − k_zθ²) = 0 with k_zz = k_f + k_r,
    k_zθ = a k_f − b k_r, k_θθ = a² k_f + b² k_r (Rao, *Mechanical Vibrations*, §5.6,
    "Coordinate coupling").
    """
    kf = series(suspension_front_stiffness, tyre_stiffness)
    kr = series(suspension_rear_stiffness, tyre_stiffness)
    return _vehicle_spec(
        "Half car, 2 DOF (bounce/pitch)",
        "Body in bounce and pitch on front and rear ride springs (suspension and tyre in series) with dampers.",
        bodies={"body": {"mass": body_mass, "pitch_inertia": pitch_inertia,
                         "points": {"front": {"x": a, "y": 0.0}, "rear": {"x": -b, "y": 0.0}}}},
        parts=[strut("suspension_front", "body.front", "road_front", kf, suspension_damping),
               strut("suspension_rear", "body.rear", "road_rear", kr, suspension_damping)],
        bases=["road_front", "road_rear"],
        metadata=_half_metadata(a, b, ["body.heave"]),
    )


def _half_car_4(body_mass, pitch_inertia, a, b, kf, kr, c, mf, mr, kt, extra_points=None):
    points = {"front": {"x": a, "y": 0.0}, "rear": {"x": -b, "y": 0.0}}
    points.update(extra_points or {})
    bodies = {"body": {"mass": body_mass, "pitch_inertia": pitch_inertia, "points": points}}
    dofs = {"wheel_front": {"mass": mf}, "wheel_rear": {"mass": mr}}
    parts = [strut("suspension_front", "body.front", "wheel_front", kf, c),
             strut("suspension_rear", "body.rear", "wheel_rear", kr, c),
             strut("tyre_front", "wheel_front", "road_front", kt, None),
             strut("tyre_rear", "wheel_rear", "road_rear", kt, None)]
    return bodies, dofs, parts


@model("half-car-4dof", "Half car: body bounce and pitch, front and rear wheel hop",
       params={**_HALF, **_WHEELS}, source=JAZAR_SOURCE, category="vehicle")
def half_car_4dof(body_mass, pitch_inertia, a, b, suspension_front_stiffness, suspension_rear_stiffness,
                  suspension_damping, wheel_front_mass, wheel_rear_mass, tyre_stiffness):
    """Half car, 4 dof (pitch-plane half of the Jazar full car, REFERENCE.md §6.4 ⚑ derived)::

                 body.rear (x=−b)      CG       body.front (x=+a)
           ┌─────────●──────────────────┼────────────●─────────┐   body.heave, body.pitch
           └─────────┬──────────────────┴────────────┬─────────┘
                 k_r ╱┃ c_r                      k_f ╱┃ c_f      suspension_rear / _front
                     ╲┃                              ╲┃
                  [wheel_rear]                   [wheel_front]    m_r, m_f
                      ╱ k_tr                          ╱ k_tf      tyre_rear / tyre_front
           ═══════════╧═════════ road_rear ═══════════╧════ road_front
    """
    bodies, dofs, parts = _half_car_4(body_mass, pitch_inertia, a, b, suspension_front_stiffness,
                                      suspension_rear_stiffness, suspension_damping, wheel_front_mass,
                                      wheel_rear_mass, tyre_stiffness)
    return _vehicle_spec(
        "Half car, 4 DOF", "Body bounce and pitch, front and rear axle (wheel) masses, struts and tyres.",
        bodies=bodies, dofs=dofs, parts=parts, bases=["road_front", "road_rear"],
        metadata=_half_metadata(a, b, ["body.heave"]),
    )


@model("half-car-5dof", "Half car with a driver seat: body bounce/pitch, two wheels, seat",
       params={**_HALF, **_WHEELS, **_SEAT}, source=JAZAR_SOURCE + "; seat: " + SEAT_SOURCE, category="vehicle")
def half_car_5dof(body_mass, pitch_inertia, a, b, suspension_front_stiffness, suspension_rear_stiffness,
                  suspension_damping, wheel_front_mass, wheel_rear_mass, tyre_stiffness,
                  seat_x, seat_mass, seat_stiffness, seat_damping):
    """Half car, 5 dof: the 4-dof half car plus a seat (seat + occupant mass) on the body
    point ``body.seat`` at x = seat_x through the strut ``seat``::

                           [seat]  m_seat           dof "seat"
                         k ╱┃ c                    strut "seat" (body.seat–seat)
           ┌────────●──────●┼──────────●─────┐     body.heave, body.pitch
           └────────┬───────┴──────────┬─────┘
              (as half-car-4dof: wheels, tyres, road_front, road_rear)
    """
    bodies, dofs, parts = _half_car_4(body_mass, pitch_inertia, a, b, suspension_front_stiffness,
                                      suspension_rear_stiffness, suspension_damping, wheel_front_mass,
                                      wheel_rear_mass, tyre_stiffness, {"seat": {"x": seat_x, "y": 0.0}})
    dofs["seat"] = {"mass": seat_mass}
    parts.append(strut("seat", "body.seat", "seat", seat_stiffness, seat_damping))
    return _vehicle_spec(
        "Half car, 5 DOF (with seat)", "4-dof half car with a seat + occupant mass on the seat cushion.",
        bodies=bodies, dofs=dofs, parts=parts, bases=["road_front", "road_rear"],
        metadata=_half_metadata(a, b, ["seat"]),
    )


@model("vehicle-6dof", "Half car with two seated passengers (front and rear seats)",
       params={**_HALF, **_WHEELS,
               "seat_front_x": Param(0.3, "length", "front seat position forward of the CG"),
               "seat_rear_x": Param(-0.6, "length", "rear seat position (negative: behind the CG)"),
               "seat_mass": _SEAT["seat_mass"], "seat_stiffness": _SEAT["seat_stiffness"],
               "seat_damping": _SEAT["seat_damping"]},
       source=JAZAR_SOURCE + "; seats: " + SEAT_SOURCE, category="vehicle")
def vehicle_6dof(body_mass, pitch_inertia, a, b, suspension_front_stiffness, suspension_rear_stiffness,
                 suspension_damping, wheel_front_mass, wheel_rear_mass, tyre_stiffness,
                 seat_front_x, seat_rear_x, seat_mass, seat_stiffness, seat_damping):
    """Vehicle with two seated passengers, 6 dof: body bounce/pitch, front and rear wheels, and a
    front and a rear seat (seat + occupant masses) on body points ``body.seat_front`` and
    ``body.seat_rear`` through struts ``seat_front`` and ``seat_rear``::

                 [seat_rear]              [seat_front]
                    ╱┃                        ╱┃
           ┌───────●┼──────────┼─────────────●┼───────┐   body.heave, body.pitch
           └──┬─────┴──────────┴──────────────┴────┬──┘
             (wheel_rear, tyre_rear)       (wheel_front, tyre_front)
           ═══╧═══════ road_rear ══════════════════╧═══ road_front
    """
    bodies, dofs, parts = _half_car_4(body_mass, pitch_inertia, a, b, suspension_front_stiffness,
                                      suspension_rear_stiffness, suspension_damping, wheel_front_mass,
                                      wheel_rear_mass, tyre_stiffness,
                                      {"seat_front": {"x": seat_front_x, "y": 0.0},
                                       "seat_rear": {"x": seat_rear_x, "y": 0.0}})
    dofs["seat_front"] = {"mass": seat_mass}
    dofs["seat_rear"] = {"mass": seat_mass}
    parts.append(strut("seat_front", "body.seat_front", "seat_front", seat_stiffness, seat_damping))
    parts.append(strut("seat_rear", "body.seat_rear", "seat_rear", seat_stiffness, seat_damping))
    return _vehicle_spec(
        "Vehicle with two seated passengers, 6 DOF",
        "Half car (bounce, pitch, two wheels) with a front and a rear seated passenger.",
        bodies=bodies, dofs=dofs, parts=parts, bases=["road_front", "road_rear"],
        metadata=_half_metadata(a, b, ["seat_front", "seat_rear"]),
    )


# ------------------------------------------------------------------------------ full cars
CORNERS = ("front_left", "front_right", "rear_left", "rear_right")

_FULL = {
    "body_mass": Param(JAZAR["body_mass"], "mass", "sprung mass"),
    "pitch_inertia": Param(JAZAR["pitch_inertia"], "inertia", "body pitch inertia about the CG"),
    "roll_inertia": Param(JAZAR["roll_inertia"], "inertia", "body roll inertia about the CG"),
    "a": Param(JAZAR["a"], "length", "CG to front axle"),
    "b": Param(JAZAR["b"], "length", "CG to rear axle"),
    "left": Param(JAZAR["left"], "length", "CG to the left wheels"),
    "right": Param(JAZAR["right"], "length", "CG to the right wheels"),
    "wheel_front_mass": Param(JAZAR["wheel_front_mass"], "mass", "front unsprung mass (each)"),
    "wheel_rear_mass": Param(JAZAR["wheel_rear_mass"], "mass", "rear unsprung mass (each)"),
    "suspension_front_stiffness": Param(JAZAR["suspension_front_stiffness"], "stiffness", "front springs"),
    "suspension_rear_stiffness": Param(JAZAR["suspension_rear_stiffness"], "stiffness", "rear springs"),
    "suspension_damping": Param(CAR_DAMPING, "damping", "damper at each corner (Jazar's 5000 N*s/m over-damps)"),
    "tyre_stiffness": Param(JAZAR["tyre_stiffness"], "stiffness", "tyre vertical stiffness"),
    "anti_roll_bar_stiffness": Param(JAZAR["anti_roll_bar_stiffness"], "torsional_stiffness",
                                     "front anti-roll bar (0: none)"),
}


def _corner_xy(a, b, left, right):
    return {"front_left": (a, left), "front_right": (a, -right), "rear_left": (-b, left), "rear_right": (-b, -right)}


def _full_car(body_mass, pitch_inertia, roll_inertia, a, b, left, right, wheel_front_mass, wheel_rear_mass,
              suspension_front_stiffness, suspension_rear_stiffness, suspension_damping, tyre_stiffness,
              anti_roll_bar_stiffness, extra_points=None):
    xy = _corner_xy(a, b, left, right)
    points = {c: {"x": x, "y": y} for c, (x, y) in xy.items()}
    points.update(extra_points or {})
    bodies = {"body": {"mass": body_mass, "pitch_inertia": pitch_inertia, "roll_inertia": roll_inertia,
                       "points": points}}
    dofs = {f"wheel_{c}": {"mass": wheel_front_mass if c.startswith("front") else wheel_rear_mass} for c in CORNERS}
    parts = []
    for c in CORNERS:
        k = suspension_front_stiffness if c.startswith("front") else suspension_rear_stiffness
        parts.append(strut(f"suspension_{c}", f"body.{c}", f"wheel_{c}", k, suspension_damping))
    for c in CORNERS:
        parts.append(strut(f"tyre_{c}", f"wheel_{c}", f"road_{c}", tyre_stiffness, None))
    if anti_roll_bar_stiffness:
        # Bar twist = body roll − axle roll, axle roll = (z_left − z_right)/track (y + to the
        # left): δ = φ − (z_fl − z_fr)/w, torque k_R δ (Jazar's full-car model, [S21]).
        w = left + right
        parts.append(([{"name": "anti_roll_bar", "torsional": True, "stiffness": float(anti_roll_bar_stiffness),
                        "coefficients": {"body.roll": 1.0, "wheel_front_left": -1.0 / w,
                                         "wheel_front_right": 1.0 / w}}], []))
    md = {
        "road_inputs": {f"road_{c}": {"x": x, "y": y} for c, (x, y) in xy.items()},
        "wheelbase_m": a + b,
        "track_m": left + right,
    }
    return bodies, dofs, parts, md


@model("full-car-7dof", "Full car: body heave, pitch and roll, four wheel hops (optional anti-roll bar)",
       params=dict(_FULL), source=JAZAR_SOURCE, category="vehicle")
def full_car_7dof(body_mass, pitch_inertia, roll_inertia, a, b, left, right, wheel_front_mass, wheel_rear_mass,
                  suspension_front_stiffness, suspension_rear_stiffness, suspension_damping, tyre_stiffness,
                  anti_roll_bar_stiffness):
    """Full car, 7 dof (Jazar's example, REFERENCE.md §6.4 ⚑), seen from above::

                  front_left (x=+a, y=+left)        front_right (x=+a, y=−right)
                        ●───────────────────────────────●
                        │             ↑ x               │
                        │        y ←  CG  (heave, pitch, roll)
                        │                               │
                        ●───────────────────────────────●
                  rear_left (x=−b)                  rear_right

    Each corner: strut ``suspension_<corner>`` (body.<corner>–wheel_<corner>), wheel mass
    ``wheel_<corner>``, tyre ``tyre_<corner>`` to base ``road_<corner>``.  The front
    anti-roll bar ``anti_roll_bar`` (torsional, N·m/rad) resists body roll relative to the
    front axle: δ = φ − (z_fl − z_fr)/track.
    """
    bodies, dofs, parts, md = _full_car(body_mass, pitch_inertia, roll_inertia, a, b, left, right,
                                        wheel_front_mass, wheel_rear_mass, suspension_front_stiffness,
                                        suspension_rear_stiffness, suspension_damping, tyre_stiffness,
                                        anti_roll_bar_stiffness)
    md["comfort_dofs"] = ["body.heave"]
    return _vehicle_spec(
        "Full car, 7 DOF", "Body heave, pitch and roll; four wheel masses, struts and tyres; front anti-roll bar.",
        bodies=bodies, dofs=dofs, parts=parts, bases=[f"road_{c}" for c in CORNERS], metadata=md,
    )


@model("full-car-10dof", "Full car with three seated occupants (driver, passenger, rear) on seat cushions",
       params={**_FULL,
               "driver_x": Param(0.3, "length", "front seats forward of the CG"),
               "driver_y": Param(0.35, "length", "driver seat to the left of the CG"),
               "passenger_y": Param(-0.35, "length", "front passenger seat (negative: right)"),
               "rear_x": Param(-0.6, "length", "rear seat position"),
               "seat_mass": _SEAT["seat_mass"], "seat_stiffness": _SEAT["seat_stiffness"],
               "seat_damping": _SEAT["seat_damping"]},
       source=JAZAR_SOURCE + "; seats: " + SEAT_SOURCE, category="vehicle")
def full_car_10dof(body_mass, pitch_inertia, roll_inertia, a, b, left, right, wheel_front_mass, wheel_rear_mass,
                   suspension_front_stiffness, suspension_rear_stiffness, suspension_damping, tyre_stiffness,
                   anti_roll_bar_stiffness, driver_x, driver_y, passenger_y, rear_x, seat_mass, seat_stiffness,
                   seat_damping):
    """Full car, 10 dof: the 7-dof full car plus three seats with occupants (driver, front
    passenger, rear passenger) on body points ``body.seat_driver``, ``body.seat_passenger``,
    ``body.seat_rear`` through struts ``seat_driver``, ``seat_passenger``, ``seat_rear``::

                 front_left ●──────────────────────● front_right
                            │ [driver]  [passenger]│
                            │          CG          │
                            │       [rear]         │
                  rear_left ●──────────────────────● rear_right
    """
    seats = {"driver": (driver_x, driver_y), "passenger": (driver_x, passenger_y), "rear": (rear_x, 0.0)}
    bodies, dofs, parts, md = _full_car(body_mass, pitch_inertia, roll_inertia, a, b, left, right,
                                        wheel_front_mass, wheel_rear_mass, suspension_front_stiffness,
                                        suspension_rear_stiffness, suspension_damping, tyre_stiffness,
                                        anti_roll_bar_stiffness,
                                        {f"seat_{s}": {"x": x, "y": y} for s, (x, y) in seats.items()})
    for s in seats:
        dofs[f"seat_{s}"] = {"mass": seat_mass}
        parts.append(strut(f"seat_{s}", f"body.seat_{s}", f"seat_{s}", seat_stiffness, seat_damping))
    md["comfort_dofs"] = [f"seat_{s}" for s in seats]
    return _vehicle_spec(
        "Full car, 10 DOF (with seated occupants)",
        "7-dof full car with driver, front-passenger and rear-passenger seat + occupant masses.",
        bodies=bodies, dofs=dofs, parts=parts, bases=[f"road_{c}" for c in CORNERS], metadata=md,
    )


def bounce_pitch_frequencies(m, J, a, b, kf, kr):
    """Undamped bounce and pitch frequencies (rad/s) of the 2-dof half car from the 2×2
    characteristic equation (Rao, *Mechanical Vibrations*, 6th ed., §5.6, Example 5.5 form)."""
    kzz, kzt, ktt = kf + kr, a * kf - b * kr, a * a * kf + b * b * kr
    A, B, C = m * J, -(m * ktt + J * kzz), kzz * ktt - kzt * kzt
    disc = math.sqrt(B * B - 4 * A * C)
    return math.sqrt((-B - disc) / (2 * A)), math.sqrt((-B + disc) / (2 * A))
