"""Excitation ``SPEC`` strings (CLI ``--force DOF=SPEC``/``--base NAME=SPEC``, batch
``options.forces``), read into the shapes of :mod:`vibrolab.analysis.excitation`::

    harmonic:amplitude=100N,frequency=5Hz[,phase=90deg][,offset=0N]   A sin(ωt + φ) + offset
    step:100N[,start=0.1s]                          A for t ≥ start
    ramp:amplitude=1kN,duration=0.5s[,start=0]      0 → A linearly over duration, then A
    rect:amplitude=50N,duration=20ms[,start=0]      rectangular pulse
    half-sine:amplitude=50N,duration=20ms[,start=0] A sin(π (t−start)/duration) on the pulse
    impulse:impulse=2N*s[,start=0]                  area-preserving one-sample pulse
    sweep:amplitude=10N,start_frequency=1Hz,end_frequency=50Hz[,duration=10s][,law=log]
    random:psd=4N**2/Hz,seed=1[,low=1Hz][,high=100Hz]   band-limited Gaussian noise
    random:rms=10N,seed=1[,low=..][,high=..]
    file:force.csv[,column=name]                   time,value columns (or values at dt)

A base SPEC is a displacement; prefix ``acceleration:`` for a base acceleration.  Errors name
the field given as ``where`` (the CLI passes its flag, batch the file and key).
"""

from __future__ import annotations

import math

import numpy as np

from ..analysis.excitation import (BaseAcceleration, HalfSinePulse, Harmonic, Impulse, RandomPSD, Ramp,
                                   RectangularPulse, Step, Sweep, _ValuesAtSamples, read_samples, resolve_duration)
from ..exceptions import ParameterError, SignalError, UnitError
from ..units import parse_quantity
from ._tokens import key_values

_KINDS = {
    "harmonic": "harmonic", "sine": "harmonic", "sin": "harmonic",
    "step": "step", "constant": "step",
    "ramp": "ramp",
    "rect": "rect", "rectangular": "rect", "pulse": "rect",
    "half-sine": "halfsine", "halfsine": "halfsine", "half_sine": "halfsine",
    "impulse": "impulse",
    "sweep": "sweep", "chirp": "sweep",
    "random": "random", "noise": "random",
    "file": "file",
}

_ALLOWED = {
    "harmonic": ("amplitude", "frequency", "phase", "offset"),
    "step": ("amplitude", "start"),
    "ramp": ("amplitude", "duration", "start"),
    "rect": ("amplitude", "duration", "start"),
    "halfsine": ("amplitude", "duration", "start"),
    "impulse": ("impulse", "start"),
    "sweep": ("amplitude", "start_frequency", "end_frequency", "duration", "law", "start"),
    "random": ("psd", "rms", "seed", "low", "high"),
    "file": ("path", "column"),
}
_POSITIONAL = {"harmonic": "amplitude", "step": "amplitude", "ramp": "amplitude", "rect": "amplitude",
               "halfsine": "amplitude", "impulse": "impulse", "sweep": "amplitude", "random": "psd", "file": "path"}
_ALIASES = {"f": "frequency", "f0": "start_frequency", "f1": "end_frequency", "a": "amplitude",
            "t0": "start", "delay": "start", "width": "duration", "f_low": "low", "f_high": "high", "method": "law"}

_PSD_UNIT = {"force": "N**2/Hz", "moment": "(N*m)**2/Hz", "length": "m**2/Hz", "acceleration": "m**2/s**4/Hz", "angle": "rad**2/Hz"}
_IMPULSE_UNIT = {"force": "N*s", "moment": "N*m*s", "length": "m*s", "acceleration": "m/s", "angle": "rad*s"}


def _convert(text, unit, label):
    """A bare number, or a quantity string converted to ``unit`` with pint."""
    try:
        return float(text)
    except ValueError:
        pass
    from ..units import registry

    import pint

    try:
        q = registry().Quantity(text)
        return float(q.to(unit).magnitude)
    except (pint.errors.DimensionalityError, pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError, Exception):
        raise UnitError(f"{label}: cannot read {text!r} as {unit}") from None


