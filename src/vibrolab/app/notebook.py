"""``vibrolab.explore(model)``: the workbench's views in a Jupyter notebook (ipywidgets).

One slider per model parameter (log scale for stiffness and damping, as on the page); every
change recomputes with :func:`vibrolab.app.compute.compute_view` — the same numbers the
browser workbench shows — and redraws the modes table, the FRF and the time response with
matplotlib.  Needs the optional ``notebook`` extra (``pip install 'vibrolab[notebook]'``).
"""

from __future__ import annotations

from ..exceptions import VibrolabError
from .compute import ModelChoice, compute_view


def explore(model="quarter-car-2dof", *, params=None):
    """An interactive workbench (ipywidgets) for a model in a Jupyter notebook.

    Sliders for the model's parameters; the modes, FRF and time response update as they move.

    Parameters
    ----------
    model : str or System, optional
        A library name, a model file path or a System (default ``"quarter-car-2dof"``).
    params : dict, optional
        Starting parameter values (SI numbers or strings with units).

    Returns
    -------
    ipywidgets.VBox
        The widget: display it, or let the notebook show the last expression.

    Raises
    ------
    VibrolabError
        ipywidgets is not installed (``pip install 'vibrolab[notebook]'``).
    ModelError
        An unknown model.

    Examples
    --------
    Outside a notebook the widget is built all the same (the mode table it prints is hidden
    here); the quarter car's first mode is at 1.225 Hz, as :func:`modal_analysis` gives.

    >>> import contextlib, io
    >>> import vibrolab as vl
    >>> with contextlib.redirect_stdout(io.StringIO()) as shown:
    ...     box = vl.explore("quarter-car-2dof")
    >>> type(box).__name__, "1.225" in shown.getvalue()
    ('VBox', True)
    >>> round(float(vl.modal_analysis(vl.load_model("quarter-car-2dof")).natural_frequencies_hz[0]), 3)
    1.225
    """
    try:
        import ipywidgets as w
    except ImportError:
        raise VibrolabError("explore() needs ipywidgets: pip install 'vibrolab[notebook]'") from None
    from ..model.system import System

    if isinstance(model, System):
        from ..io.model_file import spec_from_system

        ref, key = spec_from_system(model), model.name or "model"
    else:
        ref, key = str(model), str(model)
    catalogue = {key: ModelChoice(key, ref, key)}
    state = {"model": key, "params": dict(params or {})}
    first = compute_view(catalogue, state)
    sliders = []
    for p in first["parameters"]:
        if p["log"]:
            s = w.FloatLogSlider(value=p["value"], base=10, min=_log10(p["min"]), max=_log10(p["max"]), step=0.01)
        else:
            s = w.FloatSlider(value=p["value"], min=p["min"], max=p["max"], step=(p["max"] - p["min"]) / 200)
        s.description = p["name"]
        s.style = {"description_width": "12em"}
        s.layout = w.Layout(width="32em")
        sliders.append(s)
    out = w.Output()

    def redraw(*_):
        state["params"] = {s.description: s.value for s in sliders}
        view = compute_view(catalogue, state)
        out.clear_output(wait=True)
        with out:
            _draw(view)

    for s in sliders:
        s.observe(redraw, names="value")
    redraw()
    return w.VBox([w.HTML(f"<b>{_escape(first['model']['title'])}</b>"), *sliders, out])


def _log10(x: float) -> float:
    import math

    return math.log10(x)


def _escape(text: str) -> str:
    import html

    return html.escape(str(text))


def _draw(view) -> None:
    import matplotlib.pyplot as plt

    fn, zeta = view["modes"]["natural_frequencies_hz"], view["modes"]["damping_ratios"]
    print("mode  f_n [Hz]       ζ")
    for j, (f, z) in enumerate(zip(fn, zeta), 1):
        print(f"{j:4d}  {f:8.4g}  {z:6.4g}")
    for k, v in view["errors"].items():
        print(f"error: {v}")
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.4))
    frf, tr = view.get("frf"), view.get("time")
    if frf:
        axes[0].loglog(frf["frequency_hz"], frf["magnitude"])
        for f in frf["resonances_hz"]:
            axes[0].axvline(f, color="C3", ls="--", lw=0.8)
        axes[0].set(xlabel="frequency [Hz]", ylabel=f"|H| [{frf['unit']}]", title=f"{frf['output']} / {frf['input']}")
    if tr and tr["time_s"]:
        for name, y in tr["series"].items():
            axes[1].plot(tr["time_s"], y, label=name)
        axes[1].set(xlabel="time [s]", ylabel=tr["ylabel"], title=tr["description"])
        axes[1].legend(fontsize=8)
    fig.tight_layout()
    plt.show()
