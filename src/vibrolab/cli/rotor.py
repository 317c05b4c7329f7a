"""``vibrolab rotor ROTOR campbell | critical-speeds | unbalance | modes | map | stability``.

ROTOR is a rotor model file (TOML with units) or a library rotor (``jeffcott``,
``overhung-fan``, ``compressor``).  Speeds carry a unit (``"3600 rpm"``, ``"0:12000 rpm"``).
"""

from __future__ import annotations

import re

import click

from ._common import emit_json, emit_table, fmt
from ._output import save_plot

RPM = 60.0 / (2.0 * 3.141592653589793)


def _speed(text: str, what: str) -> float:
    from ..units import parse_quantity

    return parse_quantity(text, "angular_frequency", name=what, require_unit=True)


def _speed_range(text: str, what: str = "--speed") -> tuple[float, float]:
    """``"0:12000 rpm"`` (one unit for both ends) or ``"0 rpm:12000 rpm"`` → (lo, hi) rad/s."""
    m = re.fullmatch(r"\s*([^:]+?)\s*:\s*([^:]+?)\s*", text or "")
    if not m:
        raise click.BadParameter(f"expected LOW:HIGH with a unit, e.g. '0:12000 rpm', got {text!r}", param_hint=what)
    lo, hi = m.group(1), m.group(2)
    unit = re.sub(r"^[-+0-9.eE\s]+", "", hi)
    if not re.search(r"[A-Za-z]", lo):
        lo = f"{lo} {unit}"
    lo_v, hi_v = _speed(lo, what), _speed(hi, what)
    if hi_v < lo_v:
        raise click.BadParameter(f"a descending range is refused ({text!r}); give LOW:HIGH", param_hint=what)
    if hi_v == lo_v:
        raise click.BadParameter(f"the range is empty ({text!r})", param_hint=what)
    return lo_v, hi_v


def _emit(result, as_json, plot_path, **plot_kw):
    if as_json:
        emit_json(result.to_dict())
    else:
        click.echo(result.summary())
    if plot_path:
        save_plot(result.plot(**plot_kw), plot_path)
        if not as_json:
            click.echo(f"plot written to {plot_path}")


@click.group("rotor")
@click.argument("rotor_ref", metavar="ROTOR")
@click.pass_context
def rotor(ctx, rotor_ref):
    """Rotordynamics of ROTOR (a rotor TOML file or a library rotor: jeffcott, overhung-fan, compressor):
    whirl modes, Campbell diagram, critical speeds with API 684 margins, unbalance response,
    critical speed map, API 617 Level I stability screen."""
    import warnings

    from ..exceptions import VibrolabWarning
    from ..io.rotor_file import load_rotor

    warnings.simplefilter("default", VibrolabWarning)
    ctx.obj = load_rotor(rotor_ref)


_json = click.option("--json", "as_json", is_flag=True, help="Machine-readable output (one JSON object).")
_plot = click.option("--plot", "plot_path", type=click.Path(dir_okay=False), default=None, help="Write a PNG.")


@rotor.command("modes")
@click.option("--speed", "speed", required=True, help='Spin speed with a unit, e.g. "3600 rpm".')
@click.option("--modes", "n_modes", type=click.IntRange(1, 200), default=6, show_default=True)
@_json
@_plot
@click.pass_obj
def modes_cmd(r, speed, n_modes, as_json, plot_path):
    """Complex whirl modes at one speed: frequencies, log decrements, forward/backward whirl."""
    from ..rotor.modes import rotor_modes

    _emit(rotor_modes(r, _speed(speed, "--speed"), n_modes=n_modes), as_json, plot_path)


@rotor.command("campbell")
@click.option("--speed", "speed", default="0:10000 rpm", show_default=True, help="Speed range LOW:HIGH with a unit.")
@click.option("--points", type=click.IntRange(2, 5000), default=101, show_default=True, help="Speeds in the range.")
@click.option("--modes", "n_modes", type=click.IntRange(1, 100), default=6, show_default=True,
              help="Whirl frequencies per speed.")
