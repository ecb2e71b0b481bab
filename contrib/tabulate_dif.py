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
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_dif_study import mean_and_interval, read  # noqa: E402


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
    arguments = parser.parse_args()
    labels = arguments.group.split(",")
    t_c = arguments.tensile_strength

    def specimen(row):
        return tuple(row[label] for label in labels) + (row["seed"],)

    static = {specimen(row): float(row["static_strength"]) / t_c
              for row in read(arguments.static)}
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


if __name__ == "__main__":
    main()
