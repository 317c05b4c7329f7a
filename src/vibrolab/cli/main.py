"""Entry point of the ``vibrolab`` command.

Sub-commands are imported lazily (only the one being run is loaded), so ``vibrolab --help``
stays fast however many commands exist.  To add a command, add one line to ``COMMANDS``.
"""

from __future__ import annotations

import sys
from importlib import import_module

import click

from .. import __version__

# name -> (module under vibrolab.cli, attribute, one-line help shown by --help)
COMMANDS: dict[str, tuple[str, str, str]] = {
    "sdof": ("sdof", "sdof", "Single-degree-of-freedom system: natural frequency, damping, free/forced response."),
    "stiffness": ("sdof", "stiffness", "Equivalent stiffness of rods, beams, shafts, coil springs, series/parallel."),
    "damping": ("sdof", "damping", "Damping ratio from a measured free decay or amplitude curve."),
    "models": ("models", "models", "List, show and export the built-in model library."),
    "modes": ("modes", "modes", "Natural frequencies, damping ratios and mode shapes of a model."),
    "frf": ("modes", "frf", "Frequency response (receptance, mobility, accelerance) of a model."),
    "simulate": ("simulate", "simulate", "Time response of a model to forces, base motion and initial conditions."),
    "spectrum": ("signals", "spectrum", "Amplitude spectrum, PSD or spectrogram of a recording."),
    "features": ("signals", "features", "Time-domain features of a recording (RMS, peak, crest factor, kurtosis...)."),
    "frf-estimate": ("signals", "frf_estimate", "Estimate an FRF (H1/H2) and coherence from force and response records."),
    "identify": ("signals", "identify", "Identify natural frequencies and damping from a decay or an FRF."),
    "faults": ("monitoring", "faults", "Fault frequencies of a machine (bearings, gears, belts, blades)."),
    "diagnose": ("monitoring", "diagnose", "Diagnose machine faults from a vibration recording."),
    "ride": ("ride", "ride", "Ride comfort, suspension travel and tyre load of a vehicle on a road."),
    "ride-sweep": ("ride", "ride_sweep", "Sweep suspension parameters: comfort vs. road holding vs. travel."),
    "eom": ("eom", "eom", "Equations of motion derived symbolically (Newton, energy, Lagrange)."),
    "report": ("report", "report", "One self-contained HTML (or Markdown) report of a model."),
    "batch": ("batch", "batch", "Run sweeps, Monte Carlo and fleets locally or on a Dask cluster."),
    "harvester": ("applications", "harvester", "Piezoelectric energy harvester: voltage, power, optimal load."),
    "conveyor": ("applications", "conveyor", "Vibratory conveyor: operating ratio, amplitude, throw number."),
    "shaking-table": ("applications", "shaking_table", "Shaking table: specimen response and response spectrum."),
    "beam": ("continuous", "beam", "Exact natural frequencies and mode shapes of a beam (any boundary pair)."),
    "string": ("continuous", "string", "Exact natural frequencies and mode shapes of a taut string."),
    "rod": ("continuous", "rod", "Exact axial natural frequencies and mode shapes of a rod."),
    "shaft": ("continuous", "shaft", "Exact torsional natural frequencies and mode shapes of a shaft."),
    "monitor": ("monitor", "monitor", "Condition monitoring over time: history store, trends, alarms, forecasts, dashboard."),
    "app": ("app", "app", "The live workbench in the browser: change a model, watch modes, FRF and motion follow."),
    "rotor": ("rotor", "rotor", "Rotordynamics: whirl modes, Campbell diagram, critical speeds, unbalance response."),
    "runup": ("runup", "runup", "Run-up/coast-down analysis: order tracking, 1x Bode and polar, critical speeds."),
}


class LazyGroup(click.Group):
    """A click group that imports a sub-command's module only when it is invoked."""

    def list_commands(self, ctx):
        return [name for name in COMMANDS if self._available(name)]

    @staticmethod
    def _available(name: str) -> bool:
        from importlib.util import find_spec

        return find_spec(f"vibrolab.cli.{COMMANDS[name][0]}") is not None

    def get_command(self, ctx, name):
        if name not in COMMANDS or not self._available(name):
            return None
        module, attr, _ = COMMANDS[name]
        return getattr(import_module(f"vibrolab.cli.{module}"), attr)

    def resolve_command(self, ctx, args):
        name, cmd, rest = super().resolve_command(ctx, args)
        if cmd is not None:
            refuse_repeated_options(ctx, name, cmd, rest)
        return name, cmd, rest

    def format_commands(self, ctx, formatter):
        rows = [(name, COMMANDS[name][2]) for name in self.list_commands(ctx)]
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