@click.option("--orders", default="1", show_default=True, help="Excitation orders, comma separated (e.g. 1,2).")
@_json
@_plot
@click.pass_obj
def campbell_cmd(r, speed, points, n_modes, orders, as_json, plot_path):
    """Campbell diagram over a speed range, with the critical speeds where whirl crosses the orders."""
    import numpy as np

    from ..rotor.campbell import campbell

    lo, hi = _speed_range(speed)
    try:
        ks = tuple(float(k) for k in orders.split(","))
    except ValueError:
        raise click.BadParameter(f"expected numbers separated by commas, got {orders!r}", param_hint="--orders") from None
    _emit(campbell(r, np.linspace(lo, hi, points), n_modes=n_modes, orders=ks), as_json, plot_path)


@rotor.command("critical-speeds")
@click.option("--speed", "speed", default="0:10000 rpm", show_default=True, help="Speed range searched.")
@click.option("--operating", default=None, help='Operating range MIN:MAX continuous speed, e.g. "3000:3600 rpm".')
@click.option("--unbalance-node", default=None, help="Unbalance plane for the amplification factors (default: heaviest disk).")
@_json
@click.pass_obj
def critical_speeds_cmd(r, speed, operating, unbalance_node, as_json):
    """Critical speeds (1× crossings), amplification factors and the API 684 separation margins."""
    import numpy as np

    from ..rotor.campbell import campbell
    from ..rotor.unbalance import separation_margins, unbalance_response

    lo, hi = _speed_range(speed)
    cd = campbell(r, np.linspace(lo, hi, 161), n_modes=8, orders=(1,))
    node = None if unbalance_node is None else r.node_index(unbalance_node, where="--unbalance-node")
    if node is None:
        node = max(r.disks, key=lambda d: d.mass).node if r.disks else r.n_nodes // 2
    resp = unbalance_response(r, [(node, 1e-4, 0.0)], np.linspace(max(lo, 1e-3 * hi), hi, 1500), probe=node)
    margins = ()
    if operating:
        o_lo, o_hi = _speed_range(operating, "--operating")
        margins = separation_margins(resp.peaks, o_lo, o_hi)
    if as_json:
        emit_json({"critical_speeds": [c.to_dict() for c in cd.critical_speeds],
                   "unbalance_peaks": [p.to_dict() for p in resp.peaks], "unbalance_node": resp.probe,
                   "separation_margins": [m.to_dict() for m in margins]})
        return
    emit_table([[fmt(c.speed * RPM, "rpm"), c.mode, c.whirl, fmt(c.logarithmic_decrement)] for c in cd.critical_speeds
                if c.order == 1], ["critical speed", "mode", "whirl", "log dec"])
    click.echo(f"\nunbalance response peaks (unbalance and probe at node {resp.probe}):")
    emit_table([[fmt(p.speed * RPM, "rpm"), fmt(p.amplitude, "m"), "–" if p.amplification_factor is None else fmt(p.amplification_factor)]
                for p in resp.peaks], ["peak", "major axis", "AF"])
    if margins:
        click.echo(f"\nAPI 684 separation margins, operating range {fmt(o_lo * RPM, 'rpm')} – {fmt(o_hi * RPM, 'rpm')} "
                   "(rule as in REFERENCE §12, flagged):")
        emit_table([[fmt(m.critical_speed * RPM, "rpm"), "–" if m.amplification_factor is None else fmt(m.amplification_factor),
                     m.side, "none" if m.required_percent is None else fmt(m.required_percent, "%"),
                     fmt(m.actual_percent, "%"), "pass" if m.passes else "FAIL"] for m in margins],
                   ["critical", "AF", "side", "required", "actual", "check"])


