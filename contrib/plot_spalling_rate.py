"""Dynamic increase factor of spalling runs against the strain rate.

Usage:

    /usr/bin/python3 contrib/plot_spalling_rate.py IMAGE.png T_C E_EFF T RISE \
        "LABEL:P1=OUTPUT_DIR1,P2=OUTPUT_DIR2,..." ["LABEL:..." ...]

Each series is a set of runs with the `spalling test' postprocessor, one per
pulse amplitude P (Pa). T and RISE are the pulse's duration and rise time
(s), T_C the interface tensile strength (Pa), E_EFF the bar's effective
Young's modulus (Pa). The strain rate of a run is that of the net tension
behind the reflected peak, 2 P / ((T - RISE) E_EFF); the dynamic increase
factor is f_td by pull-back over T_C.
"""

import sys

import matplotlib
# A file-only backend, selected before pyplot: no display is needed.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from grainfrac_output import read_history  # noqa: E402


def pullback_strength(directory):
    rows = read_history(directory, ["pullback_strength"], "spalling test")
    return float(rows[-1]["pullback_strength"])


def main():
    if len(sys.argv) < 7:
        sys.exit(__doc__)
    image = sys.argv[1]
    t_c, modulus, duration, rise = (float(a) for a in sys.argv[2:6])
    figure, axes = plt.subplots(figsize=(6.5, 4.5))
    for series in sys.argv[6:]:
        label, runs = series.split(":", 1)
        points = []
        for run in runs.split(","):
            amplitude, directory = run.split("=", 1)
            rate = 2 * float(amplitude) / ((duration - rise) * modulus)
            points.append((rate, pullback_strength(directory) / t_c))
        points.sort()
        axes.plot([p[0] for p in points], [p[1] for p in points], "o-",
                  label=label)
    axes.axhline(1.0, color="gray", linestyle="--", linewidth=1)
    axes.set_xscale("log")
    axes.set_xlabel("strain rate (1/s)")
    axes.set_ylabel("dynamic increase factor f_td / t_c")
    axes.legend(fontsize=9)
    axes.grid(alpha=0.3, which="both")
    figure.tight_layout()
    figure.savefig(image, dpi=120)
    print("wrote %s" % image)


if __name__ == "__main__":
    main()
