"""The paper's strength claim under its possible definitions (issue 14,
doc/heterogeneity.md): joins the dynamic and the quasi-static studies of the
same specimens and plots each definition of dynamic strength against the
homogeneity index, with 95 % confidence intervals of the means over the
seeds.

Usage:

    /usr/bin/python3 contrib/plot_dif_study.py \
        --bar-dynamic study-spalling-dif-dynamic/table.csv \
        --bar-static study-spalling-dif-static/table.csv \
        --disc-dynamic study-brazilian-dif-dynamic/table.csv \
        --disc-static study-brazilian-dif-static/table.csv \
        --tensile-strength 10e6 --images doc/images

A specimen is (homogeneity_index, seed, convention); the tables come from
contrib/grainfrac_study.py with parameter_files/studies/spalling_dif_*.json
and brazilian_dif_*.json. The definitions, per specimen:

- bar, pull-back: pullback_strength / t_c (the shipped studies' measure);
- bar, local: spall_plane_peak_traction / t_c, the mean normal traction the
  interfaces of the first spall plane carried at their peak;
- bar, static: static_strength / t_c (quasi-static tension of the bar);
- bar, DIF: pull-back (or local) over the same bar's static strength;
- disc: brazilian_strength / t_c, and its DIF over the same disc's
  quasi-static Brazilian strength.

Writes dif_bar.png, dif_disc.png and dif_strengths.png into --images and
prints every mean with its confidence interval, and, per definition,
whether lambda = 1.5 (and the lowest lambda) is stronger than the
homogeneous specimen beyond the interval.
"""

import argparse
import csv
import math
import os
import statistics
import sys

import matplotlib
# A file-only backend, selected before pyplot: no display is needed.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Two-sided 95 % quantiles of Student's t by degrees of freedom.
T_95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447,
        7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228, 14: 2.145, 19: 2.093,
        29: 2.045}


def t_quantile(degrees):
    """Student's t for a 95 % interval, the nearest tabulated degrees below."""
    return T_95[max(d for d in T_95 if d <= degrees)]


def mean_and_interval(values):
    """The mean and the half-width of its 95 % confidence interval (0 for a
    single value, the homogeneous specimen)."""
    mean = statistics.fmean(values)
    if len(values) < 2:
        return mean, 0.0
    return mean, t_quantile(len(values) - 1) * statistics.stdev(values) / \
        math.sqrt(len(values))


def read(table):
    """The finished rows of a study table."""
    with open(table) as stream:
        rows = [row for row in csv.DictReader(stream)
                if row.get("status", "finished") == "finished"]
    if not rows:
        sys.exit("error: %s has no finished runs" % table)
    return rows


def require_broken(table, rows, column="force_right_x", remaining=0.9):
    """Exits naming the quasi-static runs whose end force had not fallen
    below `remaining' of its peak after the peak: their peak has not
    passed, and their table value is the force at the end time, not a
    strength. (A very heterogeneous bar, lambda = 0.5, may keep a share of
    its load long after its peak as its last bridges break, so the peak's
    passing is the test, not the break.) A bar of soft grains (a
    strong phase contrast, Weibull moduli) reaches t_c later than the
    homogeneous one, and a fixed End time can cut it off before it breaks.
    The histories are those the study driver keeps beside its table."""
    unbroken = []
    for row in rows:
        history = os.path.join(os.path.dirname(os.path.abspath(table)),
                               "runs", row["run"], "output", "history.csv")
        if not os.path.exists(history):
            sys.exit("error: %s has no history %s to check that the run "
                     "broke" % (table, history))
        with open(history) as stream:
            forces = [float(r[column]) for r in csv.DictReader(stream)]
        # A broken bar's end force rings about zero (the halves spring
        # back), so the test is its least value after the peak, not the
        # last.
        peak = forces.index(max(forces)) if forces else 0
        if not forces or min(forces[peak + 1:], default=forces[peak]) > \
                remaining * forces[peak]:
            unbroken.append(row["run"])
    if unbroken:
        sys.exit("error: %d quasi-static runs of %s had not passed their "
                 "peak by their end time (the end force stayed above %g of "
                 "its largest value), so their strength is not known: raise "
                 "End time and run them again: "
                 "%s" % (len(unbroken), table, remaining,
                         ", ".join(unbroken)))


