"""The CLI's one way out: ``--json`` declared once, warnings through the hook of ``cli/main.py``,
figures through :func:`vibrolab.plotting.save_figure`, results through :func:`emit`."""

from __future__ import annotations

import warnings
from contextlib import contextmanager

import click

from ._common import emit_json

JSON_HELP = "Print one JSON object (SI units, unit-suffixed keys)."
#: Set by ``cli/main.py`` for ``--debug``: warnings then say where they were raised.
DEBUG = False


def show_warning(message, category, filename, lineno, file=None, line=None):
    """The one warning printer (``cli/main.py`` installs it as ``warnings.showwarning``):
    library caveats reach the user as one line each, like errors."""
    text = " ".join(str(message).split())
    click.echo(f"warning: {text}", err=True)
    if DEBUG:
        click.echo(f"  ({category.__name__} at {filename}:{lineno})", err=True)


def json_option(help: str = JSON_HELP):
    """``@json_option()``: the ``--json`` flag, passed to the command as ``as_json``."""
    return click.option("--json", "as_json", is_flag=True, help=help)


@contextmanager
def collect_warnings(only=None):
    """Record the warnings raised inside the block and show each distinct message once with
    :func:`show_warning`, the hook ``cli/main.py`` installs.
    Yields a list that holds the shown messages afterwards (for a JSON ``warnings`` key).
    With ``only`` (e.g. VibrolabWarning) other categories are re-issued to the normal filters."""
    shown: list[str] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            yield shown
        finally:
            records = list(caught)
    for w in records:
        msg = str(w.message)
        if only is not None and not issubclass(w.category, only):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
            continue
        if msg in shown:
            continue
        shown.append(msg)
        show_warning(w.message, w.category, w.filename, w.lineno)


def save_plot(fig_or_ax, path) -> None:
    """Write a PNG with the one writer, and free the figure."""
    from ..plotting import save_figure

    save_figure(fig_or_ax, path)
    fig = getattr(fig_or_ax, "figure", fig_or_ax)
    try:
        import matplotlib.pyplot as plt

        plt.close(fig)
    except Exception:  # noqa: BLE001 - a figure not managed by pyplot: nothing to close
        pass


def emit(result, *, json: bool = False, plot=None, report=None, report_builder=None, extra: dict | None = None,
         text=None) -> dict | None:
    """Write ``result``'s figure to ``plot`` (PNG) and its report to ``report`` (HTML, built by
    ``report_builder(result, figure)``), then print either its ``to_dict()`` (+ ``extra``) as
    JSON or ``text`` (a string, a callable returning one, or ``result.summary()``).  Returns the
    JSON dict when printed."""
    fig = None
    if plot or report:
        fig = result.plot()
        fig = getattr(fig, "figure", fig) if not hasattr(fig, "savefig") else fig
    if report:
        report_builder(result, fig).write_html(report)
    if plot:
        save_plot(fig, plot)
    if json:
        d = result.to_dict()
        d.update(extra or {})
        emit_json(d)
        return d
    body = text() if callable(text) else (text if text is not None else result.summary())
    if body:
        click.echo(body)
    return None


def reports_fields(flags: dict[str, str]):
    """Decorator (under the click ones): run the command inside :func:`cli_fields` ``(flags)``."""
    import functools

    def decorate(fn):
        @functools.wraps(fn)
        def run(*args, **kwargs):
            with cli_fields(flags):
                return fn(*args, **kwargs)

        return run

    return decorate


@contextmanager
def cli_fields(flags: dict[str, str]):
    """Re-raise a library error whose message starts with a field name (``"vary speed: …"``)
    with the CLI's flag for it (``"--vary speed: …"``): the library names fields, the CLI adds
    its flags when it reports."""
    from ..exceptions import VibrolabError

    try:
        yield
    except VibrolabError as exc:
        msg = str(exc)
        for field_name, flag in flags.items():
            rest = msg[len(field_name):]
            nxt = rest[:1]
            if msg.startswith(field_name) and (nxt == "" or not (nxt.isalnum() or nxt in ("_", "."))):
                raise type(exc)(flag + rest) from None
        raise