def refuse_repeated_options(ctx, name, cmd, args) -> None:
    """A value option given twice (``sdof --mass 5 --mass 6``) is a usage error: click keeps the
    last one silently, which hides a typo (as ``--set NAME=VALUE`` and key=value specs refuse).
    Repeatable options (``multiple``) and flags are left alone; sub-groups are followed."""
    sub = click.Context(cmd, parent=ctx, info_name=name, resilient_parsing=True)
    try:
        _, rest, order = cmd.make_parser(sub).parse_args(args=list(args))
    except click.ClickException:
        return  # the real parse reports it
    seen = set()
    for p in order:
        if isinstance(p, click.Option) and not (p.multiple or p.count or p.is_flag):
            if p.name in seen:
                raise click.UsageError(f"{max(p.opts, key=len)} given twice; give it once (the last one would "
                                       "silently win)", ctx=sub)
            seen.add(p.name)
    if isinstance(cmd, click.Group) and rest:
        try:
            sub_name, sub_cmd, sub_rest = cmd.resolve_command(sub, rest)
        except click.ClickException:
            return
        if sub_cmd is not None:
            refuse_repeated_options(sub, sub_name, sub_cmd, sub_rest)


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(__version__, prog_name="vibrolab")
@click.option("--debug", is_flag=True, help="Show full tracebacks on errors.")
@click.option("--overwrite", is_flag=True,
              help="Replace existing output files that vibrolab did not write (never an input of the run).")
def cli(debug, overwrite):
    """vibrolab — vibration engineering from the command line.

    Quantities take units ("4 kN/m", "250 kg", "2 mm"); frequencies and speeds must carry one
    ("3 Hz", "18.85 rad/s", "1800 rpm").  Add --json to any analysis for machine-readable output.

    Output files (--plot, --out, --report, ...) are written atomically and never over a file
    the command reads; an existing file is replaced only if vibrolab wrote it, or with
    --overwrite (anywhere on the line).  The name's suffix must match the format.  No prompts.
    """