def _unbalances(items, r):
    """``"10 g*mm@node3"`` (optionally ``"…@node3@90deg"``) → [(node, kg·m, phase rad)]."""
    from ..units import parse_quantity

    out = []
    for text in items:
        parts = text.split("@")
        if len(parts) not in (2, 3):
            raise click.BadParameter(f"expected MAGNITUDE@NODE[@PHASE], e.g. '10 g*mm@node3', got {text!r}",
                                     param_hint="--unbalance")
        u = parse_quantity(parts[0], "mass_length", name="--unbalance", require_unit=True)
        node = r.node_index(parts[1], where="--unbalance")
        phase = parse_quantity(parts[2], "angle", name="--unbalance phase") if len(parts) == 3 else 0.0
        out.append((node, u, phase))
    return out


@rotor.command("unbalance")
@click.option("--unbalance", "unbalance", multiple=True, required=True,
              help='Unbalance MAGNITUDE@NODE[@PHASE], e.g. "10 g*mm@node3" (repeatable).')
@click.option("--probe", required=True, help="Response node, e.g. node5.")
@click.option("--speed", "speed", default="0:10000 rpm", show_default=True, help="Speed range LOW:HIGH with a unit.")
@click.option("--points", type=click.IntRange(2, 100_000), default=1000, show_default=True)
@click.option("--kind", type=click.Choice(["bode", "polar"]), default="bode", show_default=True, help="Plot kind.")
@_json
@_plot
@click.pass_obj
def unbalance_cmd(r, unbalance, probe, speed, points, kind, as_json, plot_path):
    """Unbalance response versus speed at a probe node: amplitude, phase, peaks with their AF."""
    import numpy as np

    from ..rotor.unbalance import unbalance_response

    lo, hi = _speed_range(speed)
    resp = unbalance_response(r, _unbalances(unbalance, r), np.linspace(lo, hi, points), probe=r.node_index(probe, where="--probe"))
    _emit(resp, as_json, plot_path, kind=kind)


@rotor.command("map")
@click.option("--stiffness", default="1e5:1e10", show_default=True, help="Bearing stiffness range LOW:HIGH in N/m.")
@click.option("--points", type=click.IntRange(2, 500), default=41, show_default=True)
@click.option("--modes", "n_modes", type=click.IntRange(1, 20), default=4, show_default=True)
@_json
@_plot
@click.pass_obj
def map_cmd(r, stiffness, points, n_modes, as_json, plot_path):
    """Undamped critical speed map against (isotropic) bearing stiffness."""
    import numpy as np

    from ..rotor.campbell import critical_speed_map
    from ..units import parse_quantity

    try:
        lo, hi = (parse_quantity(x, "stiffness", name="--stiffness") for x in stiffness.split(":"))
    except ValueError:
        raise click.BadParameter(f"expected LOW:HIGH in N/m, got {stiffness!r}", param_hint="--stiffness") from None
    if not 0 < lo < hi:
        raise click.BadParameter(f"need 0 < LOW < HIGH, got {stiffness!r}", param_hint="--stiffness")
    _emit(critical_speed_map(r, np.geomspace(lo, hi, points), n_modes=n_modes), as_json, plot_path)


@rotor.command("stability")
@click.option("--speed", "speed", required=True, help='Maximum continuous speed, e.g. "12000 rpm".')
@click.option("--node", default=None, help="Where the cross-coupling acts (default: mid-span node).")
@click.option("--max-cross-coupling", default=None, help='Largest Q applied, e.g. "20 MN/m".')
@click.option("--anticipated", default=None, help="The anticipated cross-coupling to judge (N/m).")
@_json
@_plot
@click.pass_obj
def stability_cmd(r, speed, node, max_cross_coupling, anticipated, as_json, plot_path):
    """API 617 Level I screen: first forward log dec against applied cross-coupling."""
    from ..rotor.stability import stability_screen
    from ..units import parse_quantity

    q = None if max_cross_coupling is None else parse_quantity(max_cross_coupling, "stiffness", name="--max-cross-coupling")
    qa = None if anticipated is None else parse_quantity(anticipated, "stiffness", name="--anticipated")
    _emit(stability_screen(r, _speed(speed, "--speed"), node=node, max_cross_coupling=q, anticipated=qa), as_json, plot_path)
