"""Shared docstring fragments: one copy of a parameter's description, used by every function
that takes that parameter (the idea of scipy's ``scipy._lib.doccer``).

A docstring names a fragment on a line of its own, ``%(signal_x)s``, indented as the text it
stands for; :func:`fill_doc` replaces it at import, so ``help()``, Sphinx and doctest all see the
full text.  Add a fragment only when two or more docstrings would repeat it word for word.
"""

from __future__ import annotations

import re

FRAGMENTS: dict[str, str] = {
    "signal_x": """x : Signal or array_like
    A :class:`Signal`, or samples (n,) or (n_channels, n) with ``fs``.""",
    "signal_fs": """fs : float, optional
    Sampling rate, Hz (needed for an array).""",
    "signal_detrend": """detrend : str or bool, optional
    ``"constant"``, ``"linear"`` or False.""",
    "signal_channels_units": """channels, units : optional
    Names and units for an array.""",
    "signal_window": """window : str, optional
    Segment window (default Hann).""",
    "frf_parameters": """Parameters
----------
frf : FRFEstimate or array_like
    An FRF estimate (:func:`estimate_frf`), or complex FRF values (n_f,) or
    (n_outputs, n_f) with ``frequency_hz``.
frequency_hz : (n_f,) array_like, optional
    Hz, for an array ``frf``.""",
    "frf_near_hz": """near_hz : float, optional
    Approximate resonance, Hz (default: the largest peak in the band).""",
    "modal_receptance_example": """>>> import numpy as np
>>> import vibrolab as vl
>>> f = np.linspace(1.0, 20.0, 2000)
>>> w = 2 * np.pi * f
>>> def receptance(fn, zeta):      # 1/(k − mω² + icω) of a unit-mass mode
...     wn = 2 * np.pi * fn
...     return 1 / (wn ** 2 - w ** 2 + 2j * zeta * wn * w)""",
    "rotor_pinned_shaft_example": """>>> import math
>>> import vibrolab as vl
>>> from vibrolab.rotor.model import Bearing, ShaftElement
>>> L, d, n = 1.0, 0.02, 20                       # a 1 m, 20 mm steel shaft in 20 elements
>>> shaft = [ShaftElement(L / n, d, shear=False, rotary_inertia=False) for _ in range(n)]
>>> rotor = vl.Rotor(shaft, bearings=(Bearing(0, kxx=1e12), Bearing(n, kxx=1e12)))   # pinned ends
>>> EI, rhoA = 211e9 * math.pi * d ** 4 / 64, 7810.0 * math.pi * d ** 2 / 4""",
    "modal_fit_returns": """Returns
-------
ModalFit
    ``natural_frequencies_hz``, ``damping_ratios``, ``poles`` (1/s), ``residues``
    (n_outputs, n_modes), ``synthesize(f)``, ``plot()``.""",
}

_PLACEHOLDER = re.compile(r"^(?P<indent>[ \t]*)%\((?P<name>\w+)\)s[ \t]*$", re.M)


def fill_doc(obj=None, /, **extra):
    """Decorator: replace each ``%(name)s`` line of ``obj.__doc__`` by its fragment.

    ``extra`` adds fragments for one module (``@fill_doc(rotor=ROTOR_DOC)``); a fragment may name
    other fragments on lines of their own (expanded in turn).  An unknown name
    raises KeyError at import, so a typo cannot reach the docs.  Docstrings stripped by
    ``python -OO`` are left as they are.
    """
    fragments = {**FRAGMENTS, **extra}

    def fill(target):
        doc = target.__doc__
        if doc:
            target.__doc__ = _expand(doc, fragments)
        return target

    return fill(obj) if obj is not None else fill


def _expand(text: str, fragments: dict[str, str], depth: int = 0) -> str:
    """``text`` with every placeholder line replaced; a fragment may itself hold placeholders."""
    if depth > 8:
        raise RecursionError("fill_doc: fragments nest more than 8 deep (a fragment names itself?)")
    return _PLACEHOLDER.sub(lambda m: _indent(_expand(fragments[m["name"]], fragments, depth + 1), m["indent"]),
                            text)


def _indent(text: str, indent: str) -> str:
    return "\n".join(indent + line if line else line for line in text.splitlines())
