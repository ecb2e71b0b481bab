"""Brazilian test (METHOD 5.3): parameter_files/brazilian_disc.prm (1,536
grains) with brittle interfaces, G_I = 5 J/m^2 and G_II = 25 J/m^2, up to
just after the split. The reference sigma_t = t_c holds for a brittle disc, whose
cohesive length E G_I / t_c^2 (3 mm here) is small against D = 50 mm; with
the default G_I = 50 J/m^2 (30 mm) the disc is in the size-effect regime and
sigma_t is 20 % above t_c (doc/validation.md). Asserted, as issue 4 asks:
sigma_t = 2 P_max / (pi D t) within 15 % of t_c, the disc splits, the first
tensile crack lies within D/5 of the centre, and sigma_t changes by less
than 5 % when the loading rate is halved (quasi-static). Not asserted: that
it is the first crack of any kind. Shear cracks under the arcs appear in the
same 8 us output interval as the peak, 16 us before the tensile split
(doc/validation.md); on the coarser disc of 384 grains they are the only
cracks, and the split runs through faces classified as shear."""

import math

from grainfrac_testing import (check, history, new_crack_centroid,
                               parameter_file, run, summary)

t_c, diameter = 10e6, 0.05
brittle = [
    "Interfaces/cohesive mixed mode/Mode I fracture energy=5",
    "Interfaces/cohesive mixed mode/Mode II fracture energy=25",
    "Output/Write solution=false",
]


def disc(speed):
    _, output = run(parameter_file("brazilian_disc.prm"), brittle + [
        "Boundary conditions/velocity/Velocity=0; %g; 0" % -speed,
        "Boundary conditions/velocity/Pulse/Rise time=%g" % (2e-6 / speed),
        "End time=%g" % (4.5e-5 / speed),
    ])
    return summary(output)["summary"]["brazilian_strength"], history(output)


strength, h = disc(0.1)
check(abs(strength - t_c) < 0.15 * t_c,
      "sigma_t = %.3f MPa, within 15 %% of t_c = %.0f MPa (%+.1f %%)"
      % (strength / 1e6, t_c / 1e6, 100 * (strength / t_c - 1)))
check(h["brazilian_split"][-1] == 1, "the disc splits (the load falls by 30 %)")
rows = range(len(h["time"]))
first = next((i for i in rows if h["tensile_cracks"][i] > 0), None)
check(first is not None, "a tensile crack forms")
# The faces that broke in that output interval, not all broken faces: the
# shear cracks under the two arcs are symmetric about the centre.
distance = math.hypot(new_crack_centroid(h, first, "x"),
                      new_crack_centroid(h, first, "y"))
check(distance < diameter / 5,
      "the faces that broke with the first tensile cracks are %.1f mm from the "
      "centre (D/5 = %.0f mm)"
      % (1e3 * distance, 1e3 * diameter / 5))
slower, _ = disc(0.05)
check(abs(slower / strength - 1) < 0.05,
      "at half the loading rate sigma_t = %.3f MPa (%+.1f %%): quasi-static"
      % (slower / 1e6, 100 * (slower / strength - 1)))