def key(row):
    return (float(row["homogeneity_index"]), int(float(row["seed"])),
            row.get("convention", "mean"))


def joined(dynamic, static, static_column):
    """Each dynamic row with its specimen's static strength."""
    by_specimen = {key(row): float(row[static_column]) for row in static}
    out = []
    for row in dynamic:
        specimen = key(row)
        if specimen not in by_specimen:
            sys.exit("error: no static run of specimen %s" % (specimen,))
        out.append((row, by_specimen[specimen]))
    return out


def series(points, value, amplitude_column=None, amplitude=None,
           convention=None):
    """{lambda: (mean, interval, n)} of value(row, static) over the seeds."""
    groups = {}
    for row, static in points:
        if amplitude is not None and float(row[amplitude_column]) != amplitude:
            continue
        if convention is not None and row.get("convention", "mean") != \
                convention and float(row["homogeneity_index"]) != 0:
            continue
        groups.setdefault(float(row["homogeneity_index"]), []).append(
            value(row, static))
    return {lam: mean_and_interval(v) + (len(v),)
            for lam, v in sorted(groups.items())}


def position(lam, lambdas):
    """Homogeneous (0) drawn to the right of the largest lambda."""
    return lam if lam > 0 else 2 * max(lambdas)


def draw(axes, data, label, marker):
    # In the order they are drawn along the axis, homogeneous last.
    lambdas = sorted(data, key=lambda lam: position(lam, list(data)))
    xs = [position(lam, lambdas) for lam in lambdas]
    axes.errorbar(xs, [data[lam][0] for lam in lambdas],
                  yerr=[data[lam][1] for lam in lambdas], marker=marker,
                  capsize=3, label=label)


def finish(axes, lambdas, ylabel):
    axes.set_xscale("log")
    ticks = [lam for lam in lambdas if lam > 0] + [2 * max(lambdas)]
    axes.set_xticks(ticks)
    axes.set_xticklabels(["%g" % lam for lam in lambdas if lam > 0] +
                         ["hom."])
    axes.minorticks_off()
    axes.set_xlabel("homogeneity index lambda")
    axes.set_ylabel(ylabel)
    axes.grid(alpha=0.3)
    axes.legend(fontsize=7)


def verdict(name, data):
    """Prints the comparison of the most heterogeneous points with the
    homogeneous one and returns the table row."""
    homogeneous = data[0.0][0]
    lines = []
    for lam in [l for l in data if l > 0][:4]:
        mean, interval, n = data[lam]
        if mean - interval > homogeneous:
            word = "higher"
        elif mean + interval < homogeneous:
            word = "lower"
        else:
            word = "same"
        lines.append("lambda %g: %.3f +- %.3f (%s)" % (lam, mean, interval,
                                                       word))
    print("%s: homogeneous %.3f; %s" % (name, homogeneous, "; ".join(lines)))


