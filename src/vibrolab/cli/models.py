"""``vibrolab models list | show NAME | export NAME`` and the shared MODEL loader for commands.

Other commands load their MODEL argument with::

    from vibrolab.cli.models import load_model_from_cli
    system = load_model_from_cli(model, set_items)     # file path or library name, --set k=v
"""

from __future__ import annotations

from contextlib import contextmanager

import click

from ._common import emit_json, emit_table, fmt, parse_set_options  # noqa: F401
from ._output import json_option

#: models larger than this show their matrices only when --matrices is given
MATRIX_LIMIT = 12
SET_HELP = 'Override a parameter, e.g. --set body.mass="300 kg" (repeatable; see `vibrolab models show MODEL`).'


def load_model_from_cli(model: str, set_items=(), **kwargs):
    """The System for a CLI MODEL argument (a model file or a library name) with ``--set
    NAME=VALUE`` overrides (values with units or SI numbers).  Bad input raises a
    VibrolabError (one line, exit 2) or click.BadParameter."""
    from ..exceptions import VibrolabWarning
    from ..io.model_file import load_model
    from ._output import collect_warnings

    overrides = parse_set_options(set_items)
    with collect_warnings(only=VibrolabWarning), _set_named():
        system = load_model(model, **overrides, **kwargs)
    return system


@contextmanager
def _set_named():
    """An unknown --set NAME is reported with the flag it came from."""
    from ..exceptions import VibrolabError

    try:
        yield
    except VibrolabError as exc:
        if "unknown parameter" in str(exc) and not str(exc).startswith("--set"):
            raise type(exc)(f"--set: {exc}") from None
        raise


def _resolved_spec(model: str, set_items=()):
    """(spec with every override applied, where) for export/show."""
    from ..io.model_file import apply_overrides, resolve_spec

    with _set_named():
        spec, where, rest = resolve_spec(model, **parse_set_options(set_items))
        if rest:
            spec = apply_overrides(spec, rest, where=where)
    return spec, where


def _build_echoing_warnings(spec, where):
    from ..exceptions import VibrolabWarning
    from ..io.model_file import build_system
    from ._output import collect_warnings

    with collect_warnings(only=VibrolabWarning):
        system = build_system(spec, where=where)
    return system


from ..model.parameters import parameter_unit  # noqa: E402,F401  (one implementation; kept importable here)


@click.group("models")
def models():
    """List, show and export the built-in model library (every model is also a TOML file)."""


@models.command("list")
@json_option("Machine-readable output.")
def list_(as_json):
    """The library models: name, number of dofs (default parameters) and a description."""
    from .. import library

    rows = library.list_models()
    if as_json:
        emit_json({"models": rows})
        return
    # descriptions read better left-aligned than emit_table's right-aligned columns
    w = max(len(r["name"]) for r in rows + [{"name": "name"}])
    click.echo(f"{'name'.ljust(w)}  dofs  description")
    click.echo(f"{'-' * w}  ----  {'-' * 11}")
    for r in rows:
        click.echo(f"{r['name'].ljust(w)}  {r['dofs']:>4}  {r['description']}")


@models.command("show")
@click.argument("model")
@click.option("--set", "set_items", multiple=True, metavar="NAME=VALUE", help=SET_HELP)
@json_option("Machine-readable output.")
@click.option("--matrices/--no-matrices", default=None,
              help=f"Print M, C and K (default: only for models of up to {MATRIX_LIMIT} dofs).")
