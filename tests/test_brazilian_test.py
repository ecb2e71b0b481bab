"""The `brazilian test' postprocessor reports the indirect tensile stress
2 P / (pi D t) of the disc: D and t taken from the mesh must be the disc's
(50 mm, 10 mm), P must be the force of the driven arc, and the peak in
summary.json must be the largest value of the column. Checked to 1e-10 (the
13 digits of history.csv) on the first 0.1 ms of
parameter_files/brazilian_disc.prm against the arc force
that the `boundary forces' postprocessor writes. Then the split by crack
(Split crack span), below."""

import math

from grainfrac_testing import check, history, parameter_file, run, summary

diameter, thickness = 0.05, 0.01
_, output = run(parameter_file("brazilian_disc.prm"), [
    "End time=1e-4",
    "Output/Write solution=false",
])
h = history(output)
worst = max(abs(stress - 2 * abs(force) / (math.pi * diameter * thickness))
            for stress, force in zip(h["brazilian_tensile_stress"],
                                     h["force_velocity_y"]))
scale = max(h["brazilian_tensile_stress"])
check(scale > 1e6 and worst <= 1e-10 * scale,
      "brazilian_tensile_stress = 2 |P| / (pi D t) with D and t from the mesh "
      "(largest difference %.1e Pa of %.3e Pa)" % (worst, scale))
check(abs(summary(output)["summary"]["brazilian_tensile_stress"] - scale)
      <= 1e-10 * scale, "summary.json reports the peak")

# The split by crack (Split crack span): a disc of weak and strong
# interfaces (Weibull lambda = 0.5, mean t_c) under the 1000 MPa ramp of
# parameter_files/brazilian_disc_dynamic.prm splits with a dip of its load
# smaller than its 2 % Split drop, and the crushed halves then carry more:
# by the load alone its "strength" is a load taken after broken interfaces
# already span the loaded diameter. With the span criterion the strength is
# the stress when they do, no later than that; the homogeneous disc,
# whose load drops at its split, keeps its strength within 1 %; and two
# ranks find the same span, row for row.
t_c = 10e6
dynamic = ["Output/Write solution=false",
           "Boundary conditions/traction/Traction=1e9; 0; 0",
           "Interfaces/Weibull/Convention=mean"]
weak_strong = dynamic + ["Interfaces/Weibull/Homogeneity index=0.5",
                         "Interfaces/Weibull/Seed=1"]
span = "Postprocess/brazilian test/Split crack span=0.6"
_, by_load = run(parameter_file("brazilian_disc_dynamic.prm"), weak_strong)
_, by_crack = run(parameter_file("brazilian_disc_dynamic.prm"),
                  weak_strong + [span])
_, by_crack_two = run(parameter_file("brazilian_disc_dynamic.prm"),
                      weak_strong + [span], ranks=2)
h_load, h_crack = history(by_load), history(by_crack)
split_row = next((i for i, s in enumerate(h_crack["brazilian_split_span"])
                  if s >= 1), None)
check(split_row is not None, "broken interfaces span the loaded diameter")
load_time = h_load["brazilian_strength_time"][-1]
crack_time = h_crack["brazilian_strength_time"][-1]
spanned_then = h_crack["brazilian_split_span"][
    min(range(len(h_crack["time"])),
        key=lambda i: abs(h_crack["time"][i] - load_time))]
check(crack_time <= load_time and spanned_then >= 1 and
      h_crack["brazilian_strength"][-1] < h_load["brazilian_strength"][-1],
      "lambda = 0.5 at 1000 MPa: by the load %.2f t_c at %.1f us, when broken "
      "interfaces already spanned the diameter (since %.1f us); by the crack "
      "%.2f t_c at %.1f us" % (h_load["brazilian_strength"][-1] / t_c,
                               load_time * 1e6,
                               h_crack["time"][split_row] * 1e6,
                               h_crack["brazilian_strength"][-1] / t_c,
                               crack_time * 1e6))
check(history(by_crack_two)["brazilian_split_span"] ==
      h_crack["brazilian_split_span"],
      "the same span on 1 and 2 ranks, row for row")
_, homogeneous_load = run(parameter_file("brazilian_disc_dynamic.prm"),
                          dynamic)
_, homogeneous_crack = run(parameter_file("brazilian_disc_dynamic.prm"),
                           dynamic + [span])
a = history(homogeneous_load)["brazilian_strength"][-1]
b = history(homogeneous_crack)["brazilian_strength"][-1]
check(abs(b / a - 1) < 0.01,
      "homogeneous disc: %.3f t_c by the load, %.3f t_c by the crack"
      % (a / t_c, b / t_c))