def main(argv=None) -> int:
    """Run the CLI; user errors print one line and exit with status 2."""
    from ..exceptions import VibrolabError

    import traceback
    import warnings

    argv = list(sys.argv[1:] if argv is None else argv)
    # accepted anywhere on the line, not only before the sub-command; --overwrite is global like
    # --debug (sdof and simulate already own --force)
    argv, flags = take_global_flags(argv)
    debug, overwrite = "--debug" in flags, "--overwrite" in flags
    from ..io.output import guarded

    empty = _empty_value(argv)
    if empty is not None:
        click.echo(f"error: {empty} needs a value, got an empty string", err=True)
        return 2
    for i, a in enumerate(argv):  # no value or path is this long; echoing it would flood the terminal
        if "\x00" in a:  # a shell cannot pass one; an in-process caller can
            click.echo(f"error: {_owner_of(argv, i)}: the value contains a NUL character", err=True)
            return 2
        if len(a) > MAX_ARGUMENT:
            name = _owner_of(argv, i)
            click.echo(f"error: {name}: the value is {len(a):,} characters long; at most {MAX_ARGUMENT:,}", err=True)
            return 2

    from . import _output

    _output.DEBUG = debug
    previous = warnings.showwarning
    warnings.showwarning = _output.show_warning  # the one warning printer
    try:
        with guarded(overwrite=overwrite):
            cli.main(args=argv, prog_name="vibrolab", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.exceptions.NoArgsIsHelpError as exc:  # bare `vibrolab`: help, not an error
        click.echo(exc.ctx.get_help())
        return 0
    except click.ClickException as exc:
        if debug:
            traceback.print_exc()
        if isinstance(exc, click.BadParameter) and isinstance(exc.param, click.Argument) and exc.param_hint is None:
            exc.param_hint = f"'{exc.param.human_readable_name}'"  # its name, not the list of its choices
        # one line, like every other user error (click's usage banner adds three more)
        hint = f" (see 'vibrolab {exc.ctx.command_path.split(' ', 1)[-1]} --help')" if getattr(exc, "ctx", None) and " " in exc.ctx.command_path else ""
        click.echo(f"error: {_one_line(exc.format_message())}{hint}", err=True)
        return exc.exit_code
    except click.exceptions.Abort:
        click.echo("Aborted.", err=True)
        return 130
    except VibrolabError as exc:
        if debug:  # the traceback, and still the user-error status 2 for scripts
            traceback.print_exc()
        # library messages name options in words; the CLI names its flag (see docs/architecture.md)
        click.echo(f"error: {_one_line(exc).replace('or allow overwriting)', 'or add --overwrite)')}", err=True)
        return 2
    except (FileNotFoundError, IsADirectoryError, PermissionError) as exc:
        if debug:
            traceback.print_exc()
        click.echo(f"error: {exc.filename or ''}: {exc.strerror}", err=True)
        return 2
    except KeyboardInterrupt:
        click.echo("Interrupted.", err=True)
        return 130
    except Exception as exc:  # a bug: say so in one line, full detail with --debug
        if debug:
            raise
        click.echo(f"internal error: {type(exc).__name__}: {_one_line(exc)} (run again with --debug for the traceback)",
                   err=True)
        return 1
    finally:
        warnings.showwarning = previous
    return 0


#: Flags of the ``vibrolab`` group accepted anywhere on the line, after the sub-command too.
GLOBAL_FLAGS = ("--debug", "--overwrite")


def take_global_flags(argv) -> tuple[list[str], set[str]]:
    """(argv without the global flags, the set of those given).  An element is a global flag only
    where it is one: not the value of an option that takes one (``report --set --debug``, a
    ``--units --overwrite``) and not after ``--``.  Which options take values, and how many, is
    read from click's own command objects, following the sub-commands named on the line."""
    cmd, kept, found = cli, [], set()
    ctx = click.Context(cli, info_name="vibrolab", resilient_parsing=True)
    i = 0
    while i < len(argv):
        a = argv[i]
        i += 1
        if a == "--":  # end of options: the rest are arguments
            kept.extend(argv[i - 1:])
            break
        if a in GLOBAL_FLAGS:
            found.add(a)
            continue
        kept.append(a)
        if a.startswith("-") and len(a) > 1:
            n = _values_taken(cmd, ctx, a, argv[i] if i < len(argv) else None)
            kept.extend(argv[i:i + n])
            i += n
        elif isinstance(cmd, click.Group):
            try:
                sub = cmd.get_command(ctx, a)
            except Exception:  # a module that fails to import: click reports it in the real run
                sub = None
            if sub is not None:
                cmd, ctx = sub, click.Context(sub, info_name=a, parent=ctx, resilient_parsing=True)
    return kept, found


def _values_taken(cmd, ctx, token: str, following) -> int:
    """How many of the next elements are values of ``token``, an option of ``cmd``: 0 for a flag,
    an unknown option, ``--opt=value`` or ``-oVALUE`` (one element); else the option's nargs."""
    if token.startswith("--") and "=" in token:
        return 0
    if token.startswith("--"):
        short = None
    else:  # -abc: flags a, b, c; -ovalue: -o with its value attached
        short = next((k for k in range(1, len(token)) if _value_option(cmd, ctx, "-" + token[k])), None)
        if short is None or short < len(token) - 1:
            return 0
        token = "-" + token[short]
    p = _value_option(cmd, ctx, token)
    looks_like_option = following is None or (following.startswith("-") and len(following) > 1)
    if p is None or (getattr(p, "_flag_needs_value", False) and looks_like_option):
        return 0  # an option whose value may be left out takes no option-like element (as click)
    return p.nargs


def _value_option(cmd, ctx, opt: str):
    """The option of ``cmd`` spelled ``opt`` that takes a value, or None."""
    for p in cmd.get_params(ctx):
        if isinstance(p, click.Option) and not (p.is_flag or p.count) and opt in p.opts:
            return p
    return None


#: Longest command-line value accepted (a path is at most 4096 bytes on Linux).
MAX_ARGUMENT = 4096


def _one_line(message) -> str:
    """An error message on one short line: newlines folded, any echoed run of more than 120
    characters without a space cut to its start and length (a 300-digit number, a long header)."""
    import re

    text = " ".join(str(message).split())
    return re.sub(r"\S{121,}", lambda m: f"{m.group(0)[:40]}…({len(m.group(0)):,} characters)", text)


def _empty_value(argv):
    """The option (or argument position) given an empty string, if any: '' is never a value."""
    for i, a in enumerate(argv):
        if a == "" or (a.startswith("--") and a.endswith("=") and "=" not in a[:-1]):
            if a:
                return a[:-1]
            return _owner_of(argv, i)
    return None


def _owner_of(argv, i) -> str:
    """The option flag or argument name (``MODEL``) whose value is ``argv[i]``, for messages:
    click's own parser is run over the line (sub-commands too) without converting values."""
    token, cmd, ctx, rest = argv[i], cli, None, list(argv)
    try:
        while True:
            ctx = click.Context(cmd, info_name=cmd.name, parent=ctx, resilient_parsing=True)
            opts, args, _ = cmd.make_parser(ctx).parse_args(args=list(rest))
            for p in cmd.params:
                value = opts.get(p.name)
                if token in (value if isinstance(value, (list, tuple)) else [value]):
                    return max(p.opts, key=len) if isinstance(p, click.Option) else p.human_readable_name
            sub = cmd.get_command(ctx, args[0]) if isinstance(cmd, click.Group) and args else None
            if sub is None:
                break
            cmd, rest = sub, args[1:]
    except (click.ClickException, IndexError, TypeError):
        pass
    prev = argv[i - 1] if i else ""
    return prev if prev.startswith("-") else f"argument {i + 1}"


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