def parse_spec(spec: str, quantity: str = "force", *, where: str = "force"):
    """Parse an excitation SPEC string into an excitation shape.

    Parameters
    ----------
    spec : str
        One of ``harmonic:amplitude=100N,frequency=5Hz[,phase=90deg][,offset=0N]``,
        ``step:100N[,start=0.1s]``, ``ramp:amplitude=1kN,duration=0.5s[,start=0]``,
        ``rect:amplitude=50N,duration=20ms``, ``half-sine:amplitude=50N,duration=20ms``,
        ``impulse:impulse=2N*s``,
        ``sweep:amplitude=10N,start_frequency=1Hz,end_frequency=50Hz[,duration=10s][,law=log]``,
        ``random:psd=4N**2/Hz,seed=1[,low=1Hz][,high=100Hz]`` (or ``rms=10N``),
        ``file:force.csv[,column=name]``.  A base SPEC may start with ``acceleration:``.
    quantity : str, optional
        The dimension of the amplitude: ``"force"``, ``"moment"``, ``"length"`` (base
        displacement) or ``"acceleration"``.
    where : str, optional
        The field named in errors (the CLI passes its flag, batch the file and key).

    Returns
    -------
    Excitation or BaseAcceleration
        :class:`Harmonic`, :class:`Step`, :class:`Ramp`, :class:`RectangularPulse`,
        :class:`HalfSinePulse`, :class:`Impulse`, :class:`Sweep`, :class:`RandomPSD` or
        :class:`Sampled`, in SI units (frequencies in rad/s); :class:`BaseAcceleration` for
        an ``acceleration:`` SPEC.

    Raises
    ------
    SignalError
        An empty SPEC, an unknown shape, a missing or unknown field.
    UnitError
        An amplitude or time with the wrong unit.

    Examples
    --------
    >>> import vibrolab as vl
    >>> h = vl.parse_excitation("harmonic:amplitude=100N,frequency=5Hz")
    >>> type(h).__name__, h.amplitude, round(h.frequency, 4)      # 5 Hz = 10π rad/s
    ('Harmonic', 100.0, 31.4159)
    >>> vl.parse_excitation("step:2kN,start=0.1s")
    Step(amplitude=2000.0, start=0.1)
    """
    if not isinstance(spec, str) or not spec.strip():
        raise SignalError(f"{where}: empty SPEC")
    text = spec.strip()
    if quantity == "length" and text.lower().startswith(("acceleration:", "accel:")):
        inner = text.split(":", 1)[1]
        return BaseAcceleration(parse_spec(inner, "acceleration", where=where))
    kind_raw, _, rest = text.partition(":")
    kind = _KINDS.get(kind_raw.strip().lower())
    if kind is None:
        if not rest:  # a bare value: a constant from t = 0
            return Step(parse_quantity(text, quantity, name=where))
        raise SignalError(f"{where}: unknown shape {kind_raw!r} in {spec!r}; use one of {sorted(set(_KINDS.values()))}")
    items = [s for s in (rest.split(",") if kind != "file" else _split_file(rest)) if s.strip()]
    args = key_values(items, where=f"{where}: {kind}", positional=_POSITIONAL[kind], aliases=_ALIASES,
                      allowed=_ALLOWED[kind], error=SignalError, normalise_dash=False)
    label = lambda k: f"{where} {kind}:{k}"  # noqa: E731

    def q(k, default=None, dimension=None, require_unit=False):
        if k not in args:
            if default is None:
                raise SignalError(f"{where}: {kind} needs {k}=..., got {spec!r}")
            return default
        return parse_quantity(args[k], dimension or quantity, name=label(k), require_unit=require_unit)

    def positive(k, v):
        if not v > 0:
            raise ParameterError(f"{label(k)}: must be positive, got {v:g}")
        return v

    if kind == "harmonic":
        return Harmonic(q("amplitude"), positive("frequency", q("frequency", dimension="angular_frequency", require_unit=True)),
                        q("phase", 0.0, "angle"), q("offset", 0.0))
    if kind == "step":
        return Step(q("amplitude"), q("start", 0.0, "time"))
    if kind in ("ramp", "rect", "halfsine"):
        cls = {"ramp": Ramp, "rect": RectangularPulse, "halfsine": HalfSinePulse}[kind]
        return cls(q("amplitude"), positive("duration", q("duration", dimension="time")), q("start", 0.0, "time"))
    if kind == "impulse":
        if "impulse" not in args:
            raise SignalError(f"{where}: impulse needs impulse=..., e.g. impulse:2N*s")
        return Impulse(_convert(args["impulse"], _IMPULSE_UNIT.get(quantity, "N*s"), label("impulse")), q("start", 0.0, "time"))
    if kind == "sweep":
        law = args.get("law", "linear").lower()
        if law not in ("linear", "log"):
            raise SignalError(f"{label('law')}: must be 'linear' or 'log', got {law!r}")
        w0 = positive("start_frequency", q("start_frequency", dimension="angular_frequency", require_unit=True))
        w1 = positive("end_frequency", q("end_frequency", dimension="angular_frequency", require_unit=True))
        dur = q("duration", math.nan, "time") if "duration" in args else math.nan
        return Sweep(q("amplitude"), w0, w1, dur, law, q("start", 0.0, "time"))
    if kind == "random":
        seed = args.get("seed")
        try:
            seed = None if seed is None else int(seed)
        except ValueError:
            raise SignalError(f"{label('seed')}: must be an integer, got {seed!r}") from None
        low = q("low", 0.0, "frequency", require_unit=True) if "low" in args else 0.0
        high = q("high", 0.0, "frequency", require_unit=True) if "high" in args else None
        if ("psd" in args) == ("rms" in args):
            raise SignalError(f"{where}: random needs exactly one of psd=... or rms=..., got {spec!r}")
        if "psd" in args:
            psd = _convert(args["psd"], _PSD_UNIT.get(quantity, "N**2/Hz"), label("psd"))
            if psd < 0:
                raise ParameterError(f"{label('psd')}: must be non-negative, got {psd:g}")
            return RandomPSD(psd=psd, seed=seed, low=low, high=high)
        return RandomPSD(rms=positive("rms", q("rms")), seed=seed, low=low, high=high)
    # file
    path = args.get("path")
    if not path:
        raise SignalError(f"{where}: file needs a path, e.g. file:force.csv")
    s = read_samples(path, args.get("column"), where=where)
    if s.time.size == 0 or np.isnan(s.time).all():
        return _ValuesAtSamples(s.values, f"{where} {path}")
    return s