def main():
    parser = argparse.ArgumentParser(
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bar-dynamic", required=True)
    parser.add_argument("--bar-static", required=True)
    parser.add_argument("--disc-dynamic", required=True)
    parser.add_argument("--disc-static", required=True)
    parser.add_argument("--tensile-strength", type=float, default=10e6,
                        help="t_c of the specimens (Pa)")
    parser.add_argument("--images", default=".")
    arguments = parser.parse_args()
    t_c = arguments.tensile_strength

    bar_static = read(arguments.bar_static)
    require_broken(arguments.bar_static, bar_static)
    bar = joined(read(arguments.bar_dynamic), bar_static, "static_strength")
    disc = joined(read(arguments.disc_dynamic), read(arguments.disc_static),
                  "brazilian_strength")
    bar_amplitudes = sorted({float(r["pulse_amplitude"]) for r, _ in bar})
    disc_amplitudes = sorted({float(r["pressure_amplitude"])
                              for r, _ in disc})

    definitions = {
        "pull-back": lambda r, s: float(r["pullback_strength"]) / t_c,
        "local": lambda r, s: float(r["spall_plane_peak_traction"]) / t_c,
        "static": lambda r, s: s / t_c,
        "pull-back DIF": lambda r, s: float(r["pullback_strength"]) / s,
        "local DIF": lambda r, s: float(r["spall_plane_peak_traction"]) / s,
    }

    figure, panels = plt.subplots(1, 2, figsize=(11, 4.2))
    for convention, panel in zip(("mean", "scale"), panels):
        for amplitude, marker in zip(bar_amplitudes, "os"):
            for name in ("pull-back DIF", "local DIF"):
                data = series(bar, definitions[name], "pulse_amplitude",
                              amplitude, convention)
                draw(panel, data, "%s, P_max %.0f MPa" % (name,
                                                          amplitude / 1e6),
                     marker)
                verdict("bar %s, eta_0 %s, %.0f MPa" % (
                    name, convention, amplitude / 1e6), data)
        panel.axhline(1, color="grey", linewidth=0.8)
        panel.set_title("spalling bar, eta_0 as the %s" % convention)
        finish(panel, list(data), "dynamic / own static strength")
    figure.tight_layout()
    figure.savefig(arguments.images + "/dif_bar.png", dpi=110)

    figure, panels = plt.subplots(1, 2, figsize=(11, 4.2))
    for convention, panel in zip(("mean", "scale"), panels):
        for name, marker in (("static", "^"), ("pull-back", "o"),
                             ("local", "s")):
            # A specimen's static strength once: with the rows of one pulse.
            amplitudes = bar_amplitudes[:1] if name == "static" else \
                bar_amplitudes
            for amplitude in amplitudes:
                data = series(bar, definitions[name], "pulse_amplitude",
                              amplitude, convention)
                label = name if name == "static" else \
                    "%s, P_max %.0f MPa" % (name, amplitude / 1e6)
                draw(panel, data, label, marker)
                verdict("bar %s / t_c, eta_0 %s%s" % (
                    name, convention, "" if name == "static" else
                    ", %.0f MPa" % (amplitude / 1e6)), data)
        panel.set_title("spalling bar, eta_0 as the %s" % convention)
        finish(panel, list(data), "strength / t_c")
    figure.tight_layout()
    figure.savefig(arguments.images + "/dif_strengths.png", dpi=110)

    figure, panel = plt.subplots(figsize=(6, 4.2))
    static = series(disc, lambda r, s: s / t_c, "pressure_amplitude",
                    disc_amplitudes[0])
    draw(panel, static, "quasi-static sigma_t / t_c", "^")
    verdict("disc static / t_c", static)
    for amplitude, marker in zip(disc_amplitudes, "os"):
        for name, value in (
                ("sigma_t / t_c",
                 lambda r, s: float(r["brazilian_strength"]) / t_c),
                ("DIF", lambda r, s: float(r["brazilian_strength"]) / s)):
            data = series(disc, value, "pressure_amplitude", amplitude)
            draw(panel, data, "%s, ramp to %.0f MPa" % (name,
                                                        amplitude / 1e6),
                 marker)
            verdict("disc %s, %.0f MPa" % (name, amplitude / 1e6), data)
    panel.set_title("Brazilian disc, eta_0 as the mean")
    finish(panel, list(static), "strength / t_c, or DIF")
    figure.tight_layout()
    figure.savefig(arguments.images + "/dif_disc.png", dpi=110)


if __name__ == "__main__":
    main()
