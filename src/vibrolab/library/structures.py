"""Structures built of beams: a cantilever with a tip mass, a portal frame, a simply supported
bridge for the moving-load case, and a machine on a flexible frame (specs with ``[[beams]]``,
see ``model/frame_spec.py``)."""

from __future__ import annotations

from ._entries import Param, model, model_spec

STEEL = {"youngs_modulus": 210e9, "density": 7850.0, "poisson_ratio": 0.3}


def _frame(title, description, nodes, beams, *, springs=(), dampers=(), metadata=None, damping=None):
    return model_spec(title, description, frame={"dimension": 2}, nodes=nodes, beams=list(beams),
                      springs=list(springs), dampers=list(dampers), damping=damping, metadata=metadata)


@model("cantilever-tip-mass", "Steel cantilever strip with a tip mass, meshed in beam elements",
       params={"length": Param(1.0, "length", "span"), "tip_mass": Param(0.5, "mass", "point mass at the tip"),
               "elements": Param(10, "integer", "beam elements along the span")},
       source="20 × 5 mm steel strip; exact frequency equation 1 + cos λ cosh λ + μλ(cos λ sinh λ − sin λ cosh λ) = 0 "
              "(Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-8); docs/continuous.md compares "
              "exact, FE and the 3EI/L³ spring with 33/140 of the beam mass",
       category="structures")
def cantilever_tip_mass(length, tip_mass, elements):
    """Cantilever with a tip mass::

        ▓▓┃═══════════════════════●  tip mass
        ▓▓┃ root (clamped)        tip      dofs root… clamped, beam.1 … beam.(n−1), tip .uy .ux .rz

    20 mm wide, 5 mm deep steel strip bending in its stiff-less plane.
    """
    return _frame("Cantilever with tip mass", "Clamped steel strip with a point mass at its free end.",
                  {"root": {"x": 0.0, "y": 0.0, "support": "clamped"},
                   "tip": {"x": length, "y": 0.0, "mass": tip_mass}},
                  [{"name": "beam", "between": ["root", "tip"], "section": "rect:b=20mm,h=5mm",
                    "elements": int(elements), **STEEL}],
                  metadata={"kind": "forced", "default_force_dof": "tip.uy"})


@model("portal-frame", "Steel portal frame: two clamped columns and a beam (plane frame)",
       params={"height": Param(3.0, "length", "column height"), "span": Param(4.0, "length", "beam span"),
               "elements": Param(8, "integer", "elements per member")},
       source="illustrative steel frame (columns 150 × 150 mm, beam 150 × 250 mm solid); plane-frame elements "
              "(Przemieniecki, Theory of Matrix Structural Analysis, §5.4)",
       category="structures")
def portal_frame(height, span, elements):
    """Portal frame::

        B ═══════════ C
        ║             ║      columns A–B, D–C clamped at A and D; beam B–C
        ║             ║
        A             D
       ▓▓▓           ▓▓▓
    """
    col = {"section": "rect:b=150mm,h=150mm", "elements": int(elements), **STEEL}
    return _frame("Portal frame", "Two clamped steel columns joined by a beam.",
                  {"A": {"x": 0.0, "y": 0.0, "support": "clamped"}, "B": {"x": 0.0, "y": height},
                   "C": {"x": span, "y": height}, "D": {"x": span, "y": 0.0, "support": "clamped"}},
                  [{"name": "left_column", "between": ["A", "B"], **col},
                   {"name": "beam", "between": ["B", "C"], "section": "rect:b=150mm,h=250mm",
                    "elements": int(elements), **STEEL},
                   {"name": "right_column", "between": ["D", "C"], **col}],
                  metadata={"kind": "forced", "default_force_dof": "B.ux"})


@model("bridge-moving-load", "Simply supported concrete bridge girder (the moving-load case)",
       params={"span": Param(20.0, "length", "span"), "elements": Param(20, "integer", "beam elements"),
               "speed": Param(30.0, "speed", "speed of the moving force"),
               "force": Param(1e5, "force", "moving force (axle load)")},
       source="0.3 × 0.6 m concrete girder, E = 30 GPa, ρ = 2500 kg/m³; moving force: Frýba, Vibration of Solids "
              "and Structures under Moving Loads (1972), ch. 1, critical speed v_cr = ω₁L/π",
       category="structures")
def bridge_moving_load(span, elements, speed, force):
    """Simply supported girder::

        ↓ P → v
        ○═══════════════════════○
        A (pinned)              B (roller)

    The moving force itself is in ``metadata["moving_load"]``;
    ``vibrolab.continuous.moving_load_response`` gives the exact response (docs/continuous.md).
    """
    return _frame("Bridge girder", "Simply supported concrete girder for the moving-load case.",
                  {"A": {"x": 0.0, "y": 0.0, "support": "pinned"}, "B": {"x": span, "y": 0.0, "support": "roller"}},
                  [{"name": "girder", "between": ["A", "B"], "section": "rect:b=300mm,h=600mm",
                    "youngs_modulus": 30e9, "density": 2500.0, "poisson_ratio": 0.2, "elements": int(elements)}],
                  metadata={"kind": "forced", "default_force_dof": f"girder.{int(elements) // 2}.uy",
                            "moving_load": {"force_n": force, "speed_m_s": speed}},
                  damping={"rayleigh": [0.0, 0.0]})


@model("machine-on-frame", "Machine on isolators on a flexible steel table frame",
       params={"machine_mass": Param(200.0, "mass", "machine mass"),
               "isolator_stiffness": Param(4e5, "stiffness", "vertical stiffness of the isolators"),
               "isolator_damping": Param(2e3, "damping", "isolator damping"),
               "elements": Param(6, "integer", "elements per member")},
       source="illustrative: 1.5 m × 0.8 m table of 80 × 80 mm steel members; machine as a vertical rigid mass "
              "on isolators (Rao §9.10 isolation), frame as plane-frame elements",
       category="structures")
def machine_on_frame(machine_mass, isolator_stiffness, isolator_damping, elements):
    """Machine on a table frame::

                 ┌─────┐ machine (uy only)
                 └──┬──┘ isolator k, c
        B ══════════M══════════ C
        ║                      ║
        A                      D   (legs clamped)
    """
    member = {"section": "rect:b=80mm,h=80mm", "elements": int(elements), **STEEL}
    return _frame("Machine on a flexible frame", "Machine on isolators at mid-span of a steel table frame.",
                  {"A": {"x": 0.0, "y": 0.0, "support": "clamped"}, "B": {"x": 0.0, "y": 0.8},
                   "M": {"x": 0.75, "y": 0.8}, "C": {"x": 1.5, "y": 0.8},
                   "D": {"x": 1.5, "y": 0.0, "support": "clamped"},
                   "machine": {"x": 0.75, "y": 1.0, "mass": machine_mass, "support": ["ux", "rz"]}},
                  [{"name": "left_leg", "between": ["A", "B"], **member},
                   {"name": "top_left", "between": ["B", "M"], **member},
                   {"name": "top_right", "between": ["M", "C"], **member},
                   {"name": "right_leg", "between": ["D", "C"], **member}],
                  springs=[{"name": "isolator", "between": ["M.uy", "machine.uy"], "stiffness": isolator_stiffness}],
                  dampers=[{"name": "isolator_damper", "between": ["M.uy", "machine.uy"], "damping": isolator_damping}],
                  metadata={"kind": "forced", "default_force_dof": "machine.uy"})
