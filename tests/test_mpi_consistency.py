"""Results do not depend on the number of MPI ranks, bit for bit: history.csv
is identical byte for byte on 1, 2 and 3 ranks, and so is every entry of
summary.json but the timings and the rank count. Every node sums its forces
in an order its cell fixes, and every global sum is exact (ExactSum), so
that nothing is left to the partition.

Seven runs, each reduced to seconds:
- a Weibull bar (lambda = 3, 4,000 grains) pushed together and sheared at
  one end: damage, tensile and shear cracks, penalty contact and Coulomb
  friction, the case in which a point on its onset surface would tip either
  way if the sums were not reproducible;
- the same with the blended mass (Consistent mass fraction = 0.5), whose
  cells at the prescribed end have blocks of their own;
- the elastic default case;
- the prism of randomly perturbed grains of uniaxial_compression_irregular.prm
  (general, non-affine cells, mass damping);
- the Brazilian disc of brazilian_disc.prm (curved boundary, arc loads);
- the sheared bar again, of 150 Voronoi grains of two phases (grains of
  many cells split between the ranks);
- and of 150 grains that break (Intragranular cracks), with Weibull moduli
  and a fifth of the boundaries cracked at the start: the draws per grain
  and per boundary must not depend on the partition either."""

import os

from grainfrac_testing import check, history, parameter_file, run, summary

TIMING = ("wall_time", "ns_per_cell_step", "step_ns_per_cell_step",
          "loop_ns_per_cell_step",
          "setup_time", "ranks")


def history_text(output):
    with open(os.path.join(output, "history.csv"), "rb") as stream:
        return stream.read()


def identical_on_ranks(name, settings, what):
    outputs = {ranks: run(parameter_file(name), settings, ranks=ranks)[1]
               for ranks in (1, 2, 3)}
    for ranks in (2, 3):
        check(summary(outputs[ranks])["ranks"] == ranks,
              "%s: the run used %d ranks" % (what, ranks))
        check(history_text(outputs[ranks]) == history_text(outputs[1]),
              "%s: history.csv on %d ranks equals the one on 1 rank byte for "
              "byte (%d bytes)" % (what, ranks, len(history_text(outputs[1]))))
        differing = [key for key, value in summary(outputs[1]).items()
                     if key not in TIMING and summary(outputs[ranks])[key] != value]
        check(not differing,
              "%s: summary.json on %d ranks equals the one on 1 rank in every "
              "non-timing entry%s" % (what, ranks,
                                      " (differs: %s)" % differing if differing else ""))
    return history(outputs[1])


sheared = identical_on_ranks(
    "pulled_bar_weibull.prm",
    ["End time=2.5e-5",
     "Output/Write solution=false",
     "Boundary conditions/velocity/Components=x, y",
     "Boundary conditions/velocity/Velocity=-1; 6; 0"],
    "sheared Weibull bar")
# The case must exercise what it is chosen for.
check(sheared["shear_cracks"][-1] > 0 and sheared["tensile_cracks"][-1] > 0
      and max(sheared["contact_energy"]) > 0
      and sheared["friction_dissipation"][-1] > 0,
      "sheared Weibull bar: %d shear and %d tensile cracks, contact energy up "
      "to %.3e J, friction dissipation %.3e J" % (
          sheared["shear_cracks"][-1], sheared["tensile_cracks"][-1],
          max(sheared["contact_energy"]), sheared["friction_dissipation"][-1]))

# The blended mass (Time stepping/Consistent mass fraction): its blocks are
# per cell, those of the cells with prescribed components of their own.
blended = identical_on_ranks(
    "pulled_bar_weibull.prm",
    ["End time=2.5e-5",
     "Output/Write solution=false",
     "Time stepping/Consistent mass fraction=0.5",
     "Boundary conditions/velocity/Components=x, y",
     "Boundary conditions/velocity/Velocity=-1; 6; 0"],
    "sheared Weibull bar, blended mass")
check(blended["shear_cracks"][-1] > 0 and blended["tensile_cracks"][-1] > 0,
      "sheared Weibull bar, blended mass: %d shear and %d tensile cracks" % (
          blended["shear_cracks"][-1], blended["tensile_cracks"][-1]))

identical_on_ranks("default.prm",
                   ["End time=2.5e-5", "Output/Solution interval=1e-5"],
                   "elastic default case")
identical_on_ranks("uniaxial_compression_irregular.prm",
                   ["Time stepping/Maximum number of steps=400",
                    "Output/Write solution=false"],
                   "perturbed prism")
identical_on_ranks("brazilian_disc.prm",
                   ["Time stepping/Maximum number of steps=400",
                    "Output/Write solution=false", "Output/Write cracks=false"],
                   "Brazilian disc")
# Voronoi grains of many cells split between the ranks: the tied nodes of a
# grain sum their copies' forces across the partition.
voronoi = identical_on_ranks(
    "pulled_bar_weibull.prm",
    ["End time=2.5e-5",
     "Output/Write solution=false",
     "Grains/Grain model=voronoi",
     "Grains/Number of grains=150",
     "Grains/Phase volume fractions=0.7, 0.3",
     "Boundary conditions/velocity/Components=x, y",
     "Boundary conditions/velocity/Velocity=-1; 6; 0"],
    "sheared bar of Voronoi grains")
check(voronoi["shear_cracks"][-1] + voronoi["tensile_cracks"][-1] > 0,
      "sheared bar of Voronoi grains: %d shear and %d tensile cracks" % (
          voronoi["shear_cracks"][-1], voronoi["tensile_cracks"][-1]))
breakable = identical_on_ranks(
    "pulled_bar_weibull.prm",
    ["End time=2.5e-5",
     "Output/Write solution=false",
     "Grains/Grain model=voronoi",
     "Grains/Number of grains=150",
     "Grains/Intragranular cracks=true",
     "Grains/Modulus homogeneity index=2",
     "Interfaces/Initial crack fraction=0.2",
     "Boundary conditions/velocity/Components=x, y",
     "Boundary conditions/velocity/Velocity=-1; 6; 0"],
    "sheared bar of breakable Voronoi grains")
check(breakable["initial_cracks"][-1] > 0 and
      breakable["shear_cracks"][-1] + breakable["tensile_cracks"][-1] > 0 and
      breakable["intragranular_crack_area"][-1] > 0,
      "breakable Voronoi grains: %d faces cracked at the start, %d shear and "
      "%d tensile cracks, %.3e m^2 of them inside grains" % (
          breakable["initial_cracks"][-1], breakable["shear_cracks"][-1],
          breakable["tensile_cracks"][-1],
          breakable["intragranular_crack_area"][-1]))
