"""The first spall plane of the brittle spalling bar against 1-D theory, at
several resolutions and time-step scale factors (issue 14,
doc/validation.md).

Usage:

    /usr/bin/python3 contrib/plot_spalling_convergence.py \
        study-spalling-convergence/table.csv IMAGE.png

The table comes from contrib/grainfrac_study.py with
parameter_files/studies/spalling_convergence.json: labels pulse_amplitude,
rise_time, cells ("nx, ny, nz" along a bar of --length m) and
time_step_factor, and the derived columns spall_distance_theory and
spall_distance_error. Plots the error in cells of each mesh against the
theory's distance in cells, one panel per time-step factor (errors beyond
15 cells at the axis's edge), and prints the table of errors (mm) with the
error in cells beside it; then the same for the first broken faces, read
from each run's history.csv in the study's runs/ folder beside the table.
"""

import argparse
import csv
import os
import sys

import matplotlib
# A file-only backend, selected before pyplot: no display is needed.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


# The error axis's extent (cells).
LIMIT = 15


def main():
    parser = argparse.ArgumentParser(
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("table")
    parser.add_argument("image")
    parser.add_argument("--tensile-strength", type=float, default=10e6,
                        help="t_c of the interfaces (Pa)")
    parser.add_argument("--length", type=float, default=0.4,
                        help="the bar's length along its axis (m)")
    arguments = parser.parse_args()
    with open(arguments.table) as stream:
        rows = [r for r in csv.DictReader(stream)
                if r.get("status", "finished") == "finished"]
    if not rows:
        sys.exit("error: no finished runs in %s" % arguments.table)

    def cell(row):
        return arguments.length / int(row["cells"].split(",")[0])

    factors = sorted({float(r["time_step_factor"]) for r in rows})
    meshes = sorted({r["cells"] for r in rows},
                    key=lambda c: int(c.split(",")[0]))
    figure, panels = plt.subplots(1, len(factors), figsize=(5.5 * len(factors),
                                                            4.2), sharey=True)
    if len(factors) == 1:
        panels = [panels]
    for factor, panel in zip(factors, panels):
        for mesh, marker in zip(meshes, "o^sD"):
            chosen = [r for r in rows if r["cells"] == mesh and
                      float(r["time_step_factor"]) == factor]
            h = cell(chosen[0])
            # Errors beyond the axis (a bar broken at its loaded end) are
            # drawn at its edge; the table has their values.
            panel.scatter([float(r["spall_distance_theory"]) / h
                           for r in chosen],
                          [max(-LIMIT, min(LIMIT,
                                           float(r["spall_distance_error"]) /
                                           h)) for r in chosen],
                          marker=marker, label="%.2f mm cells (%s)" % (
                              1e3 * h, mesh))
        for bound in (-2, 2):
            panel.axhline(bound, color="grey", linestyle="--", linewidth=0.8)
        panel.axhline(0, color="grey", linewidth=0.8)
        panel.set_ylim(-LIMIT - 1, LIMIT + 1)
        panel.set_xscale("log")
        panel.set_xlabel("1-D theory's distance from the free end (cells)")
        panel.set_title("time-step scale factor %g" % factor)
        panel.grid(alpha=0.3)
        panel.legend(fontsize=8)
    panels[0].set_ylabel("first spall plane - theory (cells)")
    figure.tight_layout()
    figure.savefig(arguments.image, dpi=110)

    print("P_max / t_c | rise (us) | theory (mm) | " + " | ".join(
        "%s, factor %g" % (m, f) for m in meshes for f in factors))
    keys = sorted({(float(r["pulse_amplitude"]), float(r["rise_time"]))
                   for r in rows})
    for amplitude, rise in keys:
        cells = []
        theory = None
        for mesh in meshes:
            for factor in factors:
                r = run_of(rows, amplitude, rise, mesh, factor)
                if r is None:
                    cells.append("-")
                    continue
                theory = float(r["spall_distance_theory"])
                error = float(r["spall_distance_error"])
                cells.append("%+.1f (%+.1f)" % (1e3 * error,
                                                error / cell(r)))
        print("%.1f | %.0f | %.1f | %s" % (amplitude / arguments.tensile_strength, rise * 1e6,
                                           1e3 * theory, " | ".join(cells)))

    print()
    print("the first broken faces (their centroid) less theory, mm (cells)")
    print("P_max / t_c | rise (us) | " + " | ".join(
        "%s, factor %g" % (m, f) for m in meshes for f in factors))
    for amplitude, rise in keys:
        cells = []
        for mesh in meshes:
            for factor in factors:
                r = run_of(rows, amplitude, rise, mesh, factor)
                first = (first_broken_faces(arguments.table, r,
                                            arguments.length)
                         if r is not None else None)
                if first is None:
                    cells.append("-")
                    continue
                error = first - float(r["spall_distance_theory"])
                cells.append("%+.1f (%+.1f)" % (1e3 * error, error / cell(r)))
        print("%.1f | %.0f | %s" % (amplitude / arguments.tensile_strength,
                                    rise * 1e6, " | ".join(cells)))


def run_of(rows, amplitude, rise, mesh, factor):
    """The row of the run with that pulse, mesh and time-step factor, or
    None."""
    for r in rows:
        if (float(r["pulse_amplitude"]) == amplitude and
                float(r["rise_time"]) == rise and r["cells"] == mesh and
                float(r["time_step_factor"]) == factor):
            return r
    return None


def first_broken_faces(table, row, length):
    """Distance from the free end (m) of the centroid of the interfaces
    that broke first: crack_centroid_x at the first history row with a
    crack area (faces that break in one interval, at two places, share
    one centroid). None if the run's history is not beside the table or
    nothing broke."""
    path = os.path.join(os.path.dirname(os.path.abspath(table)), "runs",
                        row["run"], "output", "history.csv")
    if not os.path.exists(path):
        return None
    with open(path) as stream:
        for line in csv.DictReader(stream):
            if float(line["crack_area"]) > 0:
                return length - float(line["crack_centroid_x"])
    return None


if __name__ == "__main__":
    main()
