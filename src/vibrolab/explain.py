"""Worked solutions in the notation of a vibrations course (``vibrolab sdof --explain``).

Each step prints the formula, then the numbers substituted, then the result with its unit, so a
student can check a homework problem line by line.  The numbers come from the
:class:`~vibrolab.sdof.SDOF` object and its result objects; this module only formats them
(the results printed are the library's values, never recomputed here).

Notation: S. S. Rao, *Mechanical Vibrations*, 6th ed., chapters 2, 3 and 9.
"""

from __future__ import annotations

import math

__all__ = ["explain_sdof"]


def _n(x, unit: str = "", digits: int = 5) -> str:
    if x is None:
        return "–"
    if isinstance(x, float) and math.isinf(x):
        return "∞"
    s = f"{x:.{digits}g}"
    if "e" in s:
        mant, exp = s.split("e")
        s = f"{mant}×10^{int(exp)}"
    return f"{s} {unit}".rstrip()


class _Doc:
    def __init__(self):
        self.lines: list[str] = []
        self.step = 0

    def head(self, title: str):
        self.step += 1
        if self.lines:
            self.lines.append("")
        self.lines.append(f"{self.step}. {title}")

    def eq(self, lhs: str, formula: str, substituted: str | None, result: str):
        pad = " " * (len(lhs) + 1)
        self.lines.append(f"   {lhs} = {formula}")
        if substituted is not None:
            self.lines.append(f"   {pad}= {substituted}")
        self.lines.append(f"   {pad}= {result}")

    def note(self, text: str):
        self.lines.append(f"   {text}")


def explain_sdof(sdof, *, steady=None, unbalance=None, base=None, x0=None, v0=None) -> str:
    """The worked solution for ``sdof`` and, if given, one forced case (result objects)."""
    d = _Doc()
    _explain_given(d, sdof)
    _explain_natural_frequency(d, sdof)
    _explain_damping(d, sdof)
    _explain_damped_frequency(d, sdof)
    if x0 is not None or v0 is not None:
        _explain_free_response(d, sdof, float(x0 or 0.0), float(v0 or 0.0))
    if steady is not None:
        _explain_steady_state(d, sdof, steady)
    if unbalance is not None:
        _explain_unbalance(d, sdof, unbalance)
    if base is not None:
        _explain_base_motion(d, sdof, base)
    return "\n".join(d.lines)


def _explain_given(d: _Doc, sdof):
    """The given values, and k from the static deflection when that was given."""
    m, k, c, z = sdof.mass, sdof.stiffness, sdof.damping_coefficient, sdof.damping_ratio
    k_given, c_given = sdof.given
    d.lines.append(f"Given: m = {_n(m, 'kg')}" + (
        f", k = {_n(k, 'N/m')}" if k_given == "stiffness" else f", δst = {_n(sdof.static_deflection, 'm')}, g = {_n(sdof.gravity, 'm/s²', 6)}"
    ) + (
        f", c = {_n(c, 'N·s/m')}" if c_given == "damping" else (f", ζ = {_n(z)}" if c_given == "damping_ratio" else ", no damping")
    ))

    if k_given == "static_deflection":
        d.head("Stiffness from the static deflection (k δst = m g)")
        d.eq("k", "m g / δst", f"{_n(m, 'kg')} × {_n(sdof.gravity, 'm/s²', 6)} / {_n(sdof.static_deflection, 'm')}", _n(k, "N/m"))


def _explain_natural_frequency(d: _Doc, sdof):
    """ωn, fn, τn (and δst when k was given): Rao §2.2."""
    m, k, wn = sdof.mass, sdof.stiffness, sdof.natural_frequency
    k_given = sdof.given[0]
    d.head("Natural frequency")
    d.eq("ωn", "√(k / m)", f"√({_n(k, 'N/m')} / {_n(m, 'kg')})", _n(wn, "rad/s"))
    d.eq("fn", "ωn / (2π)", f"{_n(wn, 'rad/s')} / (2π)", _n(sdof.natural_frequency_hz, "Hz"))
    d.eq("τn", "2π / ωn", f"2π / {_n(wn, 'rad/s')}", _n(sdof.natural_period, "s"))
    if k_given == "stiffness":
        d.eq("δst", "m g / k", f"{_n(m, 'kg')} × {_n(sdof.gravity, 'm/s²', 6)} / {_n(k, 'N/m')}", _n(sdof.static_deflection, "m"))


