"""The result of :func:`vibrolab.analysis.frequency.frequency_response` (which re-exports it):
:class:`FrequencyResponse`, a complex FRF matrix over frequency."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._fields import KeyedDict


@dataclass(frozen=True)
class FrequencyResponse(KeyedDict):
    """A complex FRF matrix over frequency, returned by :func:`frequency_response`.

    Parameters
    ----------
    frequency_hz : (n_f,) ndarray
        Frequencies, Hz.
    values : (n_outputs, n_inputs, n_f) complex ndarray
        The FRFs; ``frf[output, input]`` gives one (n_f,) row.
    inputs, outputs : tuple of str
        The names of the columns and rows.
    quantity : str
        ``"receptance"``, ``"mobility"`` or ``"accelerance"``.
    units : str or list of list of str
        One string when every pair has the same unit, else a nested list
        (n_outputs × n_inputs); :meth:`unit` gives one pair's.
    method : str, optional
        The exact solver path that produced it.
    model_name : str, optional
        The model's name.

    Examples
    --------
    >>> import vibrolab as vl
    >>> frf = vl.frequency_response(vl.load_model("quarter-car-2dof"), [0.0, 1.0], inputs=["road"])
    >>> frf.outputs, frf.inputs, frf.unit("body", "road")
    (('body', 'wheel'), ('road',), 'm/m')
    >>> float(abs(frf["body", "road"][0]))       # a static road lift moves the body as much
    1.0
    """

    frequency_hz: np.ndarray
    values: np.ndarray
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    quantity: str
    units: object
    method: str = ""
    model_name: str = ""

    @property
    def frequency(self) -> np.ndarray:
        """Circular frequency (rad/s)."""
        return 2.0 * np.pi * self.frequency_hz

    @property
    def magnitude(self) -> np.ndarray:
        return np.abs(self.values)

    @property
    def phase(self) -> np.ndarray:
        """Phase angle (rad) in (−π, π]."""
        return np.angle(self.values)

    def unit(self, output: str, input: str) -> str:
        if isinstance(self.units, str):
            return self.units
        return self.units[self.outputs.index(output)][self.inputs.index(input)]

    def __getitem__(self, key):
        """``frf["body", "road"]`` → the complex FRF (n_frequencies,) of one pair."""
        out, inp = key
        try:
            return self.values[self.outputs.index(out), self.inputs.index(inp)]
        except ValueError:
            raise KeyError(key) from None

    def summary(self) -> str:
        """The peak magnitude of each output/input pair and where it is."""
        f = self.frequency_hz
        lines = [f"{self.model_name or 'model'}: {self.quantity} ({self.method or 'exact'} solve), {len(f)} frequencies "
                 f"{f[0]:.4g}–{f[-1]:.4g} Hz" if len(f) else f"{self.model_name or 'model'}: {self.quantity}, no frequencies"]
        mag = self.magnitude
        for i, out in enumerate(self.outputs):
            for j, inp in enumerate(self.inputs):
                if len(f):
                    k = int(np.argmax(mag[i, j]))
                    lines.append(f"  {out}/{inp}: peak {mag[i, j, k]:.4g} {self.unit(out, inp)} at {f[k]:.4g} Hz")
        return "\n".join(lines)

    JSON_KEYS = {
        "model": "model_name",
        "quantity": "quantity",
        "method": "method",
        "inputs": lambda r: list(r.inputs),
        "outputs": lambda r: list(r.outputs),
        "units": "units",
        "frequency_hz": lambda r: r.frequency_hz.tolist(),
        "magnitude": lambda r: r.magnitude.tolist(),
        "phase_rad": lambda r: r.phase.tolist(),
    }

    def to_dataframe(self):
        """One row per frequency (index ``frequency_hz``), one complex column per pair named
        ``"<output>/<input>"`` (``df.abs()`` is the magnitude, ``numpy.angle(df)`` the phase)."""
        import pandas as pd

        cols = {f"{o}/{i}": self.values[a, b] for a, o in enumerate(self.outputs) for b, i in enumerate(self.inputs)}
        return pd.DataFrame(cols, index=pd.Index(self.frequency_hz, name="frequency_hz"))

    def plot(self, ax=None, **kwargs):
        """Magnitude and phase (:func:`vibrolab.plotting.modes.plot_frequency_response`)."""
        from ..plotting.modes import plot_frequency_response

        return plot_frequency_response(self, ax=ax, **kwargs)
