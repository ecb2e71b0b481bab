"""Plot the stress ahead of a crack tip against the K_I field.

Usage:

    /usr/bin/python3 contrib/plot_crack_tip.py OUTPUT_DIR IMAGE.png \
        SIGMA A W SEGMENT_LENGTH

OUTPUT_DIR is a run with the `crack tip stress' postprocessor; SIGMA is the
remote tension (Pa), A the edge-crack length and W the plate width (m),
SEGMENT_LENGTH the postprocessor's segment length (m). The last history row
is compared with K_I / sqrt(2 pi r), K_I = C_g SIGMA sqrt(pi A) and the
edge-crack factor C_g(A/W); the band 2 L <= r <= A/5 is shaded.
"""

import math
import sys

import matplotlib
# A file-only backend, selected before pyplot: no display is needed.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from grainfrac_output import read_history  # noqa: E402


def main():
    if len(sys.argv) != 7:
        sys.exit(__doc__)
    directory, image = sys.argv[1], sys.argv[2]
    sigma, a, width, segment = (float(v) for v in sys.argv[3:7])
    last = read_history(directory, ["crack_tip_stress_1"],
                        "crack tip stress")[-1]
    x = a / width
    c_g = 1.12 - 0.231 * x + 10.55 * x**2 - 21.72 * x**3 + 30.39 * x**4
    k_i = c_g * sigma * math.sqrt(math.pi * a)
    radii, stresses = [], []
    k = 1
    while "crack_tip_stress_%d" % k in last:
        radii.append((k - 0.5) * segment)
        stresses.append(float(last["crack_tip_stress_%d" % k]))
        k += 1
    if not radii:
        sys.exit("error: no crack_tip_stress_<k> columns in %s" % directory)
    figure, axes = plt.subplots(figsize=(6.5, 4.5))
    fine = [radii[0] * (radii[-1] / radii[0]) ** (i / 100) for i in range(101)]
    axes.plot([1e3 * r for r in fine],
              [k_i / math.sqrt(2 * math.pi * r) / 1e6 for r in fine],
              label="K_I / sqrt(2 pi r), C_g = %.3f" % c_g)
    axes.plot([1e3 * r for r in radii], [s / 1e6 for s in stresses], "o",
              label="interfaces, F / A per segment")
    axes.axvspan(2e3 * segment, 1e3 * a / 5, color="gray", alpha=0.15,
                 label="2 h <= r <= a/5")
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("distance from the tip r (mm)")
    axes.set_ylabel("sigma_yy (MPa)")
    axes.legend(fontsize=9)
    axes.grid(alpha=0.3, which="both")
    figure.tight_layout()
    figure.savefig(image, dpi=120)
    print("wrote %s" % image)


if __name__ == "__main__":
    main()