def _explain_damping(d: _Doc, sdof):
    """c_cr, ζ or c, and the damping case: Rao §2.6."""
    m, k, c, z = sdof.mass, sdof.stiffness, sdof.damping_coefficient, sdof.damping_ratio
    c_given = sdof.given[1]
    d.head("Critical damping and damping ratio")
    d.eq("c_cr", "2 √(k m)", f"2 √({_n(k, 'N/m')} × {_n(m, 'kg')})", _n(sdof.critical_damping, "N·s/m"))
    if c_given == "damping":
        d.eq("ζ", "c / c_cr", f"{_n(c, 'N·s/m')} / {_n(sdof.critical_damping, 'N·s/m')}", _n(z))
    elif c_given == "damping_ratio":
        d.eq("c", "ζ c_cr", f"{_n(z)} × {_n(sdof.critical_damping, 'N·s/m')}", _n(c, "N·s/m"))
    else:
        d.note("no damping given: c = 0, ζ = 0")
    case = sdof.damping_case
    rel = {"undamped": "ζ = 0", "underdamped": "0 < ζ < 1", "critically_damped": "ζ = 1", "overdamped": "ζ > 1"}[case]
    d.note(f"{rel}  →  {case.replace('_', ' ')}")


def _explain_damped_frequency(d: _Doc, sdof):
    """ωd, log decrement, Q and the half-power bandwidths (Rao §2.6, §3.4), or why there are none."""
    z, wn = sdof.damping_ratio, sdof.natural_frequency
    wd = sdof.damped_natural_frequency
    if wd is not None:
        d.head("Damped natural frequency")
        d.eq("ωd", "ωn √(1 − ζ²)", f"{_n(wn, 'rad/s')} × √(1 − {_n(z)}²)", _n(wd, "rad/s"))
        d.eq("fd", "ωd / (2π)", None, _n(wd / (2 * math.pi), "Hz"))
        if z > 0:
            d.head("Logarithmic decrement, quality factor, half-power bandwidth")
            d.eq("δ", "2πζ / √(1 − ζ²)", f"2π × {_n(z)} / √(1 − {_n(z)}²)", _n(sdof.logarithmic_decrement))
            d.eq("Q", "1 / (2ζ)", f"1 / (2 × {_n(z)})", _n(sdof.quality_factor))
            hp = sdof.half_power_frequencies()
            if hp is not None:
                d.eq("ω1,2", "ωn √(1 − 2ζ² ∓ 2ζ√(1 − ζ²))", None, f"{_n(hp[0], 'rad/s')}, {_n(hp[1], 'rad/s')}")
                d.eq("Δω", "ω2 − ω1  (displacement FRF)", None, _n(sdof.half_power_bandwidth, "rad/s"))
            else:
                d.note("Δω (displacement FRF): none, two half-power points exist only for ζ < sin(π/8) ≈ 0.383")
            d.eq("Δω_v", "2ζωn  (mobility, exact)", f"2 × {_n(z)} × {_n(wn, 'rad/s')}",
                 _n(sdof.half_power_bandwidth_mobility, "rad/s"))
    else:
        d.head("No oscillation")
        d.note("ζ ≥ 1: the free response does not oscillate, so ωd, δ are not defined")


