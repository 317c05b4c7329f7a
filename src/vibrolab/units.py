"""Units at the edges: parse ``"20 kN/m"``, ``"1800 rpm"``, ``"0.3126 in"`` into SI floats.

The library works in SI throughout.  Strings with units come from model files and CLI flags
and are converted here, once, against the dimension the field expects, so that ``"4 kg"``
given for a stiffness is an error that names the field.

pint (https://pint.readthedocs.io) does the unit algebra; it is imported only when a string
actually carries a unit, which keeps ``vibrolab --help`` and plain-number calls fast.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache

from .exceptions import UnitError

#: Expected dimension name → the SI unit the value is returned in (as a pint expression).
DIMENSIONS: dict[str, str] = {
    "dimensionless": "",
    "mass": "kg",
    "length": "m",
    "time": "s",
    "force": "N",
    "moment": "N*m",
    "stiffness": "N/m",
    "torsional_stiffness": "N*m/rad",
    "damping": "N*s/m",
    "torsional_damping": "N*m*s/rad",
    "inertia": "kg*m**2",
    "frequency": "Hz",  # cycles per second
    "angular_frequency": "rad/s",
    "speed": "m/s",
    "velocity": "m/s",
    "acceleration": "m/s**2",
    "angle": "rad",
    "area": "m**2",
    "volume": "m**3",
    "second_moment_of_area": "m**4",
    "pressure": "Pa",  # E, G moduli
    "density": "kg/m**3",
    "linear_density": "kg/m",  # strings, beams: mass per unit length
    "angular_velocity": "rad/s",
    "resistance": "ohm",
    "capacitance": "F",
    "electromechanical_coupling": "N/V",
    "voltage": "V",
    "power": "W",
    "mass_length": "kg*m",  # unbalance m*e
    "spatial_psd": "m**3",
    "gravity": "m/s**2",
}

_NUMBER = re.compile(r"^\s*[-+]?(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?\s*$")
_NUMBER_UNIT = re.compile(r"^\s*([-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z/*^.0-9]+)\s*$")

# The most common spellings on the CLI and in model files, as (dimension, factor to SI).
# Measured reason: importing pint and building its registry costs 0.3–0.5 s, more than the
# rest of a `vibrolab sdof --json` call; these strings skip it.  Every entry is checked
# against pint's own conversion in tests/io/test_units.py, so the table cannot drift.
_LBF = 4.4482216152605
_FAST_UNITS: dict[str, tuple[str, float]] = {
    "kg": ("mass", 1.0), "g": ("mass", 1e-3), "t": ("mass", 1e3), "lb": ("mass", 0.45359237),
    "m": ("length", 1.0), "mm": ("length", 1e-3), "cm": ("length", 1e-2), "um": ("length", 1e-6),
    "in": ("length", 0.0254), "ft": ("length", 0.3048),
    "s": ("time", 1.0), "ms": ("time", 1e-3), "min": ("time", 60.0),
    "N": ("force", 1.0), "kN": ("force", 1e3), "lbf": ("force", _LBF),
    "N/m": ("stiffness", 1.0), "kN/m": ("stiffness", 1e3), "MN/m": ("stiffness", 1e6),
    "N/mm": ("stiffness", 1e3), "kN/mm": ("stiffness", 1e6), "lbf/in": ("stiffness", _LBF / 0.0254),
    "N*s/m": ("damping", 1.0), "kN*s/m": ("damping", 1e3), "N*s/mm": ("damping", 1e3),
    "lbf*s/in": ("damping", _LBF / 0.0254),
    "N*m/rad": ("torsional_stiffness", 1.0), "kN*m/rad": ("torsional_stiffness", 1e3),
    "N*m*s/rad": ("torsional_damping", 1.0),
    "kg*m^2": ("inertia", 1.0), "kg*m**2": ("inertia", 1.0),
    "Hz": ("frequency", 1.0), "kHz": ("frequency", 1e3),
    "rad/s": ("angular_frequency", 1.0), "rpm": ("angular_frequency", 2.0 * math.pi / 60.0),
    "m/s": ("speed", 1.0), "km/h": ("speed", 1000.0 / 3600.0),
    "m/s^2": ("acceleration", 1.0), "m/s**2": ("acceleration", 1.0),
    "rad": ("angle", 1.0), "deg": ("angle", math.pi / 180.0),
    "Pa": ("pressure", 1.0), "MPa": ("pressure", 1e6), "GPa": ("pressure", 1e9),
    "kg*m": ("mass_length", 1.0), "g*mm": ("mass_length", 1e-6), "kg*mm": ("mass_length", 1e-3),
    "ohm": ("resistance", 1.0), "kohm": ("resistance", 1e3), "nF": ("capacitance", 1e-9),
}
#: Longest quantity string read (pint's parse time grows with length; no real value needs more).
MAX_LENGTH = 100
#: Magnitudes accepted, in SI: 0 or MIN_MAGNITUDE ≤ |x| ≤ MAX_MAGNITUDE.  Products of a dozen such
#: numbers stay finite in float64, so closed forms (k = 3EI/L³, ωn = √(k/m)) never overflow.
MAX_MAGNITUDE = 1e30
MIN_MAGNITUDE = 1e-30
# an exponent pint may see: a small integer on a unit, never a tower (9**9**9) or an expression
_POWER = re.compile(r"(\*\*|\^)\s*(\(?\s*[-+]?\s*\d{1,2}\s*\)?)(?!\s*(\*\*|\^|\d|\.))")
_STARTS_WITH_NUMBER = re.compile(r"^[-+]?\s*(\d|\.\d)")
# dimensions that are the same physical quantity under another name
_ALIASES = {"velocity": "speed", "gravity": "acceleration"}


@lru_cache(maxsize=1)
def registry():
    """The shared pint UnitRegistry (built on first use; pint's on-disk definition cache makes
    that ~5× faster after the first run)."""
    import pint

    try:
        ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True, cache_folder=":auto:")
    except Exception:  # an unwritable cache folder must not stop a calculation
        ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    # Vibration-specific spellings.
    ureg.define("rpm = revolution / minute = RPM")
    ureg.define("cpm = cycle / minute = CPM")
    return ureg


def _describe(where: str | None, name: str) -> str:
    return f"{where}: {name}" if where else name


def parse_quantity(
    value,
    dimension: str,
    *,
    name: str = "value",
    where: str | None = None,
    require_unit: bool = False,
) -> float:
    """Return ``value`` in SI units of ``dimension``.

    Parameters
    ----------
    value : float or str
        A number (taken as already SI) or a string with a unit such as ``"4 kN/m"``.
    dimension : str
        One of ``vibrolab.units.DIMENSIONS`` (``"mass"``, ``"stiffness"``, ``"frequency"``,
        ``"angular_frequency"``, ``"speed"``, ...).
    name : str, optional
        The parameter's name, used in error messages.
    where : str, optional
        Where the value came from (a file, a field), prefixed to error messages.
    require_unit : bool, optional
        Refuse a bare number (used for frequencies and speeds on the CLI, where Hz and rad/s
        are easy to confuse).

    Returns
    -------
    float
        The value in the SI unit of ``dimension`` (``DIMENSIONS[dimension]``).

    Raises
    ------
    UnitError
        A unit of another dimension, an unknown unit, a missing unit with
        ``require_unit=True``, or a non-finite value.
    ValueError
        An unknown ``dimension`` (a programming error).

    Notes
    -----
    Frequencies: ``dimension="angular_frequency"`` returns rad/s and accepts Hz, rpm and rad/s
    (1 Hz = 2π rad/s, 1 rpm = 2π/60 rad/s); ``dimension="frequency"`` returns Hz from the same.
    Conversion factors are those of pint's default registry.

    Examples
    --------
    >>> import vibrolab as vl
    >>> vl.parse_quantity("4 kN/m", "stiffness")
    4000.0
    >>> round(vl.parse_quantity("600 rpm", "angular_frequency"), 4)     # 10 rev/s = 20π rad/s
    62.8319
    >>> vl.parse_quantity(250.0, "mass")
    250.0
    """
    label = _describe(where, name)
    if dimension not in DIMENSIONS:
        raise ValueError(f"unknown dimension {dimension!r}")
    if isinstance(value, bool):
        raise UnitError(f"{label}: expected a number or a quantity string, got {value!r}")
    if isinstance(value, (int, float)):
        if require_unit:
            raise UnitError(_missing_unit_hint(label, value, dimension))
        try:
            x = float(value)
        except OverflowError:
            raise UnitError(f"{label}: {_too_big_int(value)} is beyond any float") from None
        return _finite(x, label, value, dimension)
    if not isinstance(value, str):
        raise UnitError(f"{label}: expected a number or a quantity string, got {value!r}")
    text = value.strip()
    if not text:
        raise UnitError(f"{label}: empty value")
    if text.lower().lstrip("+-") in ("nan", "inf", "infinity"):
        raise UnitError(f"{label}: must be a finite number, got {value!r}")
    _screen(text, label)
    if _NUMBER.match(text):
        if require_unit:
            raise UnitError(_missing_unit_hint(label, text, dimension))
        return _finite(float(text), label, value, dimension)
    fast = _fast_path(text, dimension)
    if fast is not None:
        return _finite(fast, label, value, dimension)
    return _finite(_convert_with_pint(text, dimension, label), label, value, dimension)


def _too_big_int(value) -> str:
    return f"an integer of {len(str(abs(int(value))))} digits"


def _screen(text: str, label: str) -> None:
    """Refuse, before pint sees it, what pint would hang on or misread (issue #15 items 4, 8, 9)."""
    if len(text) > MAX_LENGTH:
        raise UnitError(f"{label}: value is {len(text):,} characters long; at most {MAX_LENGTH} are read")
    if re.search(r"\d,\d", text):
        fixed = re.sub(r"(\d),(\d)", r"\1.\2", text)
        raise UnitError(f"{label}: {text!r} has a decimal comma; write a decimal point, e.g. {fixed!r}")
    if "," in text:
        raise UnitError(f"{label}: cannot read {text!r} (one value expected, no commas)")
    if re.match(r"^[-+]?\s*(nan|inf)", text, re.IGNORECASE):
        raise UnitError(f"{label}: must be a finite number, got {text!r}")
    if not _STARTS_WITH_NUMBER.match(text):
        raise UnitError(f"{label}: cannot read {text!r}: a number must come first (e.g. '1 {text}')")
    rest = _POWER.sub("", text)
    if "**" in rest or "^" in rest:
        raise UnitError(f"{label}: cannot read {text!r}: powers must be small whole numbers on a unit "
                        "(m**2, s^-1); write large numbers as 1e9")
    head = re.match(r"^[-+]?\s*[\d.]+", text).group(0)
    if len(head.replace(".", "").lstrip("+- 0")) > 30:
        raise UnitError(f"{label}: a number with more than 30 digits; write it as 1.5e40")


def _fast_path(text: str, dimension: str):
    """SI value for a 'number unit' string whose unit is in the table, else None (→ pint)."""
    m = _NUMBER_UNIT.match(text)
    if m is None:
        return None
    entry = _FAST_UNITS.get(m.group(2))
    if entry is None:
        return None
    dim, factor = entry
    x = float(m.group(1))
    want = _ALIASES.get(dimension, dimension)
    if dim == want:
        return x * factor
    # Hz/rpm/rad/s serve every frequency-like field (see _convert_frequency)
    if dim in ("frequency", "angular_frequency") and want in ("frequency", "angular_frequency", "angular_velocity"):
        rad_s = x * factor * (2.0 * math.pi if dim == "frequency" else 1.0)
        return rad_s / (2.0 * math.pi) if want == "frequency" else rad_s
    return None  # a wrong dimension: pint produces the precise error message


def _finite(x: float, label: str, raw, dimension: str = "dimensionless") -> float:
    if not math.isfinite(x):  # pint reads "nan" and "inf" as numbers
        raise UnitError(f"{label}: must be a finite number, got {_short(raw)}")
    if x != 0 and not MIN_MAGNITUDE <= abs(x) <= MAX_MAGNITUDE:
        si = DIMENSIONS.get(dimension, "")
        raise UnitError(f"{label}: {_short(raw)} is {x:.3g} {si}".rstrip() + f" in SI, outside the range read "
                        f"({MIN_MAGNITUDE:g} to {MAX_MAGNITUDE:g} in size, or 0)")
    return x


def _short(raw) -> str:
    text = repr(raw)
    return text if len(text) <= 40 else text[:37] + "..."


def _missing_unit_hint(label: str, raw, dimension: str) -> str:
    if dimension in ("frequency", "angular_frequency", "angular_velocity"):
        return (
            f"{label}: {raw!r} needs a unit, e.g. '{raw} Hz', '{raw} rad/s' or '{raw} rpm' "
            "(Hz and rad/s differ by 2π)"
        )
    return f"{label}: {raw!r} needs a unit, e.g. '{raw} {DIMENSIONS[dimension]}'"


def _convert_with_pint(text: str, dimension: str, label: str) -> float:
    import pint

    ureg = registry()
    try:
        q = ureg.Quantity(text)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError) as exc:
        raise UnitError(f"{label}: cannot read {text!r} ({exc})") from None
    except Exception as exc:  # pint raises assorted errors on garbage strings
        raise UnitError(f"{label}: cannot read {text!r} as a quantity ({type(exc).__name__})") from None
    if not isinstance(q, ureg.Quantity):  # a bare number after all
        q = ureg.Quantity(float(q), "")
    target = DIMENSIONS[dimension]
    try:
        if dimension in ("frequency", "angular_frequency", "angular_velocity"):
            try:
                return _convert_frequency(q, dimension, ureg)
            except UnitError as exc:
                raise UnitError(f"{label}: {exc}") from None
        return float(q.to(target).magnitude)
    except pint.errors.DimensionalityError:
        hint = f" (expected units like {target})" if target else " (give a plain number, no unit)"
        raise UnitError(f"{label}: {text!r} is not {_article(dimension.replace('_', ' '))}{hint}") from None


