"""``vibrolab report [MODEL] [--out report.html] [--open] [--format html|md]``."""

from __future__ import annotations

from pathlib import Path

import click

DEFAULT_MODEL = "quarter-car-2dof"


@click.command("report")
@click.argument("model", required=False, default=DEFAULT_MODEL)
@click.option("--set", "set_items", multiple=True, metavar="NAME=VALUE", help='Override a parameter, e.g. --set body.mass="300 kg".')
@click.option("--out", "-o", "out", type=click.Path(dir_okay=False), default=None,
              help="Output file (default: report.html, or report.md with --format md).")
@click.option("--format", "fmt", type=click.Choice(["html", "md"]), default=None,
              help="One self-contained HTML file, or Markdown with PNG figures beside it "
                   "[default: from the --out suffix, else html].")
@click.option("--open", "open_", is_flag=True, help="Open the report in the default browser when done.")
@click.option("--quiet", "-q", is_flag=True, help="No progress bar.")
@click.option("--operating", default=None, help='Rotors: operating range MIN:MAX continuous speed, e.g. "3000:3600 rpm" '
                                               "[default: the rotor file's [operating] table].")
@click.option("--speed", "speed_range", default=None, help='Rotors: speed range of the diagrams, e.g. "0:12000 rpm".')
def report(model, set_items, out, fmt, open_, quiet, operating, speed_range):
    """Analyse MODEL (a model file or a library name; default: the 2-dof quarter car) and
    write one report: schematic, parameters, M/C/K, equations of motion, modes (with an
    animation), frequency response, time response and a plain-language summary."""
    from ..report.model_report import build_report
    from .models import load_model_from_cli

    if fmt is None:
        fmt = "md" if out and Path(out).suffix.lower() in (".md", ".markdown") else "html"
    elif out and Path(out).suffix.lower() in (".md", ".html", ".htm") and \
            (Path(out).suffix.lower() == ".md") != (fmt == "md"):
        raise click.BadParameter(f"--out {out} does not match --format {fmt}", param_hint="--out")
    if out and not Path(out).resolve().parent.is_dir():
        raise click.BadParameter(f"folder {Path(out).parent} does not exist", param_hint="--out")
    out = Path(out or ("report.html" if fmt == "html" else "report.md"))
    from ..io.rotor_file import is_rotor_ref

    if is_rotor_ref(model):  # a rotor file or a library rotor: the rotor report
        from ._rotor_report import rotor_report

        rep = rotor_report(model, set_items, operating, speed_range, out)
    else:
        for flag, value in (("--operating", operating), ("--speed", speed_range)):
            if value is not None:
                raise click.BadParameter(f"{flag} applies to rotor reports only ({model!r} is not a rotor)", param_hint=flag)
        system = load_model_from_cli(model, set_items)
        rep = build_report(system, progress=not quiet)
    path = rep.write_html(out) if fmt == "html" else rep.write_markdown(out)
    click.echo(f"wrote {path} ({path.stat().st_size / 1024:.0f} KiB)")
    if open_:
        import webbrowser

        webbrowser.open(path.resolve().as_uri())
