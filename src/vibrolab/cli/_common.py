"""Shared CLI pieces: unit-aware option types, JSON and table output, --set overrides."""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Mapping, Sequence

import click

from .._text import fmt, text_table  # noqa: F401  (fmt: re-exported for the commands)
from ..exceptions import UnitError
from ..units import parse_quantity


class Quantity(click.ParamType):
    """A click option that takes a number or a string with units, returned in SI.

    ``require_unit=True`` refuses bare numbers (frequencies and speeds on the CLI).
    """

    name = "quantity"

    def __init__(self, dimension: str, require_unit: bool = False):
        self.dimension = dimension
        self.require_unit = require_unit

    def convert(self, value, param, ctx):
        if isinstance(value, float):
            return value
        opt = param.opts[0] if param is not None and param.opts else "value"
        try:
            return parse_quantity(value, self.dimension, name=opt, require_unit=self.require_unit)
        except UnitError as exc:
            self.fail(str(exc).removeprefix(f"{opt}: "), param, ctx)


def quantity_option(*decls, dimension: str, require_unit: bool = False, **kwargs):
    """``@quantity_option("--stiffness", dimension="stiffness", help=...)``."""
    return click.option(*decls, type=Quantity(dimension, require_unit), **kwargs)


def jsonable(obj):
    """Convert numpy scalars/arrays and non-finite floats (→ None) for JSON output."""
    try:
        import numpy as np
    except ImportError:  # pragma: no cover
        np = None
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        if all(type(v) is float for v in obj):  # a numeric column (an FRF, a spectrum): no recursion
            return list(obj) if all(map(math.isfinite, obj)) else [v if math.isfinite(v) else None for v in obj]
        return [jsonable(v) for v in obj]
    if np is not None:
        if isinstance(obj, np.ndarray):
            return jsonable(obj.tolist())
        if isinstance(obj, np.generic):
            obj = obj.item()
    if hasattr(obj, "tolist") and isinstance(obj, (Mapping, Sequence)) and not isinstance(obj, str):
        # a frame's beams and nodes (model/frame_records.py)
        return jsonable(obj.tolist())
    if isinstance(obj, complex):
        return {"real": jsonable(obj.real), "imag": jsonable(obj.imag)}
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def emit_json(obj) -> None:
    """Print one JSON object (strict JSON: NaN/inf become null)."""
    click.echo(dumps_indented(jsonable(obj)))


_SCALARS = (float, int, type(None))


def dumps_indented(obj, indent: str = "") -> str:
    """``json.dumps(obj, indent=2, allow_nan=False)``, byte for byte, for the output of
    :func:`jsonable`, but a list of plain numbers is encoded by the C encoder in one call and
    then broken into lines (the indenting encoder is pure Python: 1.9 million FRF values took
    5.5 s).  Numbers and null contain no ", ", so the split is exact."""
    inner = indent + "  "
    if isinstance(obj, dict) and obj:
        items = (inner + json.dumps(str(k)) + ": " + dumps_indented(v, inner) for k, v in obj.items())
        return "{\n" + ",\n".join(items) + "\n" + indent + "}"
    if isinstance(obj, (list, tuple)) and obj:
        if all(type(v) in _SCALARS for v in obj):
            flat = json.dumps(list(obj), allow_nan=False)[1:-1].replace(", ", ",\n" + inner)
            return "[\n" + inner + flat + "\n" + indent + "]"
        return "[\n" + ",\n".join(inner + dumps_indented(v, inner) for v in obj) + "\n" + indent + "]"
    return json.dumps(obj, allow_nan=False)


def emit_table(rows, headers=None, *, file=None) -> None:
    """Print an aligned plain-text table (:func:`vibrolab._text.text_table`); ``rows`` are
    sequences of already formatted cells."""
    text = text_table(rows, headers)
    if text:
        click.echo(text, file=file or sys.stdout)


def parse_set_options(items) -> dict[str, str]:
    """``--set body.mass="300 kg"`` pairs → {"body.mass": "300 kg"}."""
    out = {}
    for item in items or ():
        if "=" not in item:
            raise click.BadParameter(f"expected NAME=VALUE, got {item!r}", param_hint="--set")
        k, v = item.split("=", 1)
        k, v = k.strip(), v.strip().strip('"').strip("'")
        if k in out:  # the last one silently winning hides a typo, as in key=value specs
            raise click.BadParameter(f"{k!r} given twice ({out[k]!r} and {v!r})", param_hint="--set")
        out[k] = v
    return out
