"""A fault seen on another channel: its transmitted pattern is not a second fault.

With several channels of one machine, each with its own bearing (``diagnose_channels``), a strong
defect on one bearing reaches the other sensors too.  Its lines are not the other bearing's lines,
but a line of its pattern can fall within the other bearing's search band: on the CWRU rig, a
drive-end 6205 inner-race fault (BPFI = 5.41×) at 2 hp puts BPFI − ½× = 4.91× on the fan-end
sensor, within 0.7 % of the 6203's BPFI (4.95×), with the same comb (2·BPFI − 1×, 3·BPFI − 1½×);
alone, the fan-end channel names a 6203 inner-race fault that is not there.

A finding named on one channel is therefore the transmitted pattern of a finding named on
another channel, of another bearing, when all three hold:

* its line is a line of the other finding's pattern: a harmonic or shaft-order sideband
  (:func:`rules.combination_of`), or a half-order sideband k·f ± (j + ½)·1× — the subharmonic
  modulation of a loose or rubbing machine (Randall, *Vibration-based Condition Monitoring*,
  Wiley 2011, §2.2.4), a higher-order product, so only when the line is below 0.3 × its
  parent's snr;
* it is weaker than that finding (snr of each fundamental, each on its own channel);
* the line is at least as strong on the other finding's channel as on its own: the source is
  nearer the other sensor.

Such a finding is kept in the checks, marked ``explained_by``, and not named, as a line explained
within one channel is (:func:`rules.explain_bearing_findings`).
"""

from __future__ import annotations

from dataclasses import replace

from .rules import RuleResult, combination_of, find_peak

__all__ = ["without_transmitted"]

#: A half-order sideband, a higher-order modulation product: below this × its parent's snr.
PRODUCT_RATIO = 0.3


def _snr(r: RuleResult) -> float:
    return float(r.evidence["peaks"][0].snr)


def _half_order(r: RuleResult, a: RuleResult, shaft_hz: float, df: float) -> str | None:
    f, fa = r.evidence["found_hz"], a.evidence["found_hz"]
    if _snr(r) >= PRODUCT_RATIO * _snr(a):
        return None
    for k in range(1, 5):
        for m2 in range(-9, 10, 2):  # odd multiples of ½
            comb = k * fa + m2 * shaft_hz / 2
            if comb > 0 and abs(comb - f) <= max(2 * df, 0.003 * f):
                return f"{a.fault} ({a.component}) line {fa:.2f} Hz: {k}·f{'+' if m2 > 0 else '−'}{abs(m2)}/2·1x = {comb:.2f} Hz"
    return None


def _line_snr(d, f_hz: float) -> float:
    env = d.envelope
    if env is None:
        return 0.0
    return find_peak(env.frequency_hz, env.amplitude, f_hz, tolerance=0.002, min_bins=2.0).snr


def _why(r: RuleResult, d, parent: RuleResult, pd) -> str | None:
    """Why ``r`` (named on diagnosis ``d``) is ``parent``'s pattern (named on ``pd``), or None."""
    if parent.component == r.component or "peaks" not in r.evidence or "peaks" not in parent.evidence:
        return None
    if _snr(r) >= _snr(parent):
        return None
    df = d.envelope.resolution_hz if d.envelope is not None else 0.0
    why = combination_of(r, parent, d.speed_hz, df, product_ratio=PRODUCT_RATIO) or _half_order(r, parent, d.speed_hz, df)
    if why is None or _line_snr(pd, r.evidence["found_hz"]) < _line_snr(d, r.evidence["found_hz"]):
        return None
    return f"channel {pd.channel}'s finding, transmitted: {why}"


def _explained(d, moved: dict):
    """``d`` with the findings in ``moved`` ((fault, component) → why) not named; verdict and reasons redone."""
    def mark(r):
        why = moved[(r.fault, r.component)]
        return replace(r, fired=False, confidence=0.0, evidence=dict(r.evidence, explained_by=why),
                       indicator=r.indicator + f" — explained by {why}")

    findings = tuple(r for r in d.findings if (r.fault, r.component) not in moved)
    checked = tuple(mark(r) if (r.fault, r.component) in moved else r for r in d.checked)
    said = [f"{k[0]} on {k[1]} is not named: explained by {why}" for k, why in moved.items()]
    rest = [w for w in d.reasons if " matched its pattern: " not in w]
    if findings:
        top = findings[0]
        verdict, first = "fault", [f"{top.fault} on {top.component} matched its pattern: {top.indicator}"]
    elif d.candidates:
        verdict, first = "inconclusive", []
    else:
        verdict, first = "no_fault", []
    return replace(d, findings=findings, checked=checked, verdict=verdict, reasons=tuple(first + said + rest))


def without_transmitted(diagnoses: tuple) -> tuple:
    """The per-channel diagnoses with each transmitted finding (see the module doc) not named."""
    named = [(i, r) for i, d in enumerate(diagnoses) for r in d.findings if r.fault.startswith("bearing_")]
    named.sort(key=lambda ir: -_snr(ir[1]) if "peaks" in ir[1].evidence else 0.0)
    moved: dict[int, dict] = {}
    parents = []
    for i, r in named:  # strongest first: a parent is never itself explained away
        d = diagnoses[i]
        why = next((w for j, a in parents if j != i for w in [_why(r, d, a, diagnoses[j])] if w), None)
        if why:
            moved.setdefault(i, {})[(r.fault, r.component)] = why
        else:
            parents.append((i, r))
    return tuple(_explained(d, moved[i]) if i in moved else d for i, d in enumerate(diagnoses))
