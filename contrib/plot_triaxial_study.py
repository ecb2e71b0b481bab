#!/usr/bin/env python3
"""The figure of the triaxial study (parameter_files/studies/
triaxial_confinement.json): peak axial stress sigma_1 against the confining
pressure p with a least-squares Mohr-Coulomb line sigma_1 = C0 + k p
(phi = asin((k - 1) / (k + 1)), c = C0 (1 - sin phi) / (2 cos phi)) and
the line of the interfaces' own c_c and phi, and the deviator against the
axial strain of each run. Prints the fit.

    python3 contrib/plot_triaxial_study.py STUDY_OUTPUT figure.png
        [--cohesion 30e6] [--friction-angle 35]

STUDY_OUTPUT is the study's output directory (its table.csv and runs/)."""

import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def mohr_coulomb(k, c0):
    phi = math.asin((k - 1) / (k + 1))
    return math.degrees(phi), c0 * (1 - math.sin(phi)) / (2 * math.cos(phi))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("study")
    parser.add_argument("figure")
    parser.add_argument("--cohesion", type=float, default=30e6,
                        help="the interfaces' c_c (Pa)")
    parser.add_argument("--friction-angle", type=float, default=35,
                        help="the interfaces' phi_c (degrees)")
    arguments = parser.parse_args()
    with open(os.path.join(arguments.study, "table.csv")) as stream:
        rows = [r for r in csv.DictReader(stream) if r["status"] == "finished"]
    rows.sort(key=lambda r: float(r["confinement_MPa"]))
    figure, (envelope, curves) = plt.subplots(1, 2, figsize=(11, 4.2))
    pressures, peaks = [], []
    for row in rows:
        p = float(row["confinement_MPa"])
        pressures.append(p)
        peaks.append(float(row["sigma_1_peak_MPa"]))
        with open(os.path.join(arguments.study, "runs", row["run"], "output",
                               "history.csv")) as stream:
            history = list(csv.DictReader(stream))
        curves.plot([100 * float(h["axial_strain"]) for h in history],
                    [float(h["axial_stress"]) / 1e6 for h in history],
                    label="p = %g MPa" % p)
    n = len(pressures)
    sx, sy = sum(pressures), sum(peaks)
    sxx = sum(p * p for p in pressures)
    sxy = sum(p * s for p, s in zip(pressures, peaks))
    k = (n * sxy - sx * sy) / (n * sxx - sx * sx)
    c0 = (sy - k * sx) / n
    phi, c = mohr_coulomb(k, c0)
    phi_i = math.radians(arguments.friction_angle)
    k_i = (1 + math.sin(phi_i)) / (1 - math.sin(phi_i))
    c0_i = 2 * arguments.cohesion / 1e6 * math.cos(phi_i) / (1 - math.sin(phi_i))
    print("fit: sigma_1 = %.1f MPa + %.3f p: phi = %.1f degrees, c = %.1f MPa;"
          " largest residual %.1f MPa" % (
              c0, k, phi, c,
              max(abs(s - c0 - k * p) for p, s in zip(pressures, peaks))))
    print("interfaces: sigma_1 = %.1f MPa + %.3f p (phi = %g, c = %g MPa)" % (
        c0_i, k_i, arguments.friction_angle, arguments.cohesion / 1e6))
    line = [0, 1.05 * max(pressures)]
    envelope.plot(pressures, peaks, "ko", label="model: peak sigma_1")
    envelope.plot(line, [c0 + k * x for x in line], "k-",
                  label="fit: phi = %.0f deg, c = %.1f MPa" % (phi, c))
    envelope.plot(line, [c0_i + k_i * x for x in line], "r--",
                  label="interfaces: phi = %g deg, c = %g MPa" % (
                      arguments.friction_angle, arguments.cohesion / 1e6))
    envelope.set_xlabel("confining pressure p (MPa)")
    envelope.set_ylabel("peak axial stress sigma_1 (MPa)")
    envelope.set_title("Triaxial strength")
    curves.set_xlabel("axial strain (%)")
    curves.set_ylabel("deviator sigma_1 - p (MPa)")
    curves.set_title("Deviator against axial strain")
    for axes in (envelope, curves):
        axes.legend(fontsize=8)
        axes.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(arguments.figure, dpi=110)


if __name__ == "__main__":
    main()
