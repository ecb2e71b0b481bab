"""Spalling bar (METHOD 5.5), homogeneous: parameter_files/spalling_bar.prm
with brittle interfaces (G_I = 0.5 J/m^2, cohesive length E G_I / t_c^2 =
0.3 mm, the limit in which 1-D spall theory, with its instantaneous
fracture at t_c, applies; doc/validation.md has G_I = 5 and 50). For the
triangular pulse with rise t_r the net tension behind the reflected peak at
a distance x from the free end is 2 P_max x / (S_w (T - t_r)), so the first
spall plane is at x_s = t_c S_w (T - t_r) / (2 P_max). Asserted, as issue 4
asks: the first interfaces to break (their centroid) within two cells of
x_s, the first spall plane of the `spalling test' at the same section (and
f_td by wave superposition from it), the same planes on two ranks, and f_td
by pull-back, 1/2 rho S_w (v_max - v_pullback), within 20 % of t_c. And the
rate effect with the file's interfaces (G_I = 50 J/m^2): f_td rises with
P_max = 20, 40, 80 MPa (strain rates 22, 44, 88 1/s). In this model the
increase comes from the time a cohesive zone takes to break; the brittle
interfaces above show none (doc/validation.md). The local strength, the
peak mean traction the first spall plane's interfaces carried
(spall_plane_peak_traction), is t_c itself at every pulse (within 2 %, the
peak being sampled at the history rows): a
uniform section breaks at its law's strength, and the rate effect is the
pull-back's, not the section's."""

import math

from grainfrac_testing import (check, history, new_crack_centroid,
                               parameter_file, run)

E, rho, t_c, P, T, rise = 60e9, 2700.0, 10e6, 20e6, 4e-5, 8e-6
length, cell = 0.4, 0.0025
speed = math.sqrt(E / (rho * (1 + 1 / 20.0)))
predicted = t_c * speed * (T - rise) / (2 * P)
_, output = run(parameter_file("spalling_bar.prm"), [
    "Interfaces/cohesive mixed mode/Mode I fracture energy=0.5",
    "Interfaces/cohesive mixed mode/Mode II fracture energy=2.5",
    "Output/Write solution=false",
])
h = history(output)
first = next((i for i in range(len(h["time"])) if h["tensile_cracks"][i] > 0), None)
check(first is not None, "the bar spalls")
distance = length - new_crack_centroid(h, first, "x")
check(abs(distance - predicted) < 2 * cell,
      "first spall plane %.1f mm from the free end, 1-D theory %.1f mm "
      "(%.1f cells off)" % (1e3 * distance, 1e3 * predicted,
                            abs(distance - predicted) / cell))
# The spalling test's own spall planes (cross-sections at least half broken):
# the first plane is the section of the first broken faces (within half a
# cell of their centroid); wave superposition from it, 2 P_max x_s / (S_w
# (T - t_r)), is the figure issue 4 asks for next to the pull-back (it
# restates the position: two cells are 14 % of x_s here).
plane = h["spall_distance_1"][-1]
superposition = 2 * P * plane / (speed * (T - rise))
check(abs(plane - distance) < cell / 2,
      "first spall plane of the spalling test %.1f mm, first broken faces "
      "%.1f mm; f_td by wave superposition %.2f MPa (%+.1f %% of t_c); %d "
      "spall planes" % (1e3 * plane, 1e3 * distance, superposition / 1e6,
                        100 * (superposition / t_c - 1),
                        h["spall_planes"][-1]))
strength = h["pullback_strength"][-1]
check(abs(strength / t_c - 1) < 0.2,
      "f_td by pull-back %.2f MPa, t_c = %.0f MPa (%+.0f %%)"
      % (strength / 1e6, t_c / 1e6, 100 * (strength / t_c - 1)))

# The planes are found from sections gathered over all ranks: two ranks
# give the same planes at the same positions.
_, parallel = run(parameter_file("spalling_bar.prm"), [
    "Interfaces/cohesive mixed mode/Mode I fracture energy=0.5",
    "Interfaces/cohesive mixed mode/Mode II fracture energy=2.5",
    "Output/Write solution=false",
], ranks=2)
h2 = history(parallel)
names = ["spall_planes", "spall_plane_peak_traction"] + [
    "spall_distance_%d" % k for k in (1, 2, 3)]
check(all(h2[n] == h[n] for n in names),
      "1 and 2 ranks: the same %d spall planes, the first three at %s mm"
      % (h["spall_planes"][-1], ", ".join("%.1f" % (1e3 * h[n][-1])
                                          for n in names[2:])))

local = [h["spall_plane_peak_traction"][-1]]
rates = []
for amplitude in (20e6, 40e6, 80e6):
    _, output = run(parameter_file("spalling_bar.prm"), [
        "Boundary conditions/traction/Traction=%g; 0; 0" % amplitude,
        "Output/Write solution=false",
    ])
    rates.append(history(output)["pullback_strength"][-1])
    local.append(history(output)["spall_plane_peak_traction"][-1])
# The peak is sampled at the history rows (every 0.2 us); a brittle
# interface softens to nothing within about one row, so 2 %.
check(all(abs(f / t_c - 1) < 0.02 for f in local),
      "local strength of the first spall plane %s MPa (brittle; G_I = 50 "
      "at 20, 40, 80 MPa), t_c = %.0f MPa" % (
          ", ".join("%.3f" % (f / 1e6) for f in local), t_c / 1e6))
check(rates[0] < rates[1] < rates[2],
      "with G_I = 50 J/m^2 f_td rises with the pulse: %s MPa for 20, 40, "
      "80 MPa" % ", ".join("%.1f" % (r / 1e6) for r in rates))
