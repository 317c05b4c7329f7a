"""``vibrolab modes MODEL`` and ``vibrolab frf MODEL --input NAME --output NAME``.

Parse → call :func:`vibrolab.analysis.modal.modal_analysis` /
:func:`vibrolab.analysis.frequency.frequency_response` → format.  No physics here.
"""

from __future__ import annotations

import click

from ._common import emit_json, emit_table, fmt, quantity_option
from ._output import collect_warnings, emit, json_option, save_plot

SET_HELP = 'Override a parameter, e.g. --set body.mass="300 kg" (repeatable).'
#: Mode-shape values (dofs × modes) that --json prints without --shapes (~2 MB of JSON); the
#: 20 lowest modes of a 200,000-dof chain are 4 million values (~110 MB, 16 s to print).
MAX_JSON_SHAPE_VALUES = 100_000
#: With --shapes, at most this many values (~250 MB of JSON).
MAX_SHAPES = 10_000_000
#: FRF values (points × outputs × inputs) that ``frf --json`` prints: each is a magnitude and a
#: phase; 2**21 values are ~110 MB of JSON printed in ~5 s (measured, shared 2-core machine).
MAX_JSON_FRF_VALUES = 2**21


def _load(model, set_items):
    from .models import load_model_from_cli

    return load_model_from_cli(model, set_items)


@click.command("modes")
@click.argument("model")
@click.option("--set", "set_items", multiple=True, metavar="NAME=VALUE", help=SET_HELP)
@click.option("--modes", "n_modes", default=None, metavar="N|all",
              help="The lowest N modes, or 'all'.  Default: all modes up to 300 dofs, the lowest 20 "
                   "(sparse solver) above.")
@json_option("Machine-readable output (one JSON object).")
@click.option("--shapes", "with_shapes", is_flag=True,
              help=f"Put the mode shapes into --json however many (default: only up to "
                   f"{MAX_JSON_SHAPE_VALUES:,} values, dofs × modes; a note says when they are left out).")
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False), default=None, help="Write the mode shapes as a PNG.")
def modes(model, set_items, n_modes, as_json, with_shapes, plot_path):
    """Natural frequencies, damping ratios and mode shapes of MODEL (a model file or a
    library name, see `vibrolab models list`)."""
    from ..analysis.modal import modal_analysis

    from ..analysis.defaults import default_mode_count
    from ..exceptions import ParameterError

    if n_modes is not None and str(n_modes).strip().lower() != "all":
        try:
            n_modes = int(n_modes)
        except ValueError:
            raise ParameterError(f"--modes: a positive integer or 'all', got {n_modes!r}") from None
        if n_modes < 1:
            raise ParameterError(f"--modes: a positive integer or 'all', got {n_modes}")
    system = _load(model, set_items)
    note = None
    if n_modes is None:
        n_modes = default_mode_count(system.n_dof)
        if n_modes is not None:
            note = (f"note: {system.n_dof} dofs > 300: the lowest {n_modes} modes by default "
                    "(--modes all for every mode, --modes N for another count)")
    elif n_modes == "all" or str(n_modes).strip().lower() == "all":
        n_modes = None
    if with_shapes:
        from ..validation import require_size

        n = system.n_dof * (system.n_dof if n_modes is None else min(n_modes, system.n_dof))
        require_size(n, "--shapes", MAX_SHAPES, what=f"mode-shape values in the JSON ({system.n_dof:,} dofs × "
                                                      f"{'all' if n_modes is None else n_modes} modes)")
    with collect_warnings():
        result = modal_analysis(system, n_modes=n_modes)
    if plot_path:
        emit(result, plot=plot_path, text="")
    if as_json:
        emit_json(_json_without_big_shapes(result.to_dict(), result, with_shapes))
        return
    if note:
        click.echo(f"{note}; solver: {result.method}")
    title = system.name or model
    kind = "complex modes (non-proportional damping)" if result.is_complex else "real modes"
    click.echo(f"{title}: {result.n_modes} modes, {kind}")
    for note in result.notes:
        click.echo(f"note: {note}")
    import numpy as np

    shapes = result.complex_mode_shapes_display if result.is_complex else result.mode_shapes_display
    rows = []
    for j in range(result.n_modes):
        z = result.damping_ratios[j]
        last = (fmt(float(result.damped_natural_frequencies_hz[j])) if result.is_complex
                else fmt(float(result.modal_masses[j])))
        rows.append(
            [
                str(j + 1),
                fmt(float(result.natural_frequencies_hz[j])),
                fmt(float(result.natural_frequencies[j])),
                "–" if not np.isfinite(z) else fmt(float(z), digits=4),
                last,
            ]
        )
    last_head = "f_d [Hz]" if result.is_complex else "modal mass"
    emit_table(rows, ["mode", "f_n [Hz]", "ω_n [rad/s]", "ζ", last_head])
    if len(system.dofs) <= 12:
        click.echo("")
        click.echo("mode shapes (unit maximum):")
        head = ["dof"] + [f"mode {j + 1}" for j in range(min(result.n_modes, 8))]
        srows = []
        for i, dof in enumerate(system.dofs):
            cells = [dof]
            for j in range(min(result.n_modes, 8)):
                v = shapes[i, j]
                if result.is_complex and abs(v.imag) > 1e-9 * max(abs(v), 1e-300):
                    cells.append(f"{abs(v):.4g}∠{np.degrees(np.angle(v)):.0f}°")
                else:
                    cells.append(f"{np.real(v):+.4f}")
            srows.append(cells)
        emit_table(srows, head)
    if plot_path:
        click.echo(f"plot written to {plot_path}")


