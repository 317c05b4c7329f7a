"""Quarter car over a 6 cm bump at 36 km/h: exact linear response, then the same with a tyre
that can lift off (a unilateral contact preloaded by gravity) and a bilinear damper.

    python examples/simulate_quarter_car.py
"""

import numpy as np

import vibrolab
from vibrolab.analysis.nonlinear import BilinearDamper, Gap

m = vibrolab.Model("quarter car")
m.add_mass("body", 290.0)
m.add_mass("wheel", 40.0)
m.add_base("road")
m.add_spring("suspension", ("wheel", "body"), 2.0e4)
m.add_damper("suspension", ("wheel", "body"), 1.5e3)
m.add_spring("tyre", ("road", "wheel"), 1.9e5)
system = m.build()

t = np.arange(0.0, 2.0, 1e-3)
speed, length, height = 10.0, 0.5, 0.06  # m/s, m, m: a half-cosine bump
x = speed * t - 1.0
road = np.where((x > 0) & (x < length), 0.5 * height * (1 - np.cos(2 * np.pi * x / length)), 0.0)

linear = vibrolab.simulate(system, t, base={"road": road}, outputs=["suspension", "tyre"])
static = (290.0 + 40.0) * 9.81 / 1.9e5  # static tyre deflection, m
nonlinear = vibrolab.simulate_nonlinear(
    system, t, base={"road": road},
    nonlinear_elements=[Gap(on="tyre", stiffness=1.9e5, gap=-static, replace=True),
                        BilinearDamper(on="suspension", rebound=2.2e3, jounce=0.8e3, replace=True)],
    outputs=["tyre", "suspension"])

for name, r in (("linear", linear), ("lift-off + bilinear damper", nonlinear)):
    tyre_total = -1.9e5 * static + r.outputs["tyre.force"]  # tension positive
    print(f"{name:28s} peak body acceleration {np.max(np.abs(r.acceleration[0])):6.2f} m/s²,"
          f" min tyre load {-np.max(tyre_total):8.1f} N, time with no tyre load {np.sum(tyre_total >= -1e-9) * 1e-3:.3f} s")

# Body acceleration of the nonlinear run as a figure (shown by the documentation gallery;
# fig.savefig("quarter_car_bump.png") keeps it).
fig = nonlinear.plot(quantity="acceleration", dofs=["body"])
