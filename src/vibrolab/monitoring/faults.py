"""Fault (forcing) frequencies of a machine: shaft orders, gears, belts, blades, motor, bearings.

Formulas (frequencies in Hz, shaft rotation frequency f_r in rev/s):

* Rolling-element bearing, outer ring stationary, no slip — Randall & Antoni, "Rolling element
  bearing diagnostics — a tutorial", MSSP 25 (2011) 485–520, eqs. (1)–(4); REFERENCE §1.1.
  With r = (d/D)·cos φ:
  FTF = f_r/2·(1 − r);  BPFO = n·f_r/2·(1 − r);  BPFI = n·f_r/2·(1 + r);
  BSF = D/(2d)·f_r·(1 − r²).  A spall on a rolling element strikes both races once per spin
  revolution, so its impacts recur at 2·BSF (the CWRU "rolling element" multiple).
* Gear mesh frequency GMF = z·f_shaft, sidebands GMF ± k·f_shaft of each gear of the pair;
  hunting-tooth frequency f_HT = GMF·N_a/(z1·z2) with N_a = gcd(z1, z2) the number of assembly
  phases (REFERENCE §2 [S9]; J.I. Taylor, *The Gear Analysis Handbook*, 2000, ch. 3).
* Belt pass frequency f_b = π·D_pulley·f_pulley/L_belt (REFERENCE §2 [S9]).
* Blade pass frequency = blades·f_shaft (REFERENCE §2 [S9]).
* Induction motor: line harmonics k·f_line, 2·f_line (magnetic pull), synchronous speed
  n_s = 2·f_line/poles, slip frequency f_s = n_s − f_r, pole-pass frequency f_p = poles·f_s
  (REFERENCE §2 [S9]).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .machine import Bearing, Machine, check_speed

__all__ = [
    "BearingFrequencies",
    "FaultLine",
    "FaultFrequencies",
    "bearing_frequencies",
    "gear_mesh_frequency",
    "hunting_tooth_frequency",
    "belt_pass_frequency",
    "fault_frequencies",
]


@dataclass(frozen=True)
class BearingFrequencies:
    """Kinematic bearing defect frequencies (Hz) at shaft speed ``shaft_hz``."""

    shaft_hz: float
    ftf_hz: float
    bpfo_hz: float
    bpfi_hz: float
    bsf_hz: float

    @property
    def two_bsf_hz(self) -> float:
        return 2.0 * self.bsf_hz

    def orders(self) -> dict[str, float]:
        """Multiples of shaft speed (dimensionless)."""
        f = self.shaft_hz
        return {
            "ftf_order": self.ftf_hz / f,
            "bpfo_order": self.bpfo_hz / f,
            "bpfi_order": self.bpfi_hz / f,
            "bsf_order": self.bsf_hz / f,
            "two_bsf_order": self.two_bsf_hz / f,
        }

    def to_dict(self) -> dict:
        return {
            "shaft_hz": self.shaft_hz,
            "bpfo_hz": self.bpfo_hz,
            "bpfi_hz": self.bpfi_hz,
            "bsf_hz": self.bsf_hz,
            "two_bsf_hz": self.two_bsf_hz,
            "ftf_hz": self.ftf_hz,
            **self.orders(),
        }

    def _rows(self):
        return (("FTF", self.ftf_hz), ("BSF", self.bsf_hz), ("2xBSF", self.two_bsf_hz), ("BPFO", self.bpfo_hz),
                ("BPFI", self.bpfi_hz))

    def summary(self) -> str:
        """Shaft speed and each defect frequency in Hz and as an order of the shaft speed."""
        from .._text import fmt, text_table

        rows = [(name, fmt(f, "Hz"), fmt(f / self.shaft_hz)) for name, f in self._rows()]
        return (f"bearing defect frequencies at shaft speed {fmt(self.shaft_hz, 'Hz')} ({fmt(self.shaft_hz * 60.0, 'rpm')})\n"
                + text_table(rows, headers=["line", "frequency", "order"]))

    def plot(self, ax=None, **style):
        """The defect frequencies as lines on a frequency axis (``spectrum=`` draws one behind;
        :func:`vibrolab.plotting.monitoring.plot_bearing_frequencies`); returns the Figure."""
        from ..plotting.monitoring import plot_bearing_frequencies

        return plot_bearing_frequencies(self, ax=ax, **style)

    def to_dataframe(self):
        """One row per line (index ``line``: FTF, BSF, 2xBSF, BPFO, BPFI): ``frequency_hz``, ``order``."""
        import pandas as pd

        rows = self._rows()
        return pd.DataFrame({"frequency_hz": [f for _, f in rows], "order": [f / self.shaft_hz for _, f in rows]},
                            index=pd.Index([n for n, _ in rows], name="line"))


def bearing_frequencies(bearing: Bearing, shaft_hz: float) -> BearingFrequencies:
    """Defect frequencies BPFO, BPFI, BSF and FTF of a rolling-element bearing.

    Parameters
    ----------
    bearing : Bearing
        The geometry: ``n_elements`` n, ``element_diameter`` d (m), ``pitch_diameter`` D (m),
        ``contact_angle`` φ (rad); from a machine file or
        ``vibrolab.monitoring.machine.lookup_bearing("6205")``.
    shaft_hz : float
        f, the inner-ring speed, Hz (outer ring stationary).

    Returns
    -------
    BearingFrequencies
        ``bpfo_hz``, ``bpfi_hz``, ``bsf_hz``, ``ftf_hz`` (Hz) and ``shaft_hz``.

    Raises
    ------
    ParameterError
        A speed that is not positive and finite.

    Notes
    -----
    With r = (d/D) cos φ: BPFO = (n/2) f (1 − r), BPFI = (n/2) f (1 + r),
    BSF = (D/(2d)) f (1 − r²), FTF = (f/2)(1 − r) (Randall & Antoni, "Rolling element bearing
    diagnostics — a tutorial", *Mech. Syst. Signal Process.* 25 (2011), eqs. 1–4;
    REFERENCE §1.1); no slip.

    Examples
    --------
    The CWRU drive-end 6205 bearing (n = 9, d = 7.94 mm, D = 39.04 mm) at 1797 rpm:
    BPFO = 3.5848 × shaft speed (REFERENCE §1.2).

    >>> import vibrolab as vl
    >>> from vibrolab.monitoring.machine import lookup_bearing
    >>> b = vl.bearing_frequencies(lookup_bearing("6205"), 1797 / 60)
    >>> round(b.bpfo_hz, 2), round(b.bpfo_hz / b.shaft_hz, 4)
    (107.36, 3.5848)
    >>> round(b.bpfi_hz, 2), round(b.bsf_hz, 2), round(b.ftf_hz, 3)
    (162.19, 70.58, 11.929)
    """
    f = check_speed(shaft_hz, f"bearing '{bearing.name}': shaft speed")
    r = bearing.diameter_ratio
    n = bearing.n_elements
    ftf = 0.5 * f * (1.0 - r)
    return BearingFrequencies(
        shaft_hz=f,
        ftf_hz=ftf,
        bpfo_hz=0.5 * n * f * (1.0 - r),
        bpfi_hz=0.5 * n * f * (1.0 + r),
        bsf_hz=bearing.pitch_diameter / (2.0 * bearing.element_diameter) * f * (1.0 - r * r),
    )


def gear_mesh_frequency(teeth: int, shaft_hz: float) -> float:
    """GMF = z·f_shaft (REFERENCE §2)."""
    return teeth * check_speed(shaft_hz, "gear shaft speed")


def hunting_tooth_frequency(teeth_1: int, teeth_2: int, gear_mesh_hz: float) -> float:
    """f_HT = GMF·gcd(z1, z2)/(z1·z2) — how often the same tooth pair meets (REFERENCE §2)."""
    return gear_mesh_hz * math.gcd(teeth_1, teeth_2) / (teeth_1 * teeth_2)


def belt_pass_frequency(pulley_diameter: float, pulley_hz: float, belt_length: float) -> float:
    """f_b = π·D·f/L (REFERENCE §2 [S9]); SI lengths."""
    return math.pi * pulley_diameter * pulley_hz / belt_length


@dataclass(frozen=True)
class FaultLine:
    """One named forcing frequency: ``kind`` is the family used by the diagnosis rules."""

    name: str
    component: str
    kind: str
    frequency_hz: float
    formula: str = ""

    def to_dict(self) -> dict:
        return {"name": self.name, "component": self.component, "kind": self.kind, "frequency_hz": self.frequency_hz, "formula": self.formula}


@dataclass(frozen=True)
class FaultFrequencies:
    """All forcing frequencies of a machine at its current speeds."""

    machine: str
    lines: tuple[FaultLine, ...]
    bearings: dict
    gears: dict
    shafts: dict

    def to_dict(self) -> dict:
        return {
            "machine": self.machine,
            "shafts": self.shafts,
            "bearings": self.bearings,
            "gears": self.gears,
            "lines": [ln.to_dict() for ln in self.lines],
        }

    def summary(self) -> str:
        """Shaft speeds, the bearings' defect frequencies (Hz) and every line with its formula."""
        from .._text import fmt, text_table

        out = [f"Fault frequencies of {self.machine}"]
        out += [f"shaft {name}: {fmt(s['speed_hz'], 'Hz')} ({fmt(s['speed_rpm'], 'rpm')})" for name, s in self.shafts.items()]
        if self.bearings:
            out += ["", text_table(
                [[n, b.get("designation") or "–", fmt(b["bpfo_hz"]), fmt(b["bpfi_hz"]), fmt(b["bsf_hz"]), fmt(b["two_bsf_hz"]),
                  fmt(b["ftf_hz"])] for n, b in self.bearings.items()],
                headers=["bearing", "designation", "BPFO Hz", "BPFI Hz", "BSF Hz", "2xBSF Hz", "FTF Hz"])]
        out += ["", text_table([[ln.name, fmt(ln.frequency_hz), ln.formula] for ln in self.lines], headers=["line", "Hz", "formula"])]
        return "\n".join(out)

    def plot(self, ax=None, **style):
        """Every line on a frequency axis, coloured by family (``spectrum=``, ``kinds=``;
        :func:`vibrolab.plotting.monitoring.plot_fault_frequencies`); returns the Figure."""
        from ..plotting.monitoring import plot_fault_frequencies

        return plot_fault_frequencies(self, ax=ax, **style)

    def to_dataframe(self):
        """One row per line, lowest frequency first: ``name``, ``component``, ``kind``,
        ``frequency_hz``, ``formula``."""
        import pandas as pd

        return pd.DataFrame([ln.to_dict() for ln in self.lines], columns=["name", "component", "kind", "frequency_hz", "formula"])


