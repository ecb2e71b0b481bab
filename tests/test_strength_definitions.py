"""The paper's strength claim under two of its possible definitions, reduced
from parameter_files/studies/spalling_dif_*.json (doc/heterogeneity.md):
the spalling bar of parameter_files/spalling_bar.prm (t_c = 10 MPa, G_I =
50 J/m^2) under the 20 MPa pulse, and the same bar pulled apart
quasi-statically by spalling_bar_static.prm.

Asserted:
- the homogeneous bar's static strength is t_c, within the 1.5 % that the
  damping of the slow pull may add (rho alpha v L / 4 = 1.35 %);
- with Weibull strengths of homogeneity index 1.5 (normalised to mean 1),
  four seeds, the mean pull-back strength lies below the homogeneous bar's
  by more than its 95 % confidence interval: at a fixed mean strength,
  heterogeneity lowers the dynamic strength;
- and the mean dynamic increase factor, pull-back over the same bar's own
  static strength, lies above the homogeneous bar's by more than its
  interval: heterogeneity raises the DIF, because it lowers the static
  strength more than the dynamic one."""

import statistics

from grainfrac_testing import (check, confidence_interval_95, parameter_file,
                               run, summary)

t_c = 10e6
area = 0.02 * 0.02
seeds = (1, 2, 3, 4)


def static_strength(settings):
    _, output = run(parameter_file("spalling_bar_static.prm"), settings)
    return summary(output)["summary"]["force_right_x"] / area


def pullback_strength(settings):
    _, output = run(parameter_file("spalling_bar.prm"),
                    settings + ["Output/Write solution=false"])
    return summary(output)["summary"]["pullback_strength"]


homogeneous_static = static_strength([])
check(abs(homogeneous_static / t_c - 1) < 0.015,
      "homogeneous bar, quasi-static tension: %.4f MPa, t_c = %.0f MPa "
      "(%+.2f %%, limit 1.5 %%)" % (homogeneous_static / 1e6, t_c / 1e6,
                                    100 * (homogeneous_static / t_c - 1)))
homogeneous_dynamic = pullback_strength([])
homogeneous_dif = homogeneous_dynamic / homogeneous_static

dynamic, dif = [], []
for seed in seeds:
    weibull = ["Interfaces/Weibull/Homogeneity index=1.5",
               "Interfaces/Weibull/Convention=mean",
               "Interfaces/Weibull/Seed=%d" % seed]
    # The heterogeneous bars peak by 600 us; the homogeneous one at 744.
    static = static_strength(weibull + ["End time=6.5e-4"])
    dynamic.append(pullback_strength(weibull))
    dif.append(dynamic[-1] / static)

mean_dynamic = statistics.fmean(dynamic)
check(mean_dynamic + confidence_interval_95(dynamic) < homogeneous_dynamic,
      "lambda = 1.5: pull-back strength %.3f +- %.3f t_c (95 %%, %d seeds), "
      "homogeneous %.3f t_c: lower" % (
          mean_dynamic / t_c, confidence_interval_95(dynamic) / t_c, len(seeds),
          homogeneous_dynamic / t_c))
mean_dif = statistics.fmean(dif)
check(mean_dif - confidence_interval_95(dif) > homogeneous_dif,
      "lambda = 1.5: DIF over the own static strength %.3f +- %.3f (95 %%), "
      "homogeneous %.3f: higher" % (mean_dif, confidence_interval_95(dif),
                                    homogeneous_dif))
