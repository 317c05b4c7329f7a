"""Vibration put to work: a piezo harvester, a vibratory conveyor and a shaking table.

Run:  python examples/applications_useful_vibration.py
"""

import math

import numpy as np

from vibrolab.applications.conveyor import Conveyor, spring_set_for_ratio
from vibrolab.applications.harvester import Harvester
from vibrolab.applications.shaking_table import response_spectrum, synthetic_accelerogram

# 1. Harvester: 10 g tip mass tuned to 60 Hz, ζ = 1 %, θ = 1.5 mN/V, C_p = 40 nF, 1 m/s² base.
h = Harvester.from_damping_ratio(0.010, 0.010 * (2 * math.pi * 60) ** 2, 0.01, 1.5e-3, 40e-9)
w = h.short_circuit_frequency
R = float(h.optimal_load(w))
print(f"harvester: f_sc {h.short_circuit_frequency / 2 / math.pi:.2f} Hz, f_oc {h.open_circuit_frequency / 2 / math.pi:.2f} Hz, "
      f"R_opt {R:.0f} ohm, P {h.power(w, R) * 1e3:.3f} mW per (m/s²)²")

# 2. Conveyor: 150 kg trough at 960 rpm, springs chosen for r = 2.5, throw angle 30°.
design = spring_set_for_ratio(150.0, 960 * 2 * math.pi / 60, 2.5, n_springs=8)
c = Conveyor(150.0, design["stiffness_n_per_m"], 0.05, 0.12, 960 * 2 * math.pi / 60, math.radians(30))
s = c.summary()
print(f"conveyor: k = {design['stiffness_n_per_m']:.0f} N/m ({design['stiffness_per_spring_n_per_m']:.0f} per spring), "
      f"X = {s['trough_amplitude_m'] * 1e3:.2f} mm, throw number {s['throw_number']:.2f}, floor force {s['floor_force_amplitude_n']:.0f} N")

# 3. Shaking table: response spectrum of a synthetic accelerogram.
a = synthetic_accelerogram(20.0, 200.0, pga=3.0, seed=1)
rs = response_spectrum(a, 200.0, np.linspace(0, 4, 161), [0.05])
j = int(np.argmax(rs.spectral_acceleration_m_s2[0]))
print(f"shaking table: PGA {rs.peak_ground_acceleration_m_s2:.2f} m/s², 5 %-damped S_a peaks at "
      f"T = {rs.periods_s[j]:.3f} s with {rs.spectral_acceleration_m_s2[0, j]:.2f} m/s²")

# The shaking table's response spectrum as a figure (shown by the documentation gallery;
# fig.savefig("response_spectrum.png") keeps it).
fig = rs.plot()