def fault_frequencies(machine: Machine, *, shaft_orders: int = 3, sidebands: int = 2) -> FaultFrequencies:
    """Every forcing frequency of a machine: shaft orders, gear mesh and sidebands, bearing, belt,
    fan and motor lines.

    Parameters
    ----------
    machine : Machine
        From :func:`load_machine`; shafts without a known speed are left out.
    shaft_orders : int, optional
        Shaft harmonics to list (default 3).
    sidebands : int, optional
        Gear-mesh sidebands on each side (default 2).

    Returns
    -------
    FaultFrequencies
        ``lines`` (sorted by frequency, each with its formula), ``shafts``, ``gears``,
        ``bearings``; ``summary()``, ``to_dict()``.

    Raises
    ------
    ParameterError
        A shaft speed that is not positive and finite.

    Notes
    -----
    Gear mesh GMF = z·f_shaft, hunting tooth GMF·gcd(z1, z2)/(z1·z2), sidebands GMF ± k·f
    (Randall, *Vibration-based Condition Monitoring*, 2011, ch. 2; REFERENCE §2); bearings
    as :func:`bearing_frequencies`.

    Examples
    --------
    A 35/70-tooth gear pair with the input at 1500 rpm: GMF = 35 × 25 Hz = 875 Hz, output
    12.5 Hz.

    >>> import vibrolab as vl
    >>> machine = vl.load_machine("examples/gearbox.toml")    # a 35/70 gear pair, input at 1500 rpm
    >>> ff = vl.fault_frequencies(machine)
    >>> ff.shafts["output"]["speed_hz"], ff.gears["pinion"]["gear_mesh_hz"], ff.gears["pinion"]["hunting_tooth_hz"]
    (12.5, 875.0, 12.5)
    """
    lines: list[FaultLine] = []
    shafts = {}
    for s in machine.shafts:
        if s.speed_hz is None:
            continue
        check_speed(s.speed_hz, f"{machine.source}: shaft '{s.name}'")
        shafts[s.name] = {"speed_hz": s.speed_hz, "speed_rpm": s.speed_hz * 60.0}
        for k in range(1, shaft_orders + 1):
            lines.append(FaultLine(f"{s.name} {k}x", s.name, "shaft", k * s.speed_hz, f"{k}·f_shaft"))
    bearings = {}
    for b in machine.bearings:
        f = machine.shaft_speed_hz(b.shaft)
        bf = bearing_frequencies(b, f)
        bearings[b.name] = {"designation": b.designation, **bf.to_dict()}
        lines += [
            FaultLine(f"{b.name} FTF", b.name, "bearing_cage", bf.ftf_hz, "f/2·(1−r)"),
            FaultLine(f"{b.name} BSF", b.name, "bearing_rolling_element", bf.bsf_hz, "D/(2d)·f·(1−r²)"),
            FaultLine(f"{b.name} 2xBSF", b.name, "bearing_rolling_element", bf.two_bsf_hz, "2·BSF"),
            FaultLine(f"{b.name} BPFO", b.name, "bearing_outer_race", bf.bpfo_hz, "n·f/2·(1−r)"),
            FaultLine(f"{b.name} BPFI", b.name, "bearing_inner_race", bf.bpfi_hz, "n·f/2·(1+r)"),
        ]
    gears, gear_lines = _gear_lines(machine, sidebands)
    lines += gear_lines + _drive_lines(machine)
    lines.sort(key=lambda ln: ln.frequency_hz)
    return FaultFrequencies(machine.name, tuple(lines), bearings, gears, shafts)


