"""Road specs: ``iso8608:C[,convention=upper,width=1.5m,spacing=5cm]``,
``bump:height=0.05m,length=0.5m[,shape=rectangular,start=5m]``, ``pothole:depth=0.05m,length=0.5m``,
``sine:amplitude=0.01m,wavelength=5m``, ``speed-bump[:height=75mm,length=3.7m,profile=flat]``,
``step:height=0.05m[,position=5m]`` or a CSV file (distance m, height m)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..exceptions import ParameterError, SignalError
from ._tokens import key_values, no_more, split_kind

ROAD_KINDS = ("iso8608", "iso", "bump", "pothole", "sine", "speed-bump", "step")


@dataclass(frozen=True)
class ISORoadSpec:
    """The random-road part of a spec: class letter and options (SI)."""

    road_class: str
    convention: str = "geometric_mean"
    track_width: float | None = None
    spacing: float | None = None


def parse_iso_road(spec: str, *, where: str = "road") -> ISORoadSpec | None:
    """The ISO 8608 class and options of a road spec, or None when it is not ``iso8608:…``
    (batch runs group results by class with this instead of re-splitting the string)."""
    from ..units import parse_quantity
    from ..vehicle.road import iso8608_class_value

    kind, rest = split_kind(spec)
    if kind not in ("iso8608", "iso"):
        return None
    head, _, opts = rest.partition(",")
    items = key_values(opts, where=f"{where} iso8608")
    kwargs = {}
    if "convention" in items:
        kwargs["convention"] = items.pop("convention").replace("-", "_")
    if "width" in items or "track_width" in items:
        kwargs["track_width"] = parse_quantity(items.pop("width", items.pop("track_width", None)), "length",
                                               name=f"{where} width")
    if "spacing" in items:
        kwargs["spacing"] = parse_quantity(items.pop("spacing"), "length", name=f"{where} spacing")
    no_more(items, f"{where} iso8608")
    iso = ISORoadSpec(head.strip().upper() or "C", **kwargs)
    iso8608_class_value(iso.road_class, iso.convention)  # refuses an unknown class or convention
    return iso


def parse_road(spec: str, *, seed=None, length: float | None = None, where: str = "road"):
    """A road from a spec string.

    Parameters
    ----------
    spec : str
        ``iso8608:C[,convention=upper,width=1.5m,spacing=5cm]``,
        ``bump:height=0.05m,length=0.5m[,shape=rectangular,start=5m]``,
        ``pothole:depth=0.05m,length=0.5m``, ``sine:amplitude=0.01m,wavelength=5m``,
        ``speed-bump[:height=75mm,length=3.7m,profile=flat]``, ``step:height=0.05m[,position=5m]``
        or the path of a CSV file (distance m, height m).
    seed : int, optional
        Seed of a random (ISO 8608) road.
    length : float, optional
        Length of a random road, m.
    where : str, optional
        The field named in errors (the CLI passes its flag).

    Returns
    -------
    Road
        A :class:`~vibrolab.vehicle.road.BumpRoad`, :class:`SineRoad`,
        :class:`~vibrolab.vehicle.road.ProfileRoad`, ... (``road.height(x)`` in m).

    Raises
    ------
    ParameterError
        An empty or unknown spec, or a missing field.
    SignalError
        A CSV file that does not exist or cannot be read.

    Notes
    -----
    An ISO 8608 road of class C has Gd(n) = Gd(n0) (n/n0)⁻², n0 = 0.1 cycles/m, with the
    class's geometric mean Gd(n0) = 256·10⁻⁶ m³ (ISO 8608; Múčka, *J. Test. Eval.* 46 (2018);
    REFERENCE §5.1, the means flagged unconfirmed there), so its variance over 0.01–10
    cycles/m is ∫ Gd dn = 256·10⁻⁶ · 0.1² · (1/0.01 − 1/10) m²; the synthesised profile
    has exactly that variance over one period (see :func:`iso8608_road`).

    Examples
    --------
    >>> import vibrolab as vl
    >>> bump = vl.parse_road("bump:height=0.05m,length=0.5m")
    >>> float(bump.height(5.25))          # the top of a cosine bump starting at 5 m
    0.05
    >>> road = vl.parse_road("iso8608:C", seed=1)
    >>> round(float(road.heights.std()), 6), round((256e-6 * 0.01 * 99.9) ** 0.5, 6)
    (0.015992, 0.015992)
    """
    from ..units import parse_quantity
    from ..vehicle import road as rd

    text = str(spec).strip()
    if not text:
        raise ParameterError(f"{where}: empty road specification")
    kind, rest = split_kind(text)
    if kind not in ROAD_KINDS:
        p = Path(text)
        if p.suffix.lower() == ".csv" or p.exists():
            if not p.exists():
                raise SignalError(f"{where}: file {text!r} not found")
            return rd.read_road_csv(p)
        raise ParameterError(f"{where}: unknown road {kind!r}; use iso8608:C, bump:..., pothole:..., sine:..., "
                             "speed-bump, step:... or a CSV file")
    iso = parse_iso_road(text, where=where)
    if iso is not None:
        kwargs = {k: v for k, v in (("track_width", iso.track_width), ("spacing", iso.spacing)) if v is not None}
        return rd.iso8608_road(iso.road_class, length=length or 1000.0, seed=seed, convention=iso.convention, **kwargs)
    items = key_values(rest, where=f"{where} {kind}")

    def q(key, default=None, dim="length"):
        if key not in items:
            if default is None:
                raise ParameterError(f"{where} {kind}: missing {key}=… (e.g. {kind}:{key}=0.05m)")
            return default
        return parse_quantity(items.pop(key), dim, name=f"{where} {kind} {key}")

    if kind == "sine":
        args = (q("amplitude"), q("wavelength"))
        make = lambda: rd.SineRoad(*args)  # noqa: E731
    elif kind == "bump":
        args = (q("height"), q("length"), q("start", 5.0), items.pop("shape", "cosine"))
        make = lambda: rd.bump(args[0], args[1], shape=args[3], start=args[2])  # noqa: E731
    elif kind == "pothole":
        args = (q("depth") if "depth" in items else abs(q("height")), q("length"), q("start", 5.0),
                items.pop("shape", "cosine"))
        make = lambda: rd.pothole(args[0], args[1], shape=args[3], start=args[2])  # noqa: E731
    elif kind == "speed-bump":
        args = (q("height", 0.075), q("length", 3.7), q("start", 5.0), q("ramp", 1.0), items.pop("profile", "round"))
        make = lambda: rd.speed_bump(args[0], args[1], profile=args[4], start=args[2], ramp_length=args[3])  # noqa: E731
    else:
        args = (q("height"), q("position", 5.0))
        make = lambda: rd.StepRoad(*args)  # noqa: E731
    no_more(items, f"{where} {kind}")
    return make()
