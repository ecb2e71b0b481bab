"""Results do not depend on the number of MPI ranks beyond round-off: the
history on 2 ranks equals the one on 1 rank to 1e-9 of the scale of each
kind of quantity (energies, forces, gauge displacements, velocities,
stresses), so that a column that is zero up to round-off (the roller
reaction along z) is compared against the size of the forces. Three runs: the
elastic default case (1e-9), the fracturing bar of pulled_bar_weibull.prm
(Weibull strengths, faces on the partition boundary damaging; 1e-6, see
below), whose crack counts must agree exactly, and the prism of randomly
perturbed grains of uniaxial_compression.prm in its elastic range (1e-9)."""

from grainfrac_testing import check, history, parameter_file, run, summary


def compare(name, settings):
    _, serial = run(parameter_file(name), settings)
    _, parallel = run(parameter_file(name), settings, ranks=2)
    return serial, parallel


def kind(name):
    if name.startswith("force_"):
        return "force"
    if name.startswith("gauge_"):
        return "gauge_" + name.rsplit("_", 1)[1][0]
    if name.endswith("energy") or name.endswith("work") or name.endswith("dissipation"):
        return "energy"
    return name


def compare_histories(serial, parallel, what, tolerance):
    check(abs(summary(serial)["time_step"] - summary(parallel)["time_step"])
          <= 1e-10 * summary(serial)["time_step"],
          "%s: the time step agrees (%.12e s)" % (what, summary(serial)["time_step"]))
    one, two = history(serial), history(parallel)
    check(len(one["time"]) == len(two["time"]), "%s: same number of history rows" % what)
    # energy_balance_error is already a fraction of the energy scale.
    scales = {"energy_balance_error": 1.0}
    for name, values in one.items():
        if kind(name) != "energy_balance_error":
            scales[kind(name)] = max(scales.get(kind(name), 0.0),
                                     max(abs(v) for v in values))
    worst_name, worst = "", 0.0
    for name in one:
        scale = max(scales[kind(name)], 1e-30)
        difference = max(abs(a - b) for a, b in zip(one[name], two[name])) / scale
        if difference > worst:
            worst_name, worst = name, difference
    check(worst < tolerance, "%s: largest relative difference between np=1 and "
          "np=2 is %.2e (column %s, limit %g)" % (what, worst, worst_name or "-",
                                                  tolerance))
    return one, two


serial, parallel = compare("default.prm",
                           ["End time=2.5e-5", "Output/Solution interval=1e-5"])
check(summary(parallel)["ranks"] == 2, "the second run used 2 ranks")
compare_histories(serial, parallel, "elastic default case", 1e-9)

serial, parallel = compare("pulled_bar_weibull.prm",
                           ["End time=2.5e-5", "Output/Write solution=false"])
# The nodal forces of a face batch are summed in another order on 2 ranks, so
# the jumps differ in the last bits; a point that sits on its onset surface
# within round-off may then start to damage one step apart. That changes the
# dissipation in the 8th digit, not the crack pattern.
one, two = compare_histories(serial, parallel, "fracturing bar", 1e-6)
counts = ["damaged_interfaces", "tensile_cracks", "shear_cracks"]
check(all(one[c] == two[c] for c in counts) and one["tensile_cracks"][-1] > 0,
      "fracturing bar: identical crack counts on 1 and 2 ranks (%d damaged, "
      "%d tensile, %d shear at the end)" % tuple(one[c][-1] for c in counts))

# Randomly perturbed grain vertices (Geometry/box/Vertex perturbation) are the
# same mesh on any number of ranks.
serial, parallel = compare("uniaxial_compression.prm",
                           ["End time=3e-4", "Output/Write solution=false"])
compare_histories(serial, parallel, "perturbed prism", 1e-9)