def _gear_lines(machine: Machine, sidebands: int):
    """The gear table and lines of :func:`fault_frequencies`: GMF, 2×GMF, hunting tooth, sidebands."""
    lines: list[FaultLine] = []
    gears = {}
    by_name = {g.name: g for g in machine.gears}
    for g in machine.gears:
        f = machine.shaft_speed_hz(g.shaft)
        gmf = gear_mesh_frequency(g.teeth, f)
        entry = {"teeth": g.teeth, "shaft": g.shaft, "shaft_hz": f, "gear_mesh_hz": gmf}
        mate = by_name.get(g.meshes_with) if g.meshes_with else next((h for h in machine.gears if h.meshes_with == g.name), None)
        if mate is not None:
            entry["mates_with"] = mate.name
            entry["hunting_tooth_hz"] = hunting_tooth_frequency(g.teeth, mate.teeth, gmf)
        entry["sidebands_hz"] = [gmf + k * f for k in range(-sidebands, sidebands + 1) if k]
        gears[g.name] = entry
        # one GMF line per mesh (the pair shares it): emit it on the gear that names its mate,
        # or on a gear without a mate
        if g.meshes_with is not None or mate is None:
            lines.append(FaultLine(f"{g.name} GMF", g.name, "gear", gmf, f"z·f_shaft = {g.teeth}·f"))
            lines.append(FaultLine(f"{g.name} 2xGMF", g.name, "gear", 2 * gmf, "2·GMF"))
            if mate is not None:
                lines.append(FaultLine(f"{g.name}/{mate.name} hunting tooth", g.name, "gear", entry["hunting_tooth_hz"], "GMF·gcd(z1,z2)/(z1·z2)"))
        for k in range(1, sidebands + 1):
            lines.append(FaultLine(f"{g.name} GMF-{k}x", g.name, "gear_sideband", gmf - k * f, f"GMF − {k}·f_shaft({g.shaft})"))
            lines.append(FaultLine(f"{g.name} GMF+{k}x", g.name, "gear_sideband", gmf + k * f, f"GMF + {k}·f_shaft({g.shaft})"))
    return gears, lines


