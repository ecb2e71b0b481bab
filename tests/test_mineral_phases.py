"""Mineral phases as stiffness heterogeneity, reduced from
parameter_files/studies/spalling_phases_*.json (doc/heterogeneity.md): the
spalling bar of parameter_files/spalling_bar.prm with every grain a phase
drawn by the volume fractions 30 / 60 / 10 % of a granite, the strong
contrast of Young's moduli 108 / 42 / 24 GPa (a volume mean of 60 GPa, the
homogeneous bar's), homogeneous interface strengths, four seeds.

Asserted:
- the realised volume fractions are the requested ones within four
  binomial standard deviations of the bar's 2,560 grains;
- the quasi-static tensile strength (spalling_bar_static.prm, the peak end
  force over the section) lies below the homogeneous bar's by more than
  its 95 % confidence interval: the stiff grains carry more than the mean
  stress, and their interfaces reach t_c first;
- so does the pull-back strength under the 80 MPa pulse: at the same mean
  modulus and strength, the phases raise no absolute strength (the finding
  of the full study, 10 seeds: 0.937 +- 0.005 and 1.64 +- 0.06 t_c against
  1.001 and 2.00).

Every static run is checked to have broken (its end force fell below half
its peak after the peak), so that the figure is a strength and not the force at the end
time: the strong contrast's bar is more compliant and breaks near 0.97 ms,
against 0.74 ms homogeneous."""

import math
import statistics

from grainfrac_testing import (check, confidence_interval_95, history,
                               parameter_file, run, summary)

t_c = 10e6
area = 0.02 * 0.02
fractions = (0.30, 0.60, 0.10)
seeds = (1, 2, 3, 4)
common = ["Grains/Phase volume fractions=0.30, 0.60, 0.10",
          "Grains/Poisson's ratio=0.25", "Grains/Density=2700"]
strong = ["Grains/Young's modulus=108e9, 42e9, 24e9"]


def static_strength(settings):
    _, output = run(parameter_file("spalling_bar_static.prm"),
                    common + settings + ["End time=1.05e-3"])
    forces = history(output)["force_right_x"]
    peak = forces.index(max(forces))
    # After the break the end force rings about zero (the free halves
    # spring back), so the test is its least value after the peak.
    least = min(forces[peak + 1:], default=forces[peak])
    check(least < 0.5 * forces[peak],
          "quasi-static bar %s broke by the end time: the end force fell to "
          "%.3g of its peak" % (settings, least / forces[peak]))
    return max(forces) / area, summary(output)


def pullback_strength(settings):
    _, output = run(parameter_file("spalling_bar.prm"),
                    common + settings + [
                        "Boundary conditions/traction/Traction=80e6; 0; 0",
                        "Output/Write solution=false"])
    return summary(output)["summary"]["pullback_strength"]


homogeneous_static, _ = static_strength([])
homogeneous_dynamic = pullback_strength([])

static, dynamic = [], []
for seed in seeds:
    phases = strong + ["Grains/Phase seed=%d" % seed]
    strength, record = static_strength(phases)
    static.append(strength)
    dynamic.append(pullback_strength(phases))
    grains = record["grains"]
    for phase, fraction in enumerate(fractions):
        realised = record["grain_structure"]["phase_%d_volume_fraction" %
                                             phase]
        limit = 4 * math.sqrt(fraction * (1 - fraction) / grains)
        check(abs(realised - fraction) < limit,
              "seed %d, phase %d: volume fraction %.4f, requested %.2f "
              "(limit +- %.4f)" % (seed, phase, realised, fraction, limit))

for name, values, homogeneous in (
        ("quasi-static strength", static, homogeneous_static),
        ("pull-back strength at 80 MPa", dynamic, homogeneous_dynamic)):
    mean = statistics.fmean(values)
    check(mean + confidence_interval_95(values) < homogeneous,
          "phases 108 / 42 / 24 GPa: %s %.3f +- %.3f t_c (95 %%, %d seeds), "
          "homogeneous bar %.3f t_c: lower" % (
              name, mean / t_c, confidence_interval_95(values) / t_c,
              len(values), homogeneous / t_c))
