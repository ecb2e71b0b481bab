"""Plot the indirect tensile stress 2 P / (pi D t) of Brazilian disc runs.

Usage:

    /usr/bin/python3 contrib/plot_brazilian.py IMAGE.png T_C \
        LABEL=OUTPUT_DIR [LABEL=OUTPUT_DIR ...]

Each OUTPUT_DIR is a run with the `brazilian test' postprocessor. The curves
are brazilian_tensile_stress / T_C (T_C the tensile strength of the
interfaces, Pa) against time; a marker shows each run's sigma_t (the
brazilian_strength column, the peak before the split).
"""

import sys

import matplotlib
# A file-only backend, selected before pyplot: no display is needed.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from grainfrac_output import labelled, read_history  # noqa: E402


def read(directory):
    rows = read_history(directory, ["brazilian_tensile_stress"],
                        "brazilian test")
    return ([float(r["time"]) for r in rows],
            [float(r["brazilian_tensile_stress"]) for r in rows],
            float(rows[-1]["brazilian_strength"]))


def main():
    if len(sys.argv) < 4 or any("=" not in a for a in sys.argv[3:]):
        sys.exit(__doc__)
    image, t_c = sys.argv[1], float(sys.argv[2])
    figure, axes = plt.subplots(figsize=(7, 4.5))
    for argument in sys.argv[3:]:
        label, directory = labelled(argument)
        time, stress, strength = read(directory)
        line, = axes.plot([1e3 * t for t in time], [s / t_c for s in stress],
                          label="%s: sigma_t = %.2f t_c" % (label, strength / t_c))
        peak = next(i for i, s in enumerate(stress) if s == strength)
        axes.plot([1e3 * time[peak]], [strength / t_c], "o",
                  color=line.get_color())
    axes.axhline(1.0, color="gray", linestyle="--", linewidth=1)
    axes.set_xlabel("time (ms)")
    axes.set_ylabel("2 P / (pi D t) / t_c")
    axes.set_ylim(bottom=0)
    axes.legend(loc="lower right", fontsize=9)
    axes.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(image, dpi=120)
    print("wrote %s" % image)


if __name__ == "__main__":
    main()