def _convert_frequency(q, dimension: str, ureg) -> float:
    """Hz, rpm, cycles/min and rad/s are all accepted for any frequency-like field.

    pint defines 1 Hz = 1/s and treats radians as dimensionless, so '1 Hz' would convert to
    1 rad/s.  Vibration work needs the opposite reading, so we decide explicitly:
    hertz counts cycles (1 Hz = 2π rad/s); radian, degree, revolution, turn, cycle, rpm and
    cpm are angles per time; a bare '1/s' is ambiguous and refused.
    """
    names = [str(n) for n in q._units.keys()]
    if any("hertz" in n for n in names):
        hz = float(q.to("Hz").magnitude)
        rad_s = 2.0 * math.pi * hz
    elif any(a in n for n in names for a in _ANGLE_UNITS):
        rad_s = float(q.to("radian/second").magnitude)
    elif q.dimensionless or str(q.dimensionality) != "1 / [time]":
        raise UnitError(f"{q:~} is not a frequency (use Hz, rpm or rad/s)")
    else:
        raise UnitError(f"{q:~} is ambiguous: write Hz, rpm or rad/s explicitly")
    if dimension == "frequency":
        return rad_s / (2.0 * math.pi)
    return rad_s


_ANGLE_UNITS = ("radian", "degree", "revolution", "turn", "cycle", "rpm", "cpm")


def _article(noun: str) -> str:
    if noun == "dimensionless":
        return "a plain number"
    return ("an " if noun[0] in "aeiou" else "a ") + noun


def format_quantity(value: float, unit: str, digits: int = 4) -> str:
    """Human display of an SI value, e.g. ``format_quantity(1234.5, 'N/m') -> '1234.5 N/m'``."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "–"
    return f"{value:.{digits}g} {unit}".strip()
