"""Several channels of one machine, each with its own bearing: one verdict, per-channel evidence.

On the CWRU rig the drive-end accelerometer sits on the 6205 and the fan-end one on the 6203;
``diagnose_channels(signal, [("DE", "6205"), ("FE", "6203")])`` diagnoses each channel with its
own bearing (same speed, same options) and combines them:

* verdict — ``fault`` if any channel names a fault, else ``inconclusive`` if any channel is,
  else ``no_fault``;
* ``findings`` / ``candidates`` — every channel's, each tagged with the channel that showed it
  (``evidence["channel"]``), so a report says which sensor saw what.

A bearing is diagnosed only from the channel it is paired with: a drive-end defect's lines are
transmitted to the fan-end sensor too, but they are not 6203 lines, so they cannot be named as a
fan-end fault — nor do they make the fan-end channel inconclusive as an unexplained envelope comb
(each channel knows the other pairs' bearings: ``diagnose(other_bearings=...)``).  A line of a
named fault's pattern that falls in another bearing's band on the other sensor is not named
there either (:mod:`monitoring.transmitted`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..exceptions import ParameterError
from .diagnose import Diagnosis, diagnose
from .transmitted import without_transmitted

__all__ = ["MultiChannelDiagnosis", "diagnose_channels", "parse_channel_bearing"]


def parse_channel_bearing(text: str, *, where: str = "channel") -> tuple[str, str]:
    """``"DE:6205"`` → ("DE", "6205"); the bearing may be a designation or a geometry spec."""
    chan, sep, bearing = str(text).partition(":")
    if not sep or not chan.strip() or not bearing.strip():
        raise ParameterError(f"{where}: expected CHANNEL:BEARING, e.g. 'DE:6205', got {text!r}")
    return chan.strip(), bearing.strip()


def _tag(r, channel: str):
    return replace(r, evidence=dict(r.evidence, channel=channel))


@dataclass(frozen=True)
class MultiChannelDiagnosis:
    """One diagnosis per channel and their combination."""

    channels: tuple[Diagnosis, ...]
    pairs: tuple[tuple[str, str], ...]

    @property
    def verdict(self) -> str:
        verdicts = {d.verdict for d in self.channels}
        return "fault" if "fault" in verdicts else "inconclusive" if "inconclusive" in verdicts else "no_fault"

    @property
    def findings(self):
        out = [_tag(r, d.channel) for d in self.channels for r in d.findings]
        return tuple(sorted(out, key=lambda r: -r.confidence))

    @property
    def candidates(self):
        return tuple(_tag(r, d.channel) for d in self.channels for r in d.candidates)

    @property
    def status(self) -> str:
        return {"fault": "fault found", "no_fault": "no fault found", "inconclusive": "inconclusive"}[self.verdict]

    def to_dict(self) -> dict:
        return {
            "verdict": self.verdict,
            "status": self.status,
            "findings": [dict(r.to_dict(), channel=r.evidence["channel"]) for r in self.findings],
            "candidates": [dict(r.to_dict(), channel=r.evidence["channel"]) for r in self.candidates],
            "channels": [dict(d.to_dict(), bearing=b) for d, (_, b) in zip(self.channels, self.pairs)],
        }

    def to_dataframe(self):
        """Every channel's findings and candidates, with a ``channel`` column."""
        import pandas as pd

        frames = [d.to_dataframe().assign(channel=d.channel) for d in self.channels]
        return pd.concat(frames, ignore_index=True)

    def summary(self) -> str:
        lines = [f"verdict: {self.verdict} ({len(self.channels)} channels)"]
        for d, (c, b) in zip(self.channels, self.pairs):
            what = ", ".join(f"{r.fault} ({r.component}) {r.confidence:.2f}" for r in d.findings) or (
                "candidates: " + ", ".join(r.fault for r in d.candidates) if d.candidates else (d.reasons[0] if d.reasons else ""))
            lines.append(f"  channel {d.channel} (bearing {b}): {d.verdict} — {what}")
        for d in self.channels:
            lines += ["", f"== channel {d.channel}", d.summary()]
        return "\n".join(lines)

    def plot(self, ax=None, *, fig=None, **style):
        from ..plotting.monitoring import plot_multichannel_diagnosis

        return plot_multichannel_diagnosis(self, fig=fig, **style)


def diagnose_channels(signal, pairs, **options) -> MultiChannelDiagnosis:
    """Diagnose each (channel, bearing) pair of a multi-channel recording.

    Parameters
    ----------
    signal : Signal
        The recording.
    pairs : sequence of (str, str or Bearing)
        ``(channel, bearing)``: the channel name and the bearing it measures.
    **options
        As :func:`diagnose` (``speed_hz``, ``machine``, ``units``, ...).

    Returns
    -------
    MultiChannelDiagnosis
        ``verdict`` over all channels, ``channels`` (one :class:`Diagnosis` each),
        ``findings``, ``summary()``.

    Raises
    ------
    SignalError
        A channel that is not in the recording.

    Examples
    --------
    >>> import numpy as np
    >>> import vibrolab as vl
    >>> fs = 12000.0
    >>> t = np.arange(int(4 * fs)) / fs
    >>> x = 0.5 * np.sin(2 * np.pi * 25.0 * t) + 0.01 * np.random.default_rng(0).standard_normal(t.size)
    >>> noise = 0.01 * np.random.default_rng(1).standard_normal(t.size)
    >>> sig = vl.Signal(np.vstack([x, noise]), fs, ("DE", "FE"), ("g", "g"))
    >>> md = vl.diagnose_channels(sig, [("DE", "6205"), ("FE", "6203")], speed_hz=25.0)
    >>> md.verdict, [d.verdict for d in md.channels]
    ('fault', ['fault', 'no_fault'])
    """
    pairs = tuple(parse_channel_bearing(p) if isinstance(p, str) else (str(p[0]), p[1]) for p in pairs)
    if not pairs:
        raise ParameterError("channels: give at least one (channel, bearing) pair")
    for bad in ("channel", "bearing", "machine", "other_bearings"):
        if bad in options:
            raise ParameterError(f"diagnose_channels: {bad} is set per pair, not as an option")
    if hasattr(signal, "index"):  # "DE" and "X097_DE_time" are one channel: diagnosed twice, combined twice
        rows = {}
        for c, _ in pairs:
            row = signal.index(c)
            if row in rows:
                raise ParameterError(f"diagnose_channels: channel {signal.channels[row]!r} given twice ({rows[row]!r} and {c!r})")
            rows[row] = c
    diagnoses = tuple(
        diagnose(signal, channel=c, bearing=b, other_bearings=tuple(o for j, (_, o) in enumerate(pairs) if j != i), **options)
        for i, (c, b) in enumerate(pairs))
    return MultiChannelDiagnosis(without_transmitted(diagnoses), pairs)
