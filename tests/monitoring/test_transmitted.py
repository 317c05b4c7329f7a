"""Issue 16, several channels: a fault's pattern seen on the other sensor is not a second fault.

Held-out CWRU DE IR014 at 2 hp, given both channels (DE:6205, FE:6203): the fan-end channel named
a 6203 inner-race fault, its "BPFI" being the drive-end 6205's BPFI − ½× (4.91 vs 4.95 × shaft).
The records here are built by hand (impacts through one resonance, Randall & Antoni, MSSP 25
(2011) §2): a 6205 inner-race defect modulated at 1× and at ½× (looseness) on the drive end, the
fan-end sensor seeing 0.4 × the same vibration plus its own noise.  Oracle: the generator's own
faults.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

import vibrolab as vl
from vibrolab.exceptions import VibrolabWarning
from vibrolab.monitoring.diagnose import diagnose
from vibrolab.monitoring.faults import bearing_frequencies
from vibrolab.monitoring.machine import lookup_bearing
from vibrolab.monitoring.multichannel import diagnose_channels

FS, SHAFT_HZ, T = 12000.0, 29.2, 10.0
PAIRS = [("DE", "6205"), ("FE", "6203")]


def _impacts(rate_hz, rng, *, half=0.0, modulation=0.8):
    n = int(FS * T)
    tk = (np.arange(int(T * rate_hz)) + 0.5) / rate_hz
    tk = tk + 0.005 / rate_hz * rng.standard_normal(tk.size)
    tk = tk[(tk >= 0) & (tk < T)]
    amp = (1 + modulation * np.cos(2 * math.pi * SHAFT_HZ * tk)) * (1 + half * np.cos(math.pi * SHAFT_HZ * tk))
    x = np.zeros(n)
    np.add.at(x, (tk * FS).astype(int), amp)
    t = np.arange(int(0.02 * FS)) / FS
    h = np.exp(-0.02 * 2 * math.pi * 3000 * t) * np.sin(2 * math.pi * 3000 * t)
    return np.convolve(x, h)[:n]


def _record(seed, *, fe_own=None):
    rng = np.random.default_rng(seed)
    de = _impacts(bearing_frequencies(lookup_bearing("6205"), SHAFT_HZ).bpfi_hz, rng, half=0.3)
    fe = 0.4 * de + 0.2 * rng.standard_normal(de.size)
    if fe_own is not None:  # a defect of the fan-end bearing itself
        fe = fe + _impacts(fe_own, rng, modulation=0.0)
    return vl.Signal(np.vstack([de + 0.05 * rng.standard_normal(de.size), fe]), FS, ("DE", "FE"), ("g", "g"))


def _named(d):
    return [r.fault for r in d.findings if r.fault.startswith("bearing_")]


def _quiet(f, *a, **k):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", VibrolabWarning)
        return f(*a, speed_hz=SHAFT_HZ, refine_speed=False, units="g", **k)


def test_the_drive_end_fault_seen_at_the_fan_end_is_not_a_fan_end_fault():
    for seed in (0, 1):
        sig = _record(seed)
        alone = _quiet(diagnose, sig, channel="FE", bearing="6203")
        assert _named(alone) == ["bearing_inner_race"]  # the mechanism: alone, the fan end names it
        md = _quiet(diagnose_channels, sig, PAIRS)
        de, fe = md.channels
        assert _named(de) == ["bearing_inner_race"] and _named(fe) == []
        assert fe.verdict == "no_fault" and md.verdict == "fault"
        why = next(r for r in fe.checked if r.fault == "bearing_inner_race").evidence["explained_by"]
        assert why.startswith("channel DE's finding, transmitted: bearing_inner_race (6205") and "/2·1x" in why
        assert "explained by channel DE" in fe.reasons[0]
        assert [(r.evidence["channel"], r.fault) for r in md.findings if r.fault.startswith("bearing_")] == [
            ("DE", "bearing_inner_race")]


def test_a_fault_of_the_fan_end_bearing_itself_is_still_named():
    bpfo = bearing_frequencies(lookup_bearing("6203"), SHAFT_HZ).bpfo_hz
    md = _quiet(diagnose_channels, _record(0, fe_own=bpfo), PAIRS)
    de, fe = md.channels
    assert _named(de) == ["bearing_inner_race"]
    assert "bearing_outer_race" in _named(fe)