def _json_without_big_shapes(d: dict, result, with_shapes: bool) -> dict:
    """The modes JSON, its mode shapes left out (with a note saying so) above
    ``MAX_JSON_SHAPE_VALUES`` unless --shapes asked for them."""
    count = len(result.dofs) * result.n_modes
    if with_shapes or count <= MAX_JSON_SHAPE_VALUES:
        return d
    for key in ("mode_shapes", "mode_shapes_imag"):
        d.pop(key, None)
    d["mode_shapes_left_out"] = count
    d["notes"] = list(d.get("notes", [])) + [
        f"mode shapes left out of the JSON: {len(result.dofs):,} dofs × {result.n_modes} modes = {count:,} values "
        f"> {MAX_JSON_SHAPE_VALUES:,}; add --shapes to include them (or --plot for a figure)"]
    return d


@click.command("frf")
@click.argument("model")
@click.option("--input", "inputs", multiple=True, required=True, metavar="NAME",
              help="Input: a dof (unit force/moment) or a base (unit base displacement). Repeatable.")
@click.option("--output", "outputs", multiple=True, required=True, metavar="NAME",
              help="Output: a dof, a rigid-body point (car.front) or an element (its deformation). Repeatable.")
@click.option("--quantity", type=click.Choice(["receptance", "mobility", "accelerance"]), default="receptance",
              show_default=True, help="Displacement, velocity or acceleration per unit input.")
@quantity_option("--fmin", dimension="frequency", require_unit=True, default=None,
                 help='Lowest frequency, with a unit ("0.1 Hz"); default a decade below the first mode.')
@quantity_option("--fmax", dimension="frequency", require_unit=True, default=None,
                 help='Highest frequency, with a unit ("50 Hz"); default 3x the highest mode.')
@click.option("--points", type=click.IntRange(min=2, max=1_000_000), default=500, show_default=True,
              help="Number of log-spaced frequencies.")
@click.option("--set", "set_items", multiple=True, metavar="NAME=VALUE", help=SET_HELP)
@json_option("Machine-readable output (one JSON object).")
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False), default=None,
              help="Write magnitude and phase against frequency as a PNG (resonances marked).")
def frf(model, inputs, outputs, quantity, fmin, fmax, points, set_items, as_json, plot_path):
    """Frequency response of MODEL between an input and an output (receptance, mobility or
    accelerance; a base input gives the motion transmissibility)."""
    import numpy as np

    from ..analysis.defaults import default_frequency_range_hz
    from ..analysis.frequency import frequency_response
    from ..analysis.modal import modal_analysis
    from ..exceptions import ParameterError

    for opt, names in (("--input", inputs), ("--output", outputs)):
        twice = [name for i, name in enumerate(names) if name in names[:i]]
        if twice:  # a second copy of the same curve, as if it were another pair
            raise click.BadParameter(f"{twice[0]!r} given twice", param_hint=opt)
    if as_json:  # the JSON, not the solve, is what costs: ~2.5 µs per value
        from ..validation import require_size

        require_size(points * len(outputs) * len(inputs), f"--points × outputs × inputs = {points:,} × "
                     f"{len(outputs)} × {len(inputs)}", MAX_JSON_FRF_VALUES, what="FRF values in the JSON",
                     cost="~110 MB of JSON, ~5 s to print; use fewer points, or --plot")
    system = _load(model, set_items)
    with collect_warnings():
        if fmin is None or fmax is None:
            default = default_frequency_range_hz(system)
            fmin = default[0] if fmin is None else fmin
            fmax = default[-1] if fmax is None else fmax
            if fmin >= fmax:  # one bound given beyond the default other bound
                fmin, fmax = (fmin, fmin * 100.0) if fmin >= default[-1] else (fmax / 100.0, fmax)
        if not (fmin > 0 and fmax > fmin):
            raise ParameterError(f"--fmin/--fmax: need 0 < fmin < fmax, got fmin={fmin:g} Hz, fmax={fmax:g} Hz")
        f = np.logspace(np.log10(fmin), np.log10(fmax), points)
        response = frequency_response(system, f, inputs=list(inputs), outputs=list(outputs), quantity=quantity)
        resonances = None
        if plot_path or not as_json:
            try:
                m = modal_analysis(system, n_modes=min(system.n_dof, 50))
                resonances = m.natural_frequencies_hz[m.natural_frequencies_hz > 0]
            except Exception:  # the FRF is the product; markers are decoration
                resonances = None
    if plot_path:
        save_plot(response.plot(resonances_hz=resonances), plot_path)
    single = len(inputs) == 1 and len(outputs) == 1
    if as_json:
        d = response.to_dict()
        if single:
            d["magnitude"] = response.magnitude[0, 0].tolist()
            d["phase_rad"] = response.phase[0, 0].tolist()
        emit_json(d)
        return
    title = system.name or model
    click.echo(f"{title}: {quantity} ({response.method} solve), {points} frequencies {fmt(fmin, 'Hz')} – {fmt(fmax, 'Hz')}")
    for o in response.outputs:
        for i in response.inputs:
            h = response[o, i]
            mag = np.abs(h)
            unit = response.unit(o, i)
            k = int(np.argmax(mag))
            click.echo(f"{o} / {i} [{unit}]: peak {fmt(float(mag[k]))} at {fmt(float(f[k]), 'Hz')}")
            idx = np.unique(np.linspace(0, len(f) - 1, min(len(f), 12)).round().astype(int))
            rows = [[fmt(float(f[j])), fmt(float(mag[j])), f"{np.degrees(np.angle(h[j])):.1f}"] for j in idx]
            emit_table(rows, ["f [Hz]", f"|H| [{unit}]", "phase [deg]"])
    if resonances is not None and len(resonances):
        click.echo("natural frequencies [Hz]: " + ", ".join(fmt(float(x), digits=4) for x in resonances[:10]))
    if plot_path:
        click.echo(f"plot written to {plot_path}")
