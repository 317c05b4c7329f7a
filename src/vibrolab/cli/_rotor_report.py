"""The rotor branch of ``vibrolab report``: a rotor file or library rotor → the rotor report."""

from __future__ import annotations

import click


def rotor_report(ref, set_items, operating, speed_range, out=None):
    """Load the rotor, run :func:`vibrolab.rotor.assessment.assess_rotor`, lay out the report
    (``out`` is checked against the overwrite policy before the analysis, so a refused name
    costs nothing)."""
    from ..exceptions import VibrolabWarning
    from ..io.output import check_target
    from ..io.rotor_file import load_rotor
    from ..report.rotor_report import build_rotor_report
    from ..rotor.assessment import assess_rotor
    from ._output import collect_warnings
    from .rotor import _speed_range

    if set_items:
        raise click.BadParameter("--set applies to lumped models, not to rotors (edit the rotor file)", param_hint="--set")
    ops = _speed_range(operating, "--operating") if operating else None
    span = _speed_range(speed_range, "--speed") if speed_range else None
    with collect_warnings(only=VibrolabWarning):
        rotor = load_rotor(ref)
        if out is not None:
            check_target(out)
        assessment = assess_rotor(rotor, speed_range=span, operating=ops)
    return build_rotor_report(assessment)
