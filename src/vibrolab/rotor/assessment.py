"""One rotor, every design check: Campbell diagram and critical speeds, unbalance response with
the amplification factors, API 684 separation margins, API 617 Level I screen and the whirl
modes at the operating speed — what ``vibrolab report ROTOR`` lays out.

Nothing new is computed here: each part is the library's own analysis
(:func:`~vibrolab.rotor.campbell.campbell`, :func:`~vibrolab.rotor.unbalance.unbalance_response`,
:func:`~vibrolab.rotor.unbalance.separation_margins`,
:func:`~vibrolab.rotor.stability.stability_screen`, :func:`~vibrolab.rotor.modes.rotor_modes`),
run with the defaults chosen below and kept together.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import ModelError
from .campbell import CampbellDiagram, campbell, synchronous_critical_speeds
from .model import Rotor, check_speed_range
from .modes import RotorModes, rotor_modes
from .stability import StabilityScreen, stability_screen
from .unbalance import UnbalanceResponse, separation_margins, unbalance_response

TWO_PI = 2 * math.pi
RPM = 60 / TWO_PI
#: the unbalance of the response check, kg·m (100 g·mm); AF and margins do not depend on it
#: (the response is linear in the unbalance)
CHECK_UNBALANCE = 1e-4


def default_unbalance_node(rotor: Rotor) -> int:
    """The heaviest disk's node (the mid-span node when there is no disk)."""
    return max(rotor.disks, key=lambda d: d.mass).node if rotor.disks else rotor.n_nodes // 2


def default_speed_range(rotor: Rotor, operating=None) -> tuple[float, float]:
    """(0, top) rad/s for the diagrams: 1.5 × the maximum continuous speed when the operating
    range is known; otherwise 1.25 × the second forward synchronous critical when it lies within
    4 × the first, else 2.5 × the first (a display choice: the lowest criticals in view)."""
    if operating is not None:
        return 0.0, 1.5 * float(operating[1])
    crit = synchronous_critical_speeds(rotor, n_modes=2)
    if crit.size == 0:
        raise ModelError(f"{rotor.name}: no synchronous critical speed found; give the speed range")
    top = 1.25 * crit[1] if crit.size > 1 and crit[1] < 4 * crit[0] else 2.5 * crit[0]
    return 0.0, float(top)


def critical_speed_check(rotor: Rotor, low: float, high: float, *, operating=None, unbalance_node=None,
                         probe=None, orders=(1,), n_modes: int = 8, points: int = 161, response_points: int = 1500):
    """(Campbell diagram, unbalance response, separation margins) over [low, high] rad/s.

    The unbalance (:data:`CHECK_UNBALANCE` at ``unbalance_node``, default the heaviest disk) is
    followed at ``probe`` (default the same node) from max(low, 10⁻³·high), so the response
    never starts at Ω = 0; the margins are those of the response peaks against ``operating``
    (minimum, maximum continuous speed, rad/s) when it is given.
    """
    node = default_unbalance_node(rotor) if unbalance_node is None else rotor.node_index(unbalance_node, where="unbalance_node (the unbalance plane)")
    probe = node if probe is None else rotor.node_index(probe, where="probe")
    cd = campbell(rotor, np.linspace(low, high, points), n_modes=n_modes, orders=orders)
    resp = unbalance_response(rotor, [(node, CHECK_UNBALANCE, 0.0)], np.linspace(max(low, 1e-3 * high), high, response_points),
                              probe=probe)
    margins = () if operating is None else separation_margins(resp.peaks, *operating)
    return cd, resp, margins


@dataclass(frozen=True)
class RotorAssessment:
    """The design checks of one rotor (speeds in rad/s)."""

    rotor: Rotor
    speed_range: tuple
    operating: tuple | None
    campbell: CampbellDiagram
    response: UnbalanceResponse
    unbalance_node: int
    margins: tuple
    stability: StabilityScreen
    modes: RotorModes

    @property
    def rotor_name(self) -> str:
        return self.rotor.name

    def to_dict(self) -> dict:
        return {"rotor": self.rotor.name, "speed_range_rpm": [s * RPM for s in self.speed_range],
                "operating_range_rpm": None if self.operating is None else [s * RPM for s in self.operating],
                "unbalance_node": self.unbalance_node, "unbalance_kg_m": CHECK_UNBALANCE,
                "critical_speeds": [c.to_dict() for c in self.campbell.critical_speeds],
                "unbalance_peaks": [p.to_dict() for p in self.response.peaks],
                "separation_margins": [m.to_dict() for m in self.margins],
                "stability": self.stability.to_dict(), "modes": self.modes.to_dict()}

    def summary(self) -> str:
        lines = [self.campbell.summary(), self.response.summary()]
        if self.margins:
            lines.append("API 684 separation margins: " + ", ".join(
                f"{m.critical_speed * RPM:.5g} rpm {'pass' if m.passes else 'FAIL'}" for m in self.margins))
        lines.append(self.stability.summary())
        return "\n".join(lines)

    def plot(self, ax=None, **style):
        """The Campbell diagram with the operating range shaded."""
        from ..plotting.rotor import plot_campbell

        return plot_campbell(self.campbell, ax=ax, operating=self.operating, **style)


def assess_rotor(rotor: Rotor, *, speed_range=None, operating=None, unbalance_node=None, probe=None,
                 orders=(1, 2), n_modes: int = 6, anticipated_cross_coupling: float | None = None) -> RotorAssessment:
    """Every check of ``rotor`` over ``speed_range`` (low, high) rad/s (default
    :func:`default_speed_range`) against ``operating`` (minimum, maximum continuous speed, rad/s;
    default the rotor file's ``[operating]`` table, else none).  The stability screen and the
    whirl modes are taken at the maximum continuous speed (the top of the range without one)."""
    operating = rotor.operating_speeds if operating is None else tuple(float(v) for v in operating)
    low, high = default_speed_range(rotor, operating) if speed_range is None else (float(speed_range[0]), float(speed_range[1]))
    check_speed_range([low, high], where=f"{rotor.name}: speed range")
    cd, resp, margins = critical_speed_check(rotor, low, high, operating=operating, unbalance_node=unbalance_node,
                                             probe=probe, orders=orders, n_modes=max(n_modes, 8))
    at = operating[1] if operating is not None else high
    screen = stability_screen(rotor, at, anticipated=anticipated_cross_coupling)
    modes = rotor_modes(rotor, at, n_modes=n_modes)
    node = default_unbalance_node(rotor) if unbalance_node is None else rotor.node_index(unbalance_node)
    return RotorAssessment(rotor, (low, high), operating, cd, resp, node, margins, screen, modes)
