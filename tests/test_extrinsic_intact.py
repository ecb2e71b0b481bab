"""Extrinsic insertion's starting point (issue 30): with Interfaces/Insertion
= extrinsic the specimen is one continuous body, every face between grains
tied, so a wave runs at the speed of the continuum and not at the slower
speed that the interfaces' penalty compliance gives the intrinsic model.

The default bar (rollers on its sides, a half-sine velocity pulse driven at
x = 0: a plane wave in uniaxial strain) is run both ways. The centroid of a
pulse, sum t v / sum v, travels at the zero-frequency group velocity, which
for the tied Q1 lattice with lumped mass is the continuum's

    c_p = sqrt(M / rho),  M = lambda + 2 mu,

and for the intrinsic bar c_eff = sqrt(M_eff / rho), 1/M_eff = 1/M +
1/(k_t h) (test_wave_in_bar.py). Asserted: the extrinsic centroids arrive
at x / c_p within 0.5 % (the two speeds differ by 2.4 %, so the test tells
them apart), the peak particle velocity equals the driven amplitude within
3 %, the run has no interfaces and as many tied faces as the intrinsic run
has interfaces, its stable step is longer than the intrinsic one (no
penalty stiffness: printed, the benchmark measures it), and its history on 2
ranks is the one of 1 rank, byte for byte."""

import math
import os

from grainfrac_testing import (check, history, parameter_file, pulse_centroid,
                               peak_time, relative_difference, run, summary)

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
_, extrinsic = run(parameter_file("default.prm"),
                   settings + ["Interfaces/Insertion=extrinsic"])
_, extrinsic_2 = run(parameter_file("default.prm"),
                     settings + ["Interfaces/Insertion=extrinsic"], ranks=2)
_, intrinsic = run(parameter_file("default.prm"),
                   settings + ["End time=1e-6"])

lam = E * nu / ((1 + nu) * (1 - 2 * nu))
mu = E / (2 * (1 + nu))
M = lam + 2 * mu
h_e = length / cells_along_x
c_p = math.sqrt(M / rho)
c_eff = math.sqrt(1.0 / (1.0 / M + 1.0 / (stiffness_factor * E / h_e * h_e))
                  / rho)
print("c_p = %.2f m/s, intrinsic c_eff = %.2f m/s" % (c_p, c_eff))

h = history(extrinsic)
for name, x in gauges.items():
    velocity = h["gauge_%s_vx" % name]
    travel = pulse_centroid(h["time"], velocity) - 0.5 * duration
    check(relative_difference(travel, x / c_p) < 0.005,
          "extrinsic: pulse centroid reaches gauge %s (x = %g m) after "
          "%.4e s, the continuum's c_p gives %.4e s (the intrinsic c_eff "
          "%.4e s)" % (name, x, travel, x / c_p, x / c_eff))
    _, peak = peak_time(h["time"], velocity)
    check(relative_difference(peak, amplitude) < 0.03,
          "extrinsic: peak particle velocity at %s is %.4f m/s, driven "
          "%.4f m/s" % (name, peak, amplitude))

tied, bonded = summary(extrinsic), summary(intrinsic)
check(tied["insertion"] == "extrinsic" and tied["interfaces"] == 0 and
      tied["tied_faces"] == bonded["interfaces"],
      "extrinsic: %d interfaces, %d tied faces; the intrinsic bar has %d "
      "interfaces" % (tied["interfaces"], tied["tied_faces"],
                      bonded["interfaces"]))
ratio = tied["eigenvalue_time_step_limit"] / bonded[
    "eigenvalue_time_step_limit"]
check(ratio > 1,
      "extrinsic stable step %.4e s against the intrinsic %.4e s (%.2f "
      "times longer); the tied faces, once inserted, would need %.4e s" %
      (tied["eigenvalue_time_step_limit"],
       bonded["eigenvalue_time_step_limit"], ratio,
       tied["inserted_interface_time_step_limit"]))

with open(os.path.join(extrinsic, "history.csv")) as one, \
        open(os.path.join(extrinsic_2, "history.csv")) as two:
    check(one.read() == two.read(),
          "extrinsic: history.csv on 2 ranks is that of 1 rank, byte for byte")
