"""A homogeneous bar pulled dynamically breaks where and when 1-D wave
theory says. The default bar (rollers on the sides: a plane wave in uniaxial
strain, speed c_eff with the interfaces in series, see test_wave_in_bar.py)
is held at x = L and pulled at x = 0 by a half-sine velocity pulse
-v0 sin(pi t / T). The tensile wave sigma0 sin(...), sigma0 = rho c_eff v0,
doubles as it reflects at the fixed end; at a distance y from that end

    sigma(y, t) = sigma0 [s(t - (L - y)/c_eff) + s(t - (L + y)/c_eff)],

s(tau) = sin(pi tau / T) on [0, T], largest at the wall and falling with y.
With t_c = 1.6 sigma0 nothing breaks on the way in, and the first interface
to reach t_c is the one nearest the wall, y = h, at the time t* where
sigma(h, t*) = t_c. Asserted: damage starts at t* within 1 % (and within
10 % of the time since the reflected front reached the interface), at the
interface x = L - h (damage centroid within h / 4), and that section is the
one that breaks through (its 64 interfaces become tensile cracks). While it
softens, the stress at the next section, y = 2 h, still rises past t_c as
theory says, so that section is damaged too, but it unloads unbroken once
the first has opened."""

import math

from grainfrac_testing import check, history, parameter_file, run

E, nu, rho, stiffness_factor = 60e9, 0.25, 2700.0, 20.0
length, cells, duration, v0 = 0.2, 80, 1e-5, 1.0
h = length / cells
M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu))
c_eff = math.sqrt(1 / (1 / M + 1 / (stiffness_factor * E)) / rho)
sigma0 = rho * c_eff * v0
tensile_strength = 1.6 * sigma0
section = 8 * 8


def s(tau):
    return math.sin(math.pi * tau / duration) if 0 <= tau <= duration else 0.0


def stress(y, t):
    return sigma0 * (s(t - (length - y) / c_eff) + s(t - (length + y) / c_eff))


# First time the interface nearest the wall reaches t_c (bisection on the
# rising flank of the doubled pulse).
low, high = (length + h) / c_eff, (length + h) / c_eff + duration / 2
for _ in range(100):
    middle = 0.5 * (low + high)
    low, high = (middle, high) if stress(h, middle) < tensile_strength else (low, middle)
predicted = high
check(max(stress(y * h, t) for y in range(1, cells) for t in
          [i * predicted / 2000 for i in range(2000)]) < tensile_strength,
      "the theory itself: no interface reaches t_c before t*")

_, output = run(parameter_file("default.prm"), [
    "Interfaces/Law=cohesive mixed mode",
    "Interfaces/cohesive mixed mode/Tensile strength=%.9g" % tensile_strength,
    "Interfaces/cohesive mixed mode/Cohesion=%.9g" % (3 * tensile_strength),
    "Interfaces/cohesive mixed mode/Mode I fracture energy=20",
    "Boundary conditions/Active loads=velocity, roller, fixed",
    "Boundary conditions/velocity/Velocity=%g; 0; 0" % -v0,
    "Boundary conditions/fixed/Boundary ids=1",
    "Postprocess/List of postprocessors=energy, boundary forces, crack statistics",
    "Output/Write solution=false",
    "Output/History interval=2e-8",
    "End time=%g" % (predicted + 0.5 * duration),
])
h_rows = history(output)
rows = range(len(h_rows["time"]))
first = next((i for i in rows if h_rows["damaged_interfaces"][i] +
              h_rows["tensile_cracks"][i] + h_rows["shear_cracks"][i] > 0), None)
check(first is not None, "the bar breaks")
onset = h_rows["time"][first]
# The same error against the time the reflected front has spent at the
# interface before t*, the part of t* the test is about.
flank = predicted - (length + h) / c_eff
check(abs(onset - predicted) < 0.01 * predicted and
      abs(onset - predicted) < 0.1 * flank,
      "damage starts at %.4e s, theory %.4e s (%+.2f %% of t*, %+.1f %% of "
      "the %.2e s since the reflected front arrived)"
      % (onset, predicted, 100 * (onset / predicted - 1),
         100 * (onset - predicted) / flank, flank))
x = h_rows["damage_centroid_x"][first]
check(abs(x - (length - h)) < h / 4,
      "damage starts at x = %.5f m, the interface nearest the wall %.5f m"
      % (x, length - h))
broken = next((i for i in rows if h_rows["tensile_cracks"][i] >= section), None)
check(broken is not None,
      "the section breaks through (%d tensile cracks at the end)"
      % h_rows["tensile_cracks"][-1])
check(abs(h_rows["crack_centroid_x"][broken] - (length - h)) < h / 4,
      "the first section to break through is at x = %.5f m"
      % h_rows["crack_centroid_x"][broken])
check(h_rows["tensile_cracks"][-1] == section and h_rows["shear_cracks"][-1] == 0,
      "one section breaks, in tension (%d tensile, %d shear cracks)"
      % (h_rows["tensile_cracks"][-1], h_rows["shear_cracks"][-1]))
