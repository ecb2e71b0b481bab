"""Elastic wave in a bar of bonded grains (METHOD 5.1), the shipped default
case. The bar's sides are rollers, so the half-sine velocity pulse driven at
x = 0 is a plane wave in uniaxial strain. Across faces normal to x the
interfaces act in series with the grains:

    1/M_eff = 1/M + 1/(k_t h),  c_eff = sqrt(M_eff / rho),

and the particle velocity of the wave equals the driven velocity.

Arrival time is the centroid of the velocity pulse, sum t v / sum v: for a
linear, lossless, dispersive medium it travels exactly at the group velocity
at zero frequency, which is c_eff, whereas the peak drifts as the discrete
lattice disperses the pulse. Asserted: the centroid reaches each gauge
x / c_eff after it leaves the driven end (at T/2) within 1 %, and the peak
particle velocity equals the driven amplitude within 3 %. The bulk speed
c_p differs from c_eff by 3 %, so the test can tell whether the interfaces
act in series with the grains."""

import math

from grainfrac_testing import (check, history, parameter_file, peak_time,
                               pulse_centroid, relative_difference, run)

E, nu, rho = 60e9, 0.25, 2700.0
stiffness_factor = 20.0
length, cells_along_x = 0.2, 80
amplitude, duration = 1.0, 1e-5
gauges = {"near": 0.05125, "far": 0.15125}

settings = [
    "Grains/Young's modulus=%g" % E,
    "Grains/Poisson's ratio=%g" % nu,
    "Grains/Density=%g" % rho,
    "Interfaces/Normal stiffness factor=%g" % stiffness_factor,
    "Geometry/box/Lengths=%g, 0.02, 0.02" % length,
    "Geometry/box/Cells per direction=%d, 8, 8" % cells_along_x,
    "Boundary conditions/velocity/Velocity=%g; 0; 0" % amplitude,
    "Boundary conditions/velocity/Pulse/Duration=%g" % duration,
    "Output/History interval=0",
    "Output/Write solution=false",
    "End time=4.5e-5",
]
_, output = run(parameter_file("default.prm"), settings)
h = history(output)

lam = E * nu / ((1 + nu) * (1 - 2 * nu))
mu = E / (2 * (1 + nu))
M = lam + 2 * mu
h_e = length / cells_along_x
k_t = stiffness_factor * E / h_e
M_eff = 1.0 / (1.0 / M + 1.0 / (k_t * h_e))
c_eff = math.sqrt(M_eff / rho)
c_p = math.sqrt(M / rho)
print("c_eff = %.2f m/s, c_p = %.2f m/s" % (c_eff, c_p))

# The driven end is a plane of nodes at x = 0 moving with the half-sine, whose
# centroid is at duration / 2. The run ends before the reflection from the
# free end x = L reaches the far gauge.
for name, x in gauges.items():
    velocity = h["gauge_%s_vx" % name]
    centroid = pulse_centroid(h["time"], velocity)
    travel = centroid - 0.5 * duration
    check(relative_difference(travel, x / c_eff) < 0.01,
          "pulse centroid reaches gauge %s (x = %g m) after %.4e s, expected "
          "%.4e s from c_eff (c_p would give %.4e s)"
          % (name, x, travel, x / c_eff, x / c_p))
    _, peak = peak_time(h["time"], velocity)
    check(relative_difference(peak, amplitude) < 0.03,
          "peak particle velocity at %s is %.4f m/s, driven %.4f m/s"
          % (name, peak, amplitude))