def _split_file(rest: str):
    """file:PATH[,column=NAME] — a path may itself contain commas only if quoted."""
    if ",column=" in rest:
        p, c = rest.split(",column=", 1)
        return [p, f"column={c}"]
    return [rest]


def parse_excitation(spec, t, *, where: str = "excitation", quantity: str | None = None):
    """A SPEC (or a plain number) sampled on the time axis ``t`` — for callers that want
    arrays (batch tasks).  ``quantity`` as in :func:`parse_spec`; when None, force, then
    length, then acceleration units are tried.  A base ``acceleration:`` SPEC returns
    ``{"acceleration": array}`` as ``simulate`` takes it."""
    t = np.asarray(t, float)
    if isinstance(spec, (int, float)) and not isinstance(spec, bool):
        return np.full(t.shape, float(spec))
    if quantity is None and str(spec).strip().lower().startswith(("acceleration:", "accel:")):
        quantity = "length"
    if quantity is None:
        last = None
        for q in ("force", "length", "acceleration", "moment"):
            try:
                shape = parse_spec(str(spec), q, where=where)
                break
            except UnitError as exc:
                last = exc
        else:
            raise last
    else:
        shape = parse_spec(str(spec), quantity, where=where)
    duration = float(t[-1]) if t.size else 0.0
    shape = resolve_duration(shape, duration)
    if isinstance(shape, BaseAcceleration):
        return {"acceleration": np.asarray(shape.shape(t), float)}
    return np.asarray(shape(t), float)