def _drive_lines(machine: Machine) -> list[FaultLine]:
    """The belt, fan and motor lines of :func:`fault_frequencies`."""
    lines: list[FaultLine] = []
    for b in machine.belts:
        f = machine.shaft_speed_hz(b.driver_shaft)
        fb = belt_pass_frequency(b.driver_diameter, f, b.length)
        lines.append(FaultLine(f"{b.name} belt pass", b.name, "belt", fb, "π·D·f/L"))
        lines.append(FaultLine(f"{b.name} 2x belt pass", b.name, "belt", 2 * fb, "2·π·D·f/L"))
    for fan in machine.fans:
        f = machine.shaft_speed_hz(fan.shaft)
        lines.append(FaultLine(f"{fan.name} blade pass", fan.name, "blade", fan.blades * f, f"blades·f = {fan.blades}·f"))
    for m in machine.motors:
        for k in (1, 2, 3):
            lines.append(FaultLine(f"{m.name} {k}x line", m.name, "electrical", k * m.line_frequency_hz, f"{k}·f_line"))
        if m.shaft is not None and machine.shaft(m.shaft).speed_hz is not None:
            fr = machine.shaft(m.shaft).speed_hz
            slip = m.synchronous_speed_hz - fr
            if slip > 0:
                lines.append(FaultLine(f"{m.name} pole pass", m.name, "electrical", m.poles * slip, "poles·(2·f_line/poles − f_r)"))
    return lines
