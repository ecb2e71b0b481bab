"""Extrinsic insertion (issue 30): a continuous bar that breaks where its
stress reaches the strength, and nowhere else.

A bar of 16 x 4 x 4 cells (one-cell grains, Poisson's ratio 0, so that it
is in uniaxial stress) is held at x = 0 and pulled slowly at x = L (a
velocity ramped over twice the time a wave takes to cross the bar, the
peak reached long after many crossings: quasi-static). Its faces start
tied; a face is inserted when the traction from the mean stress of its two
cells reaches the tensile strength t_c, and then softens linearly to zero
over the separation 2 G_I / t_c. Asserted:

- before anything is inserted the bar is the continuum: the reaction at the
  fixed end follows E A u / L (to 2 % of the peak once the wave has crossed
  a few times),
- the largest reaction is t_c A within 2 % (a cohesive bar breaks at its
  strength, and extrinsic insertion adds no compliance to the way there),
- a whole cross-section breaks (its 16 faces become tensile cracks) and the
  fracture dissipation reaches G_I A,
- the energy balance closes through insertion and softening: the error
  stays within 1e-3 of the external work,
- the run on 2 and 3 ranks gives history.csv byte for byte,
- the Weibull bar of parameter_files/pulled_bar_weibull.prm, extrinsic,
  pulled fast enough to break in many places: its energy balance closes
  within 1e-3 of the work, and its history on 3 ranks is that of 1 rank,
  byte for byte."""

import os

from grainfrac_testing import check, history, parameter_file, run, summary

E, rho, t_c, G_I = 60e9, 2700.0, 10e6, 50.0
length, width = 0.04, 0.01
area = width * width
velocity, rise = 0.1, 2e-5


def pulled_bar(ranks=1):
    _, output = run(ranks=ranks, settings=[
        "Interfaces/Insertion=extrinsic",
        "Interfaces/Law=cohesive mixed mode",
        "Interfaces/cohesive mixed mode/Tensile strength=%g" % t_c,
        "Interfaces/cohesive mixed mode/Cohesion=%g" % (3 * t_c),
        "Interfaces/cohesive mixed mode/Mode I fracture energy=%g" % G_I,
        "Grains/Young's modulus=%g" % E,
        "Grains/Poisson's ratio=0",
        "Grains/Density=%g" % rho,
        "Geometry/Model=box",
        "Geometry/box/Lengths=%g, %g, %g" % (length, width, width),
        "Geometry/box/Cells per direction=16, 4, 4",
        "Boundary conditions/Active loads=fixed, velocity",
        "Boundary conditions/fixed/Boundary ids=0",
        "Boundary conditions/velocity/Boundary ids=1",
        "Boundary conditions/velocity/Components=x",
        "Boundary conditions/velocity/Velocity=%g; 0; 0" % velocity,
        "Boundary conditions/velocity/Pulse/Shape=ramp",
        "Boundary conditions/velocity/Pulse/Rise time=%g" % rise,
        "Postprocess/List of postprocessors=energy, boundary forces, "
        "crack statistics",
        "Output/Write solution=false",
        "Output/History interval=5e-7",
        "End time=2.5e-4",
    ])
    return output


output = pulled_bar()
h = history(output)
s = summary(output)
reaction = [-f for f in h["force_fixed_x"]]
peak = max(reaction)
check(abs(peak - t_c * area) < 0.02 * t_c * area,
      "largest reaction %.1f N, t_c A = %.1f N (%.2f %%)"
      % (peak, t_c * area, 100 * (peak / (t_c * area) - 1)))

# The continuum until the first insertion: the reaction against E A u / L,
# u the pulled end's displacement (the integral of the ramped velocity),
# once the wave has crossed the bar a few times.
first = next(i for i, n in enumerate(h["damaged_interfaces"]) if n > 0)
worst = 0.0
for i in range(first):
    t = h["time"][i]
    if t < 2 * rise:
        continue
    u = velocity * (t - rise / 2) if t > rise else velocity * t * t / (2 * rise)
    worst = max(worst, abs(reaction[i] - E * area * u / length))
check(worst < 0.02 * peak,
      "before the first insertion the reaction follows E A u / L within "
      "%.2f %% of its peak" % (100 * worst / peak))

dissipated = h["fracture_dissipation_tension"][-1] + \
    h["fracture_dissipation_shear"][-1]
check(h["tensile_cracks"][-1] >= 16 and dissipated >= 0.99 * G_I * area,
      "%d tensile cracks (a section is 16), fracture dissipation %.4e J "
      "against G_I A = %.4e J" % (h["tensile_cracks"][-1], dissipated,
                                  G_I * area))
work = max(abs(w) for w in h["external_work"])
imbalance = max(abs(e) for e in h["energy_balance_error"])
check(imbalance < 1e-3,
      "energy balance error at most %.2e of the work (%.3e J)"
      % (imbalance, work))
print("inserted interfaces at the end: %d of %d tied faces; time step %.3e s"
      " (continuum %.3e s, every face inserted %.3e s)"
      % (s["interfaces"], s["tied_faces"], s["time_step"],
         s["eigenvalue_time_step_limit"],
         s["inserted_eigenvalue_time_step_limit"]))

with open(os.path.join(output, "history.csv")) as stream:
    one_rank = stream.read()
for ranks in (2, 3):
    with open(os.path.join(pulled_bar(ranks), "history.csv")) as stream:
        check(stream.read() == one_rank,
              "history.csv on %d ranks is that of 1 rank, byte for byte"
              % ranks)

# The Weibull bar: insertions on many steps, faces split between ranks.
weibull = {}
for ranks in (1, 3):
    _, weibull[ranks] = run(parameter_file("pulled_bar_weibull.prm"), [
        "Interfaces/Insertion=extrinsic", "Output/Write solution=false"],
        ranks=ranks)
w = history(weibull[1])
inserted = summary(weibull[1])["interfaces"]
imbalance = max(abs(e) for e in w["energy_balance_error"][5:])
check(inserted > 1000 and w["tensile_cracks"][-1] > 16 and imbalance < 1e-3,
      "Weibull bar: %d faces inserted, %d tensile cracks, energy balance "
      "error at most %.2e of the work" % (inserted, w["tensile_cracks"][-1],
                                         imbalance))
with open(os.path.join(weibull[1], "history.csv")) as one, \
        open(os.path.join(weibull[3], "history.csv")) as three:
    check(one.read() == three.read(),
          "Weibull bar: history.csv on 3 ranks is that of 1 rank, byte for "
          "byte")
