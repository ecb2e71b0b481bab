"""Plots columns of a study table (contrib/grainfrac_study.py) against one
another, with the mean and the scatter over the runs that share a point.

Usage:

    /usr/bin/python3 contrib/plot_study.py TABLE.csv IMAGE.png --x COLUMN \
        --y COLUMN [COLUMN ...] [--group COLUMN] [--where COLUMN=VALUE ...] \
        [--log-x] [--homogeneous COLUMN] [--xlabel TEXT] [--ylabel TEXT] \
        [--title TEXT] [--reference Y] [--group-format FORMAT] \
        [--group-scale FACTOR] [--bin COLUMN] [--spread ci95|sd]

Rows with the same x (and group) are one point: the mean, an error bar of
the 95 % confidence interval of that mean over them (the seeds, say;
Student's t), and every run as a small dot; the means, the intervals and
the standard deviations are printed too. --spread sd draws one standard
deviation instead, the scatter of single runs rather than the uncertainty
of the mean. --group draws one series per value of a column, --y with several
columns one series per column. --where keeps the rows whose column has that
value (as written in the table). --homogeneous COLUMN names the column
whose value 0 means homogeneous (the homogeneity index): as x, those runs
are drawn at the right end of the axis, labelled "homogeneous"; as the
group, their series is labelled so. --reference draws a horizontal line
(1 for a ratio to t_c). --group-format writes the legend of a group with a
Python format of its value times --group-scale ("P_max = {:.0f} MPa" and
1e-6, say). --bin COLUMN makes the rows that share that column one point
even when their x differs (a measured strain rate, binned by the load that
set it): x is then their mean, with its own error bar. Only rows with status "finished" count.
"""

import argparse
import csv
import math
import statistics
import sys

import matplotlib
# A file-only backend, selected before pyplot: no display is needed.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

from plot_dif_study import mean_and_interval  # noqa: E402


def number(text, column):
    try:
        return float(text)
    except (TypeError, ValueError):
        sys.exit("error: column %s has the non-numeric value %r" %
                 (column, text))