def _explain_free_response(d: _Doc, sdof, x0f: float, v0f: float):
    """The free response from x0, v0 in the form of its damping case (Rao §2.6)."""
    z, wn, wd, case = sdof.damping_ratio, sdof.natural_frequency, sdof.damped_natural_frequency, sdof.damping_case
    sigma = z * wn
    tn = sdof.natural_period
    at_tn = f"x(τn) = x({_n(tn, 's')}) = {_n(float(sdof.free_response([tn], x0f, v0f)[0]), 'm')}"
    d.head(f"Free response from x0 = {_n(x0f, 'm')}, v0 = {_n(v0f, 'm/s')}")
    if wd is not None and sigma == 0.0:
        d.eq("x(t)", "x0 cos ωn t + (v0/ωn) sin ωn t",
             f"{_n(x0f)} cos({_n(wn)} t) + {_n(v0f / wn)} sin({_n(wn)} t) m", at_tn)
        d.eq("X0", "√(x0² + (v0/ωn)²)", f"√({_n(x0f)}² + ({_n(v0f)} / {_n(wn)})²)", _n(math.hypot(x0f, v0f / wn), "m"))
    elif wd is not None:
        b = (v0f + sigma * x0f) / wd
        d.eq("x(t)", "e^(−ζωn t) [x0 cos ωd t + (v0 + ζωn x0)/ωd · sin ωd t]",
             f"e^(−{_n(sigma)} t) [{_n(x0f)} cos({_n(wd)} t) + {_n(b)} sin({_n(wd)} t)] m", at_tn)
        d.eq("X0", "√(x0² + ((v0 + ζωn x0)/ωd)²)",
             f"√({_n(x0f)}² + (({_n(v0f)} + {_n(sigma)} × {_n(x0f)}) / {_n(wd)})²)", _n(math.hypot(x0f, b), "m"))
        if sigma > 0:
            d.eq("σ", "ζ ωn   (envelope X0 e^(−σt))", f"{_n(z)} × {_n(wn, 'rad/s')}", _n(sigma, "1/s"))
    elif case == "critically_damped":
        d.eq("x(t)", "e^(−ωn t) [x0 + (v0 + ωn x0) t]",
             f"e^(−{_n(wn)} t) [{_n(x0f)} + {_n(v0f + wn * x0f)} t] m", at_tn)
    else:
        g = wn * math.sqrt((z - 1) * (z + 1))
        d.eq("γ", "ωn √(ζ² − 1)", f"{_n(wn, 'rad/s')} × √({_n(z)}² − 1)", _n(g, "1/s"))
        d.eq("x(t)", "e^(−ζωn t) [x0 cosh γt + (v0 + ζωn x0)/γ · sinh γt]",
             f"e^(−{_n(sigma)} t) [{_n(x0f)} cosh({_n(g)} t) + {_n((v0f + sigma * x0f) / g)} sinh({_n(g)} t)] m", at_tn)


def _explain_steady_state(d: _Doc, sdof, steady):
    """The forced steady state and the force transmitted to the foundation (Rao §3.4, §9.10)."""
    z = sdof.damping_ratio
    _forced(d, sdof, steady, "force", steady.force_amplitude)
    d.head("Force transmitted to the foundation (vibration isolation)")
    r = steady.frequency_ratio
    d.eq("TR", "√(1 + (2ζr)²) / √((1 − r²)² + (2ζr)²)",
         f"√(1 + (2 × {_n(z)} × {_n(r)})²) / √((1 − {_n(r)}²)² + (2 × {_n(z)} × {_n(r)})²)", _n(steady.transmissibility))
    d.eq("F_T", "TR F0", f"{_n(steady.transmissibility)} × {_n(steady.force_amplitude, 'N')}", _n(steady.transmitted_force_amplitude, "N"))
    d.eq("isolation", "100 (1 − TR)", f"100 × (1 − {_n(steady.transmissibility)})", _n(steady.isolation_percent, "%"))
    if r < math.sqrt(2):
        d.note("r < √2: the mount amplifies the force (TR > 1); isolation needs r > √2")


