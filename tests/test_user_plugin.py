"""A user plugin loaded from a shared library named in the parameter file
(contrib/plugin_example/momentum.cc) adds its columns to history.csv. Its
figure is a conservation law: without loads, the central difference scheme
keeps the linear momentum sum m v exactly, so it must stay at its initial
value sum m v_0 (the initial velocity is uniform here) to round-off."""

import os

from grainfrac_testing import check, history, run

plugin = os.environ["GRAINFRAC_PLUGIN"]
density, lengths = 2700.0, (0.05, 0.01, 0.01)
v0 = (0.3, -0.2, 0.1)
_, output = run(settings=[
    "Additional shared libraries=" + plugin,
    "Postprocess/List of postprocessors=energy, momentum",
    "Geometry/box/Lengths=%g, %g, %g" % lengths,
    "Geometry/box/Cells per direction=10, 2, 2",
    "Grains/Density=%g" % density,
    # A uniform drift plus a vibration with zero mean momentum.
    "Initial conditions/Velocity=%g + 0.5*cos(pi*x/0.05); %g; %g" % v0,
    "Boundary conditions/Active loads=",
    "Output/Write solution=false",
    "Time stepping/Maximum number of steps=300",
    "End time=1",
])
h = history(output)
mass = density * lengths[0] * lengths[1] * lengths[2]
for c, axis in enumerate("xyz"):
    expected = mass * v0[c]
    values = h["momentum_" + axis]
    worst = max(abs(p - expected) for p in values) / abs(expected)
    check(worst < 1e-10, "momentum along %s stays at m v0 = %.6e kg m/s "
          "(largest relative deviation %.1e)" % (axis, expected, worst))
