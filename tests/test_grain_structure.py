"""Grains of many cells (Grains/Grain model = voronoi): the displacement is
continuous inside a grain, so a grain is a conforming Q1 region.

1. The default bar (80 x 8 x 8 cells, rollers on its sides, a half-sine
   velocity pulse at x = 0) made of one Voronoi grain carries the plane wave
   at the bulk speed c_p = sqrt((lambda + 2 mu) / rho) of a continuous
   lumped-mass Q1 bar: the pulse centroid reaches each gauge x / c_p after it
   leaves the driven end, within 1 %. The same bar of one-cell grains runs at
   c_eff, 3 % slower, because of the interface compliance in series
   (test_wave_in_bar.py): so the check can tell.
2. The requested mean grain size is met: the mean equivalent sphere diameter
   of the grains is within 5 % of Grains/Mean grain size, and summary.json
   reports the grains and interfaces."""

import math

from grainfrac_testing import (check, history, parameter_file,
                               pulse_centroid, relative_difference, run,
                               summary)

E, nu, rho = 60e9, 0.25, 2700.0
length, duration = 0.2, 1e-5
gauges = {"near": 0.05125, "far": 0.15125}
lam = E * nu / ((1 + nu) * (1 - 2 * nu))
mu = E / (2 * (1 + nu))
c_p = math.sqrt((lam + 2 * mu) / rho)
h_e = length / 80
k_t = 20 * E / h_e
c_eff = math.sqrt(1.0 / (1.0 / (lam + 2 * mu) + 1.0 / (k_t * h_e)) / rho)

_, output = run(parameter_file("default.prm"), [
    "Grains/Grain model=voronoi",
    "Grains/Number of grains=1",
    "Output/History interval=0",
    "Output/Write solution=false",
    "End time=4.5e-5",
])
h = history(output)
s = summary(output)
check(s["grains"] == 1 and s["interfaces"] == 0 and s["cells"] == 5120,
      "one grain of %d cells and %d interfaces" % (s["cells"], s["interfaces"]))
for name, x in gauges.items():
    velocity = h["gauge_%s_vx" % name]
    centroid = pulse_centroid(h["time"], velocity)
    travel = centroid - 0.5 * duration
    check(relative_difference(travel, x / c_p) < 0.01,
          "one grain: pulse centroid reaches gauge %s (x = %g m) after "
          "%.4e s, expected %.4e s from c_p = %.1f m/s (one-cell grains: "
          "%.4e s from c_eff = %.1f m/s)"
          % (name, x, travel, x / c_p, c_p, x / c_eff, c_eff))

size = 0.004
_, output = run(settings=[
    "Geometry/Model=box",
    "Geometry/box/Lengths=0.04, 0.02, 0.02",
    "Geometry/box/Cells per direction=40, 20, 20",
    "Grains/Grain model=voronoi",
    "Grains/Mean grain size=%g" % size,
    "Grains/Regularity=0.4",
    "Boundary conditions/Active loads=",
    "Postprocess/List of postprocessors=energy",
    "Output/Write solution=false",
    "Time stepping/Maximum number of steps=1",
])
s = summary(output)
expected = round(0.04 * 0.02 * 0.02 / (math.pi / 6 * size ** 3))
structure = s["grain_structure"]
check(s["grains"] == expected,
      "%d grains for a mean size of %g m, %d expected" % (s["grains"], size, expected))
check(relative_difference(structure["mean_equivalent_diameter"], size) < 0.05,
      "mean equivalent grain diameter %.4e m, requested %.4e m (limit 5 %%)"
      % (structure["mean_equivalent_diameter"], size))