def _explain_unbalance(d: _Doc, sdof, unbalance):
    """The rotating-unbalance response (Rao §3.7)."""
    m, z, wn = sdof.mass, sdof.damping_ratio, sdof.natural_frequency
    u = unbalance
    d.head(f"Rotating unbalance m e = {_n(u.unbalance, 'kg·m')} at Ω = {_n(u.speed, 'rad/s')} ({_n(u.speed * 30 / math.pi, 'rpm')})")
    d.eq("r", "Ω / ωn", f"{_n(u.speed, 'rad/s')} / {_n(wn, 'rad/s')}", _n(u.frequency_ratio))
    r = u.frequency_ratio
    d.eq("M X/(m e)", "r² / √((1 − r²)² + (2ζr)²)",
         f"{_n(r)}² / √((1 − {_n(r)}²)² + (2 × {_n(z)} × {_n(r)})²)", _n(u.normalized_amplitude))
    d.eq("X", "(m e / M) · M X/(m e)", f"({_n(u.unbalance, 'kg·m')} / {_n(m, 'kg')}) × {_n(u.normalized_amplitude)}", _n(u.amplitude, "m"))
    d.eq("φ", "atan2(2ζr, 1 − r²)", f"atan2({_n(2 * z * r)}, {_n(1 - r * r)})", f"{_n(u.phase, 'rad')} ({_n(math.degrees(u.phase), '°')})")
    d.eq("F_T", "m e Ω² · TR", f"{_n(u.force_amplitude, 'N')} × {_n(u.transmissibility)}", _n(u.transmitted_force_amplitude, "N"))


def _explain_base_motion(d: _Doc, sdof, base):
    """The base-motion response (Rao §3.6)."""
    k, z, wn = sdof.stiffness, sdof.damping_ratio, sdof.natural_frequency
    b = base
    d.head(f"Base motion y = Y sin Ωt, Y = {_n(b.base_amplitude, 'm')}, Ω = {_n(b.frequency, 'rad/s')}")
    r = b.frequency_ratio
    d.eq("r", "Ω / ωn", f"{_n(b.frequency, 'rad/s')} / {_n(wn, 'rad/s')}", _n(r))
    d.eq("X/Y", "√(1 + (2ζr)²) / √((1 − r²)² + (2ζr)²)",
         f"√(1 + (2 × {_n(z)} × {_n(r)})²) / √((1 − {_n(r)}²)² + (2 × {_n(z)} × {_n(r)})²)", _n(b.displacement_transmissibility))
    d.eq("X", "Y · X/Y", f"{_n(b.base_amplitude, 'm')} × {_n(b.displacement_transmissibility)}", _n(b.absolute_amplitude, "m"))
    d.eq("Z", "Y r² / √((1 − r²)² + (2ζr)²)", None, _n(b.relative_amplitude, "m"))
    d.eq("F_T", "k Y r² · X/Y", f"{_n(k, 'N/m')} × {_n(b.base_amplitude, 'm')} × {_n(r)}² × {_n(b.displacement_transmissibility)}", _n(b.base_force_amplitude, "N"))


def _forced(d: _Doc, sdof, s, what: str, f0: float):
    z, wn, k = sdof.damping_ratio, sdof.natural_frequency, sdof.stiffness
    d.head(f"Harmonic force F0 sin Ωt, F0 = {_n(f0, 'N')}, Ω = {_n(s.frequency, 'rad/s')} ({_n(s.frequency / (2 * math.pi), 'Hz')})")
    r = s.frequency_ratio
    d.eq("r", "Ω / ωn", f"{_n(s.frequency, 'rad/s')} / {_n(wn, 'rad/s')}", _n(r))
    d.eq("MF", "1 / √((1 − r²)² + (2ζr)²)", f"1 / √((1 − {_n(r)}²)² + (2 × {_n(z)} × {_n(r)})²)", _n(s.magnification_factor))
    d.eq("X", "(F0 / k) MF", f"({_n(f0, 'N')} / {_n(k, 'N/m')}) × {_n(s.magnification_factor)}", _n(s.amplitude, "m"))
    d.eq("φ", "atan2(2ζr, 1 − r²)", f"atan2({_n(2 * z * r)}, {_n(1 - r * r)})", f"{_n(s.phase, 'rad')} ({_n(math.degrees(s.phase), '°')})")
    pf = sdof.peak_frequency
    if pf is not None and z > 0:
        d.eq("Ω_peak", "ωn √(1 − 2ζ²)", f"{_n(wn, 'rad/s')} × √(1 − 2 × {_n(z)}²)", _n(pf, "rad/s"))
        d.eq("X_max", "(F0 / k) / (2ζ √(1 − ζ²))", f"({_n(f0, 'N')} / {_n(k, 'N/m')}) / (2 × {_n(z)} × √(1 − {_n(z)}²))", _n(sdof.resonant_amplitude(f0), "m"))