def main():
    parser = argparse.ArgumentParser(
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("table")
    parser.add_argument("image")
    parser.add_argument("--x", required=True)
    parser.add_argument("--y", required=True, nargs="+")
    parser.add_argument("--group")
    parser.add_argument("--where", action="append", default=[])
    parser.add_argument("--log-x", action="store_true")
    parser.add_argument("--homogeneous")
    parser.add_argument("--xlabel")
    parser.add_argument("--ylabel")
    parser.add_argument("--title")
    parser.add_argument("--reference", type=float)
    parser.add_argument("--group-format")
    parser.add_argument("--group-scale", type=float, default=1.0)
    parser.add_argument("--bin")
    parser.add_argument("--spread", choices=("ci95", "sd"), default="ci95",
                        help="error bars: the 95 %% confidence interval of "
                        "the mean (default) or one standard deviation")
    arguments = parser.parse_args()

    with open(arguments.table) as stream:
        rows = [r for r in csv.DictReader(stream)
                if r.get("status") == "finished"]
    for condition in arguments.where:
        column, _, value = condition.partition("=")
        rows = [r for r in rows if r.get(column) == value]
    if not rows:
        sys.exit("error: no finished runs in %s match" % arguments.table)
    for column in [arguments.x] + arguments.y + [
            c for c in (arguments.group, arguments.bin, arguments.homogeneous)
            if c]:
        if column not in rows[0]:
            sys.exit("error: %s has no column %s" % (arguments.table, column))

    if arguments.bin:
        xs = sorted({statistics.fmean(
            number(r[arguments.x], arguments.x) for r in rows
            if r[arguments.bin] == b) for b in {r[arguments.bin]
                                                for r in rows}})
    else:
        xs = sorted({number(r[arguments.x], arguments.x) for r in rows})
    positive = [x for x in xs if x > 0]
    homogeneous_position = None
    if arguments.log_x and 0.0 in xs and \
            arguments.homogeneous != arguments.x:
        sys.stderr.write("warning: runs with %s = 0 do not show on a "
                         "logarithmic axis\n" % arguments.x)
    if arguments.homogeneous == arguments.x and 0.0 in xs and positive:
        homogeneous_position = (positive[-1] * 2 if arguments.log_x
                                else positive[-1] + (positive[-1] -
                                                     positive[0]) / 5)

    def position(x):
        return homogeneous_position if (homogeneous_position and x == 0) \
            else x

    series = []
    if arguments.group:
        def numeric(text):
            try:
                return float(text)
            except ValueError:
                return None

        keys = {r[arguments.group] for r in rows}
        numbers = all(numeric(k) is not None for k in keys)
        keys = sorted(keys, key=numeric if numbers else str)
        for key in keys:
            for y in arguments.y:
                value = numeric(key)
                if not numbers:
                    label = "%s = %s" % (arguments.group, key)
                elif arguments.homogeneous == arguments.group and value == 0:
                    label = "homogeneous"
                elif arguments.group_format:
                    label = arguments.group_format.format(
                        value * arguments.group_scale)
                else:
                    label = "%s = %s" % (arguments.group, key)
                if len(arguments.y) > 1:
                    label = y + ", " + label
                series.append((label, y, [r for r in rows
                                          if r[arguments.group] == key]))
    else:
        series = [(y, y, rows) for y in arguments.y]

    figure, axes = plt.subplots(figsize=(7, 4.8))
    for index, (label, y, members) in enumerate(series):
        colour = "C%d" % (index % 10)
        points, abscissae = {}, {}
        for r in members:
            x = number(r[arguments.x], arguments.x)
            key = r[arguments.bin] if arguments.bin else x
            points.setdefault(key, []).append(number(r[y], y))
            abscissae.setdefault(key, []).append(x)

        def deviation(values):
            return statistics.stdev(values) if len(values) > 1 else 0.

        def spread(values):
            return deviation(values) if arguments.spread == "sd" \
                else mean_and_interval(values)[1]

        keys = sorted(points,
                      key=lambda k: position(statistics.fmean(abscissae[k])))
        means = [statistics.fmean(points[k]) for k in keys]
        spreads = [spread(points[k]) for k in keys]
        order = [statistics.fmean(abscissae[k]) for k in keys]
        x_spreads = [spread(abscissae[k]) for k in keys]
        where = [position(x) for x in order]
        # The numbers behind the figure, for the report.
        print("%s: %s" % (label, "; ".join(
            "%s = %s: %.4g +- %.2g (95 %% interval; sd %.2g, n = %d)" % (
                arguments.x, "homogeneous" if position(x) != x else "%g" % x,
                m, mean_and_interval(points[k])[1], deviation(points[k]),
                len(points[k]))
            for x, m, k in zip(order, means, keys))))
        for k in keys:
            axes.plot([position(x) for x in abscissae[k]], points[k], ".",
                      color=colour, alpha=0.35, markersize=4)
        axes.errorbar(where, means, yerr=spreads,
                      xerr=x_spreads if arguments.bin else None,
                      fmt="o-", color=colour,
                      capsize=3, label=label, linewidth=1.3, markersize=5)
    if arguments.reference is not None:
        axes.axhline(arguments.reference, color="gray", linestyle="--",
                     linewidth=1)
    if arguments.log_x:
        axes.set_xscale("log")
        # Ticks at the values run: a study spans a decade or two at most.
        axes.set_xticks(positive)
        axes.set_xticklabels(["%.3g" % t for t in positive])
        axes.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    if homogeneous_position:
        ticks = positive + [homogeneous_position]
        axes.set_xticks(ticks)
        axes.set_xticklabels(["%.3g" % t for t in positive] +
                             ["homogeneous"])
    axes.set_xlabel(arguments.xlabel or arguments.x)
    axes.set_ylabel(arguments.ylabel or ", ".join(arguments.y))
    if arguments.title:
        axes.set_title(arguments.title, fontsize=10)
    axes.grid(alpha=0.3)
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(arguments.image, dpi=120)
    finite = all(math.isfinite(number(r[y], y)) for r in rows
                 for y in arguments.y)
    print("wrote %s (%d runs%s)" % (arguments.image, len(rows),
                                    "" if finite else ", some not finite"))


if __name__ == "__main__":
    main()
