"""The strengths of a dynamic bar study beside its quasi-static twin, as a
table of means with 95 % confidence intervals over the seeds (issue 14,
doc/heterogeneity.md: the stiffness and the mineral-phase tables).

Usage:

    /usr/bin/python3 contrib/tabulate_dif.py \
        --dynamic study-spalling-phases-dynamic/table.csv \
        --static study-spalling-phases-static/table.csv \
        --group phase_moduli,homogeneity_index

A specimen is its --group labels and its seed; each dynamic run is joined
with its specimen's static run. Per group it prints, in units of t_c: the
static strength (static_strength), the pull-back (pullback_strength) and
the local strength (spall_plane_peak_traction) for each pulse amplitude
(pulse_amplitude), and both over the specimen's own static strength (DIF).
With --image it also draws them, group by group, with the intervals.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_dif_study import mean_and_interval, read, require_broken  # noqa: E402,E501


def formatted(values, digits):
    mean, interval = mean_and_interval(values)
    if interval == 0:
        return "%.*f" % (digits, mean)
    return "%.*f +- %.*f" % (digits, mean, digits, interval)


def main():
    parser = argparse.ArgumentParser(
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dynamic", required=True,
                        help="the dynamic study's table.csv")
    parser.add_argument("--static", required=True,
                        help="the quasi-static study's table.csv")
    parser.add_argument("--group", required=True,
                        help="comma-separated labels that define a group")
    parser.add_argument("--tensile-strength", type=float, default=10e6,
                        help="t_c (Pa)")
    parser.add_argument("--image", default=None,
                        help="a PNG of the static strength, the pull-back "
                        "and its DIF per group")
    arguments = parser.parse_args()
    labels = arguments.group.split(",")
    t_c = arguments.tensile_strength

    def specimen(row):
        return tuple(row[label] for label in labels) + (row["seed"],)

    static_rows = read(arguments.static)
    require_broken(arguments.static, static_rows)
    static = {specimen(row): float(row["static_strength"]) / t_c
              for row in static_rows}
    groups = {}
    for row in read(arguments.dynamic):
        if specimen(row) not in static:
            sys.exit("error: no static run of specimen %s" % (specimen(row),))
        groups.setdefault(specimen(row)[:-1], []).append(row)
    amplitudes = sorted({float(r["pulse_amplitude"])
                         for rows in groups.values() for r in rows})
    per_pulse = " / ".join("%g MPa" % (a / 1e6) for a in amplitudes)
    print("| " + " | ".join(labels) + " | seeds | static | pull-back, %s | "
          "local, %s | pull-back DIF, %s | local DIF, %s |" % (
              (per_pulse,) * 4))
    print("|" + "---|" * (len(labels) + 6))
    for group, rows in sorted(groups.items()):
        seeds = sorted({r["seed"] for r in rows})
        columns = [formatted([static[group + (s,)] for s in seeds], 3)]
        for measure, over_static in (("pullback_strength", False),
                                     ("spall_plane_peak_traction", False),
                                     ("pullback_strength", True),
                                     ("spall_plane_peak_traction", True)):
            cells = []
            for amplitude in amplitudes:
                values = [float(r[measure]) / t_c /
                          (static[specimen(r)] if over_static else 1)
                          for r in rows
                          if float(r["pulse_amplitude"]) == amplitude]
                cells.append(formatted(values, 2 if over_static else 3))
            columns.append(" / ".join(cells))
        print("| " + " | ".join(group) + " | %d | " % len(seeds) +
              " | ".join(columns) + " |")
    if arguments.image:
        draw(arguments.image, groups, static, specimen, amplitudes, labels,
             t_c)


def draw(image, groups, static, specimen, amplitudes, labels, t_c):
    """Left: the static strength and the pull-back per pulse; right: the
    pull-back DIF per pulse; one column of points per group, 95 %
    intervals."""
    import matplotlib
    # A file-only backend, selected before pyplot: no display is needed.
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    def order(group):
        # By the leading number of each label ("60e9, 60e9, 60e9" -> 60e9).
        return tuple(float(label.split(",")[0]) for label in group)

    names = sorted(groups, key=order)
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    positions = range(len(names))

    def plot(axes, values_of, label, marker, shift, colour):
        means, errors = [], []
        for group in names:
            mean, interval = mean_and_interval(values_of(group))
            means.append(mean)
            errors.append(interval)
        axes.errorbar([p + shift for p in positions], means, yerr=errors,
                      fmt=marker, capsize=3, label=label, color=colour)

    plot(left, lambda g: [static[g + (s,)] for s in
                          sorted({r["seed"] for r in groups[g]})],
         "static", "s", -0.15, "C0")
    for k, amplitude in enumerate(amplitudes):
        def pullback(g, over_static, amplitude=amplitude):
            return [float(r["pullback_strength"]) / t_c /
                    (static[specimen(r)] if over_static else 1)
                    for r in groups[g]
                    if float(r["pulse_amplitude"]) == amplitude]
        plot(left, lambda g: pullback(g, False),
             "pull-back, %g MPa" % (amplitude / 1e6), "o^"[k % 2],
             0.15 * k, "C%d" % (k + 1))
        plot(right, lambda g: pullback(g, True),
             "pull-back DIF, %g MPa" % (amplitude / 1e6), "o^"[k % 2],
             0.15 * k - 0.075, "C%d" % (k + 1))
    for axes, ylabel in ((left, "strength / t_c"),
                         (right, "dynamic / own static strength")):
        axes.set_xticks(list(positions))
        axes.set_xticklabels(["\n".join(label.replace(", ", ",\n")
                                        for label in g) for g in names],
                             fontsize=7)
        axes.set_xlabel(" / ".join(labels))
        axes.set_ylabel(ylabel)
        axes.grid(alpha=0.3)
        axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(image, dpi=110)


if __name__ == "__main__":
    main()
