"""Without damping and loads, the central difference scheme conserves the
total energy of the grain assembly (kinetic + grain strain + interface)
up to an oscillation of order (omega dt)^2 that does not drift. A free bar
with a smooth initial velocity field of zero mean (no rigid motion) is run for 2000 steps; the total
energy must stay within 0.1 % of its initial value. The same bar with the
blended mass (half lumped, half consistent) and of 12 Voronoi grains of two
phases, whose cells share their nodes, is run too."""

from grainfrac_testing import check, history, run, summary

base = [
    "Geometry/Model=box",
    "Geometry/box/Lengths=0.1, 0.02, 0.02",
    "Geometry/box/Cells per direction=20, 4, 4",
    "Initial conditions/Velocity=0.2*cos(pi*x/0.1); 0.1*cos(pi*y/0.02); "
    "0.05*cos(2*pi*z/0.02)",
    "Boundary conditions/Active loads=",
    "Output/Write solution=false",
    "Output/History interval=0",
    "Postprocess/List of postprocessors=energy",
    "End time=1",
]
steps = 2000


def check_conserved(what, settings):
    _, output = run(settings=base + settings +
                    ["Time stepping/Maximum number of steps=%d" % steps])
    h = history(output)
    check(summary(output)["steps"] == steps, "%s: ran %d steps" % (what, steps))
    total = [k + u + i for k, u, i in zip(h["kinetic_energy"],
                                            h["grain_strain_energy"],
                                            h["interface_energy"])]
    drift = max(abs(e - total[0]) for e in total) / total[0]
    check(drift < 1e-3, "%s: largest change of the total energy over %d "
          "steps is %.2e of the initial %.4e J (limit 1e-3)"
          % (what, steps, drift, total[0]))
    check(max(h["kinetic_energy"]) > 0.5 * total[0] and
          min(h["kinetic_energy"]) < 0.5 * total[0],
          "%s: energy moves between kinetic and strain forms (the test is "
          "not trivial)" % what)
    # The oscillation of the discrete energy averages out over many periods;
    # a drift would not: the means over the first and the last third must
    # agree.
    third = len(total) // 3
    first_mean = sum(total[:third]) / third
    last_mean = sum(total[-third:]) / third
    check(abs(last_mean - first_mean) / total[0] < 1e-4,
          "%s: no drift: mean energy of the last third differs from the "
          "first third by %.2e of the initial energy (limit 1e-4)"
          % (what, abs(last_mean - first_mean) / total[0]))


check_conserved("one-cell grains", [])
# The blended mass: the kinetic energy is 1/2 v^T M v of the same blocks
# the update inverts.
check_conserved("one-cell grains, blended mass",
                ["Time stepping/Consistent mass fraction=0.5"])
# Grains of many cells: 12 Voronoi grains of two phases (different E and
# density), their nodes tied (GrainNodeTies).
check_conserved("Voronoi grains", [
    "Geometry/box/Cells per direction=40, 8, 8",
    "Grains/Grain model=voronoi",
    "Grains/Number of grains=12",
    "Grains/Phase volume fractions=0.6, 0.4",
    "Grains/Young's modulus=60e9, 30e9",
    "Grains/Density=2700, 2900",
])
