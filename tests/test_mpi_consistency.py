"""Results do not depend on the number of MPI ranks beyond round-off: the
history of the default case on 2 ranks equals the one on 1 rank to 1e-9 of
the scale of each kind of quantity (energies, forces, gauge displacements,
velocities, stresses), so that a column that is zero up to round-off (the
roller reaction along z) is compared against the size of the forces."""

from grainfrac_testing import check, history, parameter_file, run, summary

settings = ["End time=2.5e-5", "Output/Solution interval=1e-5"]
_, serial = run(parameter_file("default.prm"), settings)
_, parallel = run(parameter_file("default.prm"), settings, ranks=2)

check(summary(parallel)["ranks"] == 2, "the second run used 2 ranks")
check(abs(summary(serial)["time_step"] - summary(parallel)["time_step"])
      <= 1e-10 * summary(serial)["time_step"],
      "the time step agrees (%.12e s)" % summary(serial)["time_step"])
one, two = history(serial), history(parallel)
check(len(one["time"]) == len(two["time"]), "same number of history rows")


def kind(name):
    if name.startswith("force_"):
        return "force"
    if name.startswith("gauge_"):
        return "gauge_" + name.rsplit("_", 1)[1][0]
    if name.endswith("energy") or name.endswith("work") or name.endswith("dissipation"):
        return "energy"
    return name


scales = {}
for name, values in one.items():
    scales[kind(name)] = max(scales.get(kind(name), 0.0), max(abs(v) for v in values))

worst_name, worst = "", 0.0
for name in one:
    scale = max(scales[kind(name)], 1e-30)
    difference = max(abs(a - b) for a, b in zip(one[name], two[name])) / scale
    if difference > worst:
        worst_name, worst = name, difference
check(worst < 1e-9, "largest relative difference between np=1 and np=2 is "
      "%.2e (column %s)" % (worst, worst_name or "-"))
