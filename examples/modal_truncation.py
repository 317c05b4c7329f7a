"""Modal truncation error: a truncated FRF against the full sparse solve, with and without the
static (residual-flexibility) correction.

Run:  python examples/modal_truncation.py [OUTPUT_DIR]   (shows the figure; with OUTPUT_DIR
also writes modal_truncation.png there)

A clamped steel strip (1 m, 20 × 5 mm) meshed into 100 beam elements (300 dofs).  The tip
receptance from its lowest 10 modes is compared with a sparse direct solve of
(K − ω²M + iωC) x = f at every frequency (no modes involved).  Without the correction the
truncated FRF misses the static flexibility of the 290 discarded modes: an error that does
not vanish at low frequency.  With it (Craig & Kurdila, *Fundamentals of Structural
Dynamics*, §14.3) the error falls as (ω/ω₁₁)² towards ω → 0.
"""

import sys
from pathlib import Path

import matplotlib

if len(sys.argv) > 1:
    matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

import vibrolab
from vibrolab.analysis.modal_basis import modal_basis
from vibrolab.model.frame import Frame

frame = Frame("clamped strip")
frame.add_node("root", (0.0, 0.0))
frame.add_node("tip", (1.0, 0.0))
frame.add_beam("strip", "root", "tip", section="rect:b=20mm,h=5mm", youngs_modulus=210e9, density=7850.0,
               n_elements=100)
frame.support("root", "clamped")
frame.set_rayleigh_damping(0.0, 2e-5)
beam = frame.build()

basis = modal_basis(beam, 10)  # the 10 lowest modes, once, for both truncated FRFs
fn = basis.natural_frequencies_hz
f = np.geomspace(0.05 * fn[0], 1.1 * fn[-1], 600)

# full solve: one sparse LU of the dynamic stiffness per frequency
K, M, C = (sp.csc_matrix(a) for a in (beam.stiffness_matrix, beam.mass_matrix, beam.damping_matrix))
tip = beam.dofs.index("tip.uy")
b = np.zeros(beam.n_dof, dtype=complex)
b[tip] = 1.0
full = np.array([splu((K - (2 * np.pi * x) ** 2 * M + 2j * np.pi * x * C).tocsc()).solve(b)[tip] for x in f])

curves = {}
for corr in (False, True):
    h = vibrolab.truncated_frequency_response(beam, f, basis=basis, inputs="tip.uy", outputs="tip.uy",
                                              static_correction=corr)
    curves[corr] = h.values[0, 0]
err = {corr: np.abs(v - full) / np.abs(full) for corr, v in curves.items()}
low = f < 0.5 * fn[0]
print(f"{beam.n_dof} dofs, 10 modes kept, f1 = {fn[0]:.3f} Hz, f10 = {fn[-1]:.1f} Hz")
print(f"below f1/2: max relative error {err[False][low].max():.1e} without, {err[True][low].max():.1e} with "
      "the static correction")

fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
ax1.loglog(f, np.abs(full), "k", lw=2.5, label="full sparse solve (300 dofs)")
ax1.loglog(f, np.abs(curves[False]), "C1--", label="10 modes")
ax1.loglog(f, np.abs(curves[True]), "C0:", lw=2, label="10 modes + static correction")
ax1.set_ylabel("|tip receptance| [m/N]")
ax1.legend(fontsize=8)
ax2.loglog(f, err[False], "C1", label="10 modes")
ax2.loglog(f, err[True], "C0", label="10 modes + static correction")
for x in fn:
    ax2.axvline(x, color="0.8", lw=0.6, zorder=0)
ax2.set_xlabel("frequency [Hz] (grey: retained natural frequencies)")
ax2.set_ylabel("relative error")
ax2.legend(fontsize=8)
fig.suptitle("Modal truncation error, clamped strip, tip force → tip displacement")
fig.tight_layout()
if len(sys.argv) > 1:
    from vibrolab.io.atomic import atomic_path

    out = Path(sys.argv[1]) / "modal_truncation.png"
    with atomic_path(out) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    print("wrote", out)
else:
    plt.show()