def show(model, set_items, as_json, matrices):
    """Parameters (with units), dofs, elements and M, C, K of MODEL (a library name or a file).

    JSON keys: dofs, bases, parameters (name, value, unit), elements, metadata and, for
    models of up to 48 dofs or with --matrices, mass_matrix, damping_matrix,
    stiffness_matrix, base_stiffness, base_damping (SI)."""
    from .. import library

    spec, where = _resolved_spec(model, set_items)
    system = _build_echoing_warnings(spec, where)
    entry = library.get_entry(model) if model in library.names() else None
    params = [{"name": k, "value": v, "unit": parameter_unit(system, k)} for k, v in system.parameters.items()]
    dofs = [{"name": d, "kind": k, "unit": "m" if k == "translation" else "rad"}
            for d, k in zip(system.dofs, system.dof_kinds)]
    elements = []
    for e in system.elements:
        unit = parameter_unit(system, f"{e.name}.{'stiffness' if e.kind == 'spring' else 'damping'}")
        ends = list(e.ends) if all(e.ends) else None
        elements.append({"name": e.name, "kind": e.kind, "between": ends, "value": e.value, "unit": unit,
                         "torsional": e.torsional})
    if matrices is None:
        matrices = system.n_dof <= (4 * MATRIX_LIMIT if as_json else MATRIX_LIMIT)
    M, C, K = (system.dense(a) for a in ("mass_matrix", "damping_matrix", "stiffness_matrix")) if matrices \
        else (None, None, None)
    if as_json:
        out = {
            "name": model, "title": system.name, "dofs": dofs, "bases": list(system.bases),
            "parameters": params, "elements": elements,
            "metadata": dict(system.metadata),
        }
        if matrices:
            out.update({"mass_matrix": M, "damping_matrix": C, "stiffness_matrix": K,
                        "base_stiffness": system.base_stiffness, "base_damping": system.base_damping})
        if entry is not None:
            out["model_parameters"] = [{"name": k, "default": p.default, "dimension": p.dimension,
                                        "description": p.description} for k, p in entry.params.items()]
            out["source"] = entry.source
        emit_json(out)
        return
    click.echo(f"{system.name or model}  ({where})")
    desc = system.metadata.get("description")
    if desc:
        click.echo(desc)
    if entry is not None:
        click.echo(f"source: {entry.source}")
    click.echo("")
    emit_table([(d["name"], d["kind"], d["unit"]) for d in dofs], ["dof", "kind", "unit"])
    if system.bases:
        click.echo(f"\nbase inputs: {', '.join(system.bases)}")
    click.echo("")
    emit_table([(e["name"], e["kind"] + (" (torsional)" if e["torsional"] else ""),
                 "–".join(e["between"]) if e["between"] else "(coefficients)", fmt(e["value"], e["unit"]))
                for e in elements], ["element", "kind", "between", "value"])
    click.echo("")
    emit_table([(p["name"], fmt(p["value"], p["unit"])) for p in params], ["parameter (--set NAME=VALUE)", "value"])
    if entry is not None and entry.params:
        click.echo("")
        emit_table([(k, fmt(p.default) if p.dimension not in ("integer", "boolean") else str(p.default),
                     p.dimension, p.description) for k, p in entry.params.items()],
                   ["model parameter (--set)", "default (SI)", "dimension", "description"])
    if matrices:
        for title, A in (("M", M), ("C", C), ("K", K)):
            click.echo(f"\n{title} (SI)")
            emit_table([[d] + [fmt(float(x)) for x in row] for d, row in zip(system.dofs, A)], [""] + list(system.dofs))


@models.command("export")
@click.argument("model")
@click.option("-o", "--output", "output", type=click.Path(dir_okay=False), default=None,
              help="Write to FILE (atomically) instead of standard output.")
@click.option("--set", "set_items", multiple=True, metavar="NAME=VALUE", help=SET_HELP)
def export(model, output, set_items):
    """Write MODEL (a library name or a file, with --set overrides) as a TOML model file."""
    from ..io.model_file import save_model

    spec, where = _resolved_spec(model, set_items)
    _build_echoing_warnings(spec, where)  # validate before writing anything
    text = save_model(spec, output)
    if output is None:
        click.echo(text, nl=False)
    else:
        click.echo(f"wrote {output}", err=True)
