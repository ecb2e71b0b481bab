"""Spalling bar: what moves its first spall plane away from 1-D theory
(issue 14, doc/validation.md, "Convergence and dispersion"). With
Poisson's ratio 0 the bar of parameter_files/spalling_bar.prm has no lateral inertia, and a plane
wave sees GrainFrac's grains and interfaces as the 1-D chain of
contrib/spalling_chain.py: springs E A / h and k_t A (k_t = 20 E / h)
between lumped masses rho A h / 2, the same bilinear tension law, the same
central difference. Asserted on the brittle bar (G_I = 0.5 J/m^2) with two
pulses, the file's (20 MPa, 8 us rise) and a sharp one (15 MPa, 4 us rise,
where the lattice's dispersion puts the plane two cells short of
theory): the free-surface velocity equals the chain's until the chain
spalls, within 1 % of its peak (the two time steps differ: the chain's
stable step is its own), and the first spall plane of the `spalling test'
is the chain's first broken interface, within half a cell. So what the
3-D bar with Poisson's ratio 0 adds to 1-D theory is the lattice's
dispersion and nothing else; lateral inertia (Poisson's ratio 0.25, the
file's) is the rest (doc/validation.md). With half the consistent mass
(Time stepping/Consistent mass fraction = 0.5) the bar is the chain of the
same blended mass too, and the sharp pulse's plane, two cells short with
the lumped mass, comes within one cell of theory."""

import math
import os
import sys

import numpy as np

from grainfrac_testing import check, history, parameter_file, run

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                os.pardir, "contrib"))
import spalling_chain  # noqa: E402

E, rho, t_c, G_I, T = 60e9, 2700.0, 10e6, 0.5, 4e-5
length, cells = 0.4, 160
cell = length / cells
speed = math.sqrt(E / (rho * (1 + 1 / 20.0)))

planes = {}
for amplitude, rise, beta in ((20e6, 8e-6, 0), (15e6, 4e-6, 0),
                              (15e6, 4e-6, 0.5)):
    _, output = run(parameter_file("spalling_bar.prm"), [
        "Time stepping/Consistent mass fraction=%g" % beta,
        "Grains/Poisson's ratio=0",
        "Interfaces/cohesive mixed mode/Mode I fracture energy=%g" % G_I,
        "Interfaces/cohesive mixed mode/Mode II fracture energy=%g" %
        (5 * G_I),
        "Boundary conditions/traction/Traction=%g; 0; 0" % amplitude,
        "Boundary conditions/traction/Pulse/Rise time=%g" % rise,
        "Output/Write solution=false",
    ])
    h = history(output)
    chain = spalling_chain.Chain(cells, cell, E, rho, t_c, G_I,
                                 consistent_fraction=beta)
    model = chain.simulate(amplitude, rise, T, h["time"][-1])
    check(model["spall_distance"] is not None, "the chain spalls")
    times = np.array(h["time"])
    before = times < model["spall_time"]
    velocity = np.array(h["free_surface_velocity"])[before]
    expected = np.interp(times[before], model["time"],
                         model["free_end_velocity"])
    difference = np.abs(velocity - expected).max() / expected.max()
    check(difference < 0.01,
          "%.0f MPa, %.0f us rise, consistent mass fraction %g: free-surface "
          "velocity against the chain's until it spalls at %.1f us: largest "
          "difference %.2f %% of its %.3f m/s peak" % (
              amplitude / 1e6, rise * 1e6, beta,
                             model["spall_time"] * 1e6, 100 * difference,
                             expected.max()))
    plane = h["spall_distance_1"][-1]
    theory = t_c * speed * (T - rise) / (2 * amplitude)
    check(abs(plane - model["spall_distance"]) < cell / 2,
          "first spall plane %.1f mm from the free end, the chain's %.1f mm "
          "(1-D theory %.1f mm: %+.1f cells)" % (
              1e3 * plane, 1e3 * model["spall_distance"], 1e3 * theory,
              (plane - theory) / cell))
    planes[amplitude, beta] = (plane - theory) / cell

# Half the consistent mass cancels most of the lumped lattice's dispersion:
# the sharp pulse's plane, two cells short with the lumped mass, comes
# within one cell of 1-D theory.
blended, lumped = planes[15e6, 0.5], planes[15e6, 0]
check(abs(blended) < 1 and abs(blended) < abs(lumped) - 1,
      "15 MPa, 4 us rise: the plane is %+.1f cells from 1-D theory with the "
      "blended mass, %+.1f with the lumped one" % (blended, lumped))
