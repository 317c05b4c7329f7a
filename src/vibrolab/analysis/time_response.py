"""The result of a time simulation (linear or nonlinear): :class:`TimeResponse`."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

QUANTITIES = ("displacement", "velocity", "acceleration")


class Deferred:
    """A dof quantity not formed yet: ``full()`` gives the (n_dof, n_time) array, ``rows(idx)``
    the rows of a dof subset only (e.g. Φ[idx]·η from modal coordinates), so reading one dof
    or one quantity does not pay for the others.  Made by the solver; see ``TimeResponse``."""

    __slots__ = ("full", "rows")

    def __init__(self, full, rows):
        self.full = full
        self.rows = rows


class LazyOutputs(Mapping):
    """Derived outputs (element forces, deformations, point motions, transmitted forces) that
    are formed one by one on first access and then kept: ``compute(i)`` gives output ``i`` as
    an (n_time,) array.  Reading one element force costs one row, not every output.  Pickles
    (and compares) as the plain dict of every output."""

    def __init__(self, names, compute):
        self._index = {n: i for i, n in enumerate(names)}
        self._compute = compute
        self._done = {}

    def __getitem__(self, name):
        if name not in self._done:
            self._done[name] = self._compute(self._index[name])  # KeyError for an unknown name
        return self._done[name]

    def __iter__(self):
        return iter(self._index)

    def __len__(self):
        return len(self._index)

    def formed(self) -> tuple:
        """The outputs formed so far."""
        return tuple(self._done)

    def __reduce__(self):
        return dict, (dict(self.items()),)

    def __repr__(self):
        return f"LazyOutputs({list(self._index)}, formed={list(self._done)})"


@dataclass(frozen=True)
class TimeResponse:
    """A time response: arrays shaped (n_dof, n_time), time on the last axis.

    Returned by :func:`simulate`, :func:`simulate_nonlinear` and :meth:`LinearSolver.solve`.
    The solver may leave ``displacement``, ``velocity`` and ``acceleration`` deferred (kept
    as modal coordinates): each is formed on its first access and then kept, and
    ``result["m3"]`` / :meth:`dof_response` form only the rows asked for; :meth:`formed`
    says which are formed.

    Parameters
    ----------
    time : (n_time,) ndarray
        Sample times, s.
    dofs : tuple of str
        Dof labels (rows).
    displacement, velocity, acceleration : (n_dof, n_time) ndarray or None
        m, m/s, m/s² for translations; rad, rad/s, rad/s² for rotations.
    outputs : dict of str to (n_time,) ndarray, optional
        Derived outputs (``"suspension.force"``, ``"body.front.velocity"``,
        ``"road.transmitted_force"``).
    output_units : dict of str to str, optional
        The unit of each output.
    dof_kinds : tuple of str, optional
        ``"translation"`` or ``"rotation"`` per dof.
    method, hold : str, optional
        The solver path and the input hold used.
    model : str, optional
        The model's name.
    info : dict, optional
        Solver details.

    Examples
    --------
    A 4 N step on a critically damped m = 1 kg, k = 400 N/m: x → F/k = 10 mm and the spring
    carries the 4 N.

    >>> import numpy as np
    >>> import vibrolab as vl
    >>> m = vl.Model("sdof")
    >>> m.add_mass("x", 1.0), m.add_spring("k", ("ground", "x"), 400.0), m.add_damper("c", ("ground", "x"), 40.0)
    ('x', 'k', 'c')
    >>> r = vl.simulate(m.build(), np.linspace(0.0, 1.0, 1001), forces={"x": vl.Step(4.0)}, outputs=["k"])
    >>> r.displacement.shape, r.n_time, sorted(r.outputs), r.output_units["k.force"]
    ((1, 1001), 1001, ['k.deformation', 'k.force'], 'N')
    >>> round(float(r["x"][-1]), 6), round(float(r.outputs["k.force"][-1]), 4)
    (0.01, 4.0)
    """

    time: np.ndarray
    dofs: tuple
    displacement: np.ndarray | None
    velocity: np.ndarray | None
    acceleration: np.ndarray | None
    outputs: dict = field(default_factory=dict)
    output_units: dict = field(default_factory=dict)
    dof_kinds: tuple = ()
    method: str = "exact"
    hold: str = "linear"
    model: str = ""
    info: dict = field(default_factory=dict)

    @property
    def n_time(self) -> int:
        return int(self.time.size)

    def __getitem__(self, label: str) -> np.ndarray:
        """Displacement of a dof, or a derived output, by name."""
        if label in self.dofs:
            raw = self.__dict__["displacement"]
            if raw is not None and not isinstance(raw, Deferred):
                return raw[self.dofs.index(label)]  # a view, as before
            return self.dof_response([label])[0]
        if label in self.outputs:
            return self.outputs[label]
        raise KeyError(f"{label!r}: not a dof {list(self.dofs)} nor an output {sorted(self.outputs)}")

    def dof_response(self, dofs, quantity: str = "displacement") -> np.ndarray:
        """(len(dofs), n_time) array of ``quantity`` at the dofs named; a deferred quantity
        forms just those rows (and is not kept)."""
        if quantity not in QUANTITIES:
            raise KeyError(f"quantity {quantity!r}: choose from {QUANTITIES}")
        missing = [d for d in dofs if d not in self.dofs]
        if missing:
            raise KeyError(f"{missing[0]!r}: not a dof {list(self.dofs)}")
        idx = [self.dofs.index(d) for d in dofs]
        raw = self.__dict__[quantity]
        if raw is None:
            raise KeyError(f"{quantity}: not computed (not in the quantities asked for)")
        if isinstance(raw, Deferred):
            return raw.rows(np.asarray(idx, dtype=int))
        return raw[idx]

    def formed(self) -> tuple:
        """The dof quantities formed as (n_dof, n_time) arrays so far."""
        return tuple(q for q in QUANTITIES if self.__dict__[q] is not None and not isinstance(self.__dict__[q], Deferred))

    def __getstate__(self):
        return {k: (getattr(self, k) if k in QUANTITIES else dict(v) if k == "outputs" else v)
                for k, v in self.__dict__.items()}

    def __setstate__(self, state):
        self.__dict__.update(state)

    def units(self, quantity: str = "displacement") -> list[str]:
        base = {"displacement": ("m", "rad"), "velocity": ("m/s", "rad/s"), "acceleration": ("m/s**2", "rad/s**2")}[quantity]
        return [base[k == "rotation"] for k in (self.dof_kinds or ("translation",) * len(self.dofs))]

    def summary_table(self):
        """Rows (name, quantity, unit, peak, rms) for every dof quantity and output."""
        rows = []
        for q in QUANTITIES:
            arr = getattr(self, q)
            if arr is None:
                continue
            for i, d in enumerate(self.dofs):
                x = arr[i]
                rows.append((d, q, self.units(q)[i], float(np.max(np.abs(x))), float(np.sqrt(np.mean(x * x)))))
        for name, x in self.outputs.items():
            rows.append((name, "output", self.output_units.get(name, ""), float(np.max(np.abs(x))), float(np.sqrt(np.mean(x * x)))))
        return rows

    def summary(self) -> str:
        """Human text: the time axis and peak/RMS of every dof quantity and output."""
        t = self.time
        lines = [f"{self.model or 'time response'}: {t.size} samples, {t[0]:g}–{t[-1]:g} s ({self.method}, hold {self.hold})"]
        for name, q, unit, peak, rms in self.summary_table():
            lines.append(f"  {name:24s} {q:13s} peak {peak:.5g} {unit}, rms {rms:.5g} {unit}")
        return "\n".join(lines)

    def to_dict(self, arrays: bool = False) -> dict:
        """JSON-ready summary: time axis, peak and RMS per dof and output; arrays if asked."""
        t = self.time
        d = {
            "model": self.model,
            "method": self.method,
            "hold": self.hold,
            "time": {
                "start_s": float(t[0]),
                "end_s": float(t[-1]),
                "n_samples": int(t.size),
                "dt_s": float((t[-1] - t[0]) / (t.size - 1)) if t.size > 1 else None,
            },
            "dofs": {},
            "outputs": {},
        }
        d.update({k: v for k, v in self.info.items() if k not in d})
        for i, label in enumerate(self.dofs):
            entry = {}
            for q in QUANTITIES:
                arr = getattr(self, q)
                if arr is None:
                    continue
                x = arr[i]
                entry[f"{q}_unit"] = self.units(q)[i]
                entry[f"peak_{q}"] = float(np.max(np.abs(x)))
                entry[f"rms_{q}"] = float(np.sqrt(np.mean(x * x)))
                entry[f"final_{q}"] = float(x[-1])
            d["dofs"][label] = entry
        for name, x in self.outputs.items():
            d["outputs"][name] = {
                "unit": self.output_units.get(name, ""),
                "peak": float(np.max(np.abs(x))),
                "rms": float(np.sqrt(np.mean(x * x))),
                "final": float(x[-1]),
            }
        if arrays:
            d["arrays"] = {"time_s": t.tolist()}
            for q in QUANTITIES:
                arr = getattr(self, q)
                if arr is not None:
                    d["arrays"][q] = {label: arr[i].tolist() for i, label in enumerate(self.dofs)}
            d["arrays"]["outputs"] = {k: v.tolist() for k, v in self.outputs.items()}
        return d

    def to_dataframe(self):
        import pandas as pd

        cols = {"time_s": self.time}
        for q in QUANTITIES:
            arr = getattr(self, q)
            if arr is not None:
                for i, label in enumerate(self.dofs):
                    cols[f"{label}.{q}"] = arr[i]
        for k, v in self.outputs.items():
            cols[k] = v
        return pd.DataFrame(cols)

    def plot(self, ax=None, *, quantity: str = "displacement", dofs=None, outputs=None):
        from ..plotting.time import plot_time_response

        return plot_time_response(self, ax=ax, quantity=quantity, dofs=dofs, outputs=outputs)




def _quantity_property(name):
    def get(self):
        raw = self.__dict__[name]
        if isinstance(raw, Deferred):
            raw = raw.full()
            self.__dict__[name] = raw
        return raw

    def put(self, value):  # only reached from the dataclass __init__ (frozen blocks the rest)
        self.__dict__[name] = value

    return property(get, put, doc=f"{name} (n_dof, n_time), formed on first access; None if not asked for")


for _q in QUANTITIES:
    setattr(TimeResponse, _q, _quantity_property(_q))
del _q
