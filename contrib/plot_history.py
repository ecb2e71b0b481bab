"""Plot columns of a GrainFrac history.csv against time.

Usage:

    /usr/bin/python3 contrib/plot_history.py OUTPUT_DIR/history.csv IMAGE.png \
        [--columns a,b,c]

Default columns: kinetic_energy, grain_strain_energy, interface_energy,
external_work. Columns with different units (say, an energy and a force)
are put on separate panels sharing the time axis, so that every y axis
carries exactly one unit.
"""

import argparse
import csv
import math
import re
import sys

import matplotlib
# Select a file-only backend before pyplot is imported: the script must run
# on machines without a display.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (must follow use("Agg"))

DEFAULT_COLUMNS = ["kinetic_energy", "grain_strain_energy",
                   "interface_energy", "external_work"]

# (pattern on the column name, quantity, unit); first match wins. The
# gauge columns are named gauge_<name>_<u|v><x|y|z> and
# gauge_<name>_s<xx|yy|...>, boundary forces force_<load>_<x|y|z>.
UNIT_RULES = [
    (r"energy_balance_error$", "relative error", "-"),
    (r"(energy|_work|dissipation)$", "energy", "J"),
    (r"^force_", "force", "N"),
    (r"_v[xyz]$", "velocity", "m/s"),
    (r"_u[xyz]$", "displacement", "m"),
    (r"_s[xyz]{2}$", "stress", "Pa"),
    (r"^step$", "step", "-"),
]


def parse_arguments():
    parser = argparse.ArgumentParser(
        description="Plot columns of a GrainFrac history.csv against time.")
    parser.add_argument("history", help="history.csv written by GrainFrac")
    parser.add_argument("image", help="image file to write (e.g. PNG)")
    parser.add_argument("--columns", default=",".join(DEFAULT_COLUMNS),
                        help="comma-separated column names "
                             "(default: %(default)s)")
    return parser.parse_args()


def quantity_and_unit(column):
    for pattern, quantity, unit in UNIT_RULES:
        if re.search(pattern, column):
            return quantity, unit
    return "value", "?"


def read_history(path):
    """Return {column name: list of floats} from a CSV file with header."""
    with open(path, newline="") as stream:
        reader = csv.reader(stream)
        try:
            header = [name.strip() for name in next(reader)]
        except StopIteration:
            sys.exit("error: %s is empty" % path)
        columns = {name: [] for name in header}
        for line_number, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) != len(header):
                sys.exit("error: %s:%d has %d values, header has %d"
                         % (path, line_number, len(row), len(header)))
            for name, value in zip(header, row):
                # A run that diverged may print "nan" or "inf"; float()
                # accepts both, and matplotlib leaves gaps for NaN.
                columns[name].append(float(value))
    return columns


def time_scale(t_max):
    """Pick a time unit that keeps tick labels free of exponents.

    Wave-propagation runs last microseconds, quasi-static ones much longer.
    """
    if t_max < 1e-3:
        return 1e6, "\u00b5s"
    if t_max < 1.0:
        return 1e3, "ms"
    return 1.0, "s"


def main():
    args = parse_arguments()
    history = read_history(args.history)
    if "time" not in history:
        sys.exit("error: %s has no 'time' column" % args.history)

    wanted = [c.strip() for c in args.columns.split(",") if c.strip()]
    missing = [c for c in wanted if c not in history]
    if missing or not wanted:
        sys.exit("error: unknown column(s): %s\navailable: %s"
                 % (", ".join(missing) or "(none given)",
                    ", ".join(name for name in history if name != "time")))

    # One panel per unit, in the order the units first appear.
    panels = {}
    for column in wanted:
        panels.setdefault(quantity_and_unit(column), []).append(column)

    times = history["time"]
    t_max = max((abs(t) for t in times if math.isfinite(t)), default=0.0)
    factor, t_unit = time_scale(t_max)
    scaled_times = [t * factor for t in times]

    figure, axes = plt.subplots(len(panels), 1, sharex=True, squeeze=False,
                                figsize=(9.0, 3.2 + 2.3 * len(panels)))
    for axis, ((quantity, unit), columns) in zip(axes[:, 0], panels.items()):
        for column in columns:
            axis.plot(scaled_times, history[column],
                      label=column.replace("_", " "), linewidth=1.6)
        axis.set_ylabel("%s (%s)" % (quantity, unit) if unit != "-"
                        else quantity)
        axis.grid(True, linestyle=":", linewidth=0.8)
        # Legend above the panel, in a row: inside the axes it would always
        # hide some part of the curves (e.g. the rise of the external work).
        axis.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0),
                    ncol=min(len(columns), 4), frameon=False,
                    fontsize="small")
        # Scientific notation with a shared exponent keeps labels short for
        # the typical SI magnitudes (micrometres, megapascals).
        axis.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4),
                              useMathText=True)
    axes[-1, 0].set_xlabel("time (%s)" % t_unit)
    axes[-1, 0].set_xlim(min(scaled_times), max(scaled_times))
    figure.tight_layout()
    figure.savefig(args.image, dpi=120)
    print("wrote %s (%s)" % (args.image, ", ".join(wanted)))


if __name__ == "__main__":
    main()
