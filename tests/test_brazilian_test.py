"""The `brazilian test' postprocessor reports the indirect tensile stress
2 P / (pi D t) of the disc: D and t taken from the mesh must be the disc's
(50 mm, 10 mm), P must be the force of the driven arc, and the peak in
summary.json must be the largest value of the column. Checked to 1e-10 (the
13 digits of history.csv) on the first 0.1 ms of
parameter_files/brazilian_disc.prm against the arc force
that the `boundary forces' postprocessor writes."""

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
