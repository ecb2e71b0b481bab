"""Plot the stress-strain curve of a uniaxial compression run.

Usage:

    /usr/bin/python3 contrib/plot_compression.py OUTPUT_DIR IMAGE.png

OUTPUT_DIR is a run with the `compression test' and `crack statistics'
postprocessors. Upper panel: axial_stress against axial_strain; lower
panel: the numbers of tensile and shear cracks and of damaged interfaces
against the same strain.
"""

import sys

import matplotlib
# A file-only backend, selected before pyplot: no display is needed.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from grainfrac_output import read_history  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rows = read_history(sys.argv[1], ["axial_stress", "axial_strain",
                                      "tensile_cracks"], "compression test")
    strain = [1e3 * float(r["axial_strain"]) for r in rows]
    figure, (upper, lower) = plt.subplots(2, 1, sharex=True, figsize=(7, 6),
                                          gridspec_kw={"height_ratios": [2, 1]})
    upper.plot(strain, [float(r["axial_stress"]) / 1e6 for r in rows])
    upper.set_ylabel("axial stress (MPa)")
    upper.grid(alpha=0.3)
    for column, label in (("tensile_cracks", "tensile cracks"),
                          ("shear_cracks", "shear cracks"),
                          ("damaged_interfaces", "damaged interfaces")):
        lower.plot(strain, [float(r[column]) for r in rows], label=label)
    lower.set_xlabel("axial strain (1e-3)")
    lower.set_ylabel("interfaces")
    lower.legend(fontsize=9)
    lower.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(sys.argv[2], dpi=120)
    print("wrote %s" % sys.argv[2])


if __name__ == "__main__":
    main()
