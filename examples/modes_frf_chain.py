"""Modes and FRF of a 500-mass chain with one non-proportional dashpot (vibrolab's fast paths).

Run:  python examples/modes_frf_chain.py
"""

import numpy as np

import vibrolab
from vibrolab.model.builder import Model

m = Model("500-mass chain")
for i in range(500):
    m.add_mass(f"m{i}", 1.0)
m.add_spring("k0", ("ground", "m0"), 1e4)
for i in range(1, 500):
    m.add_spring(f"k{i}", (f"m{i-1}", f"m{i}"), 1e4)
m.set_rayleigh_damping(0.05, 2e-5)  # proportional part
m.add_damper("tip_dashpot", ("m499", "ground"), 20.0)  # the non-proportional dashpot
chain = m.build()

modes = vibrolab.modal_analysis(chain, n_modes=5)
print("first natural frequencies [Hz]:", np.round(modes.natural_frequencies_hz, 4))
print("damping ratios:", np.round(modes.damping_ratios, 4), "complex modes:", modes.is_complex)

f = np.linspace(0.05, 40.0, 2000)
frf = vibrolab.frequency_response(chain, f, inputs="m499", outputs=["m0", "m499", "tip_dashpot"])
print("solver path:", frf.method, "| values shape:", frf.values.shape, "| units:", frf.units)
k = np.argmax(frf.magnitude[1, 0])
print(f"tip receptance peak {frf.magnitude[1, 0, k]:.3e} m/N at {f[k]:.3f} Hz")
ref = vibrolab.frequency_response(chain, f[::100], inputs="m499", outputs=["m0", "m499", "tip_dashpot"], method="direct")
print("max relative difference to the dense solve:", f"{np.max(np.abs(frf.values[..., ::100] - ref.values) / np.abs(ref.values)):.1e}")

# The FRFs as a figure (the documentation gallery shows it; fig.savefig("chain_frf.png") keeps it).
fig = frf.plot()
