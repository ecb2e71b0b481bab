"""Free-surface velocity of spalling runs against time.

Usage:

    /usr/bin/python3 contrib/plot_free_surface_velocity.py IMAGE.png \
        "LABEL=OUTPUT_DIR" ["LABEL=OUTPUT_DIR" ...]

The label ends at the last "=" of each argument.

Each run needs the `spalling test' postprocessor (column
free_surface_velocity of history.csv). The drop after the first peak is
the pull-back; its depth gives f_td = 1/2 rho S_w (v_max - v_pullback). The
legend gives each run's f_td by pull-back and the number of spall planes.
"""

import sys

import matplotlib
# A file-only backend, selected before pyplot: no display is needed.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from grainfrac_output import labelled, read_history  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    figure, axes = plt.subplots(figsize=(6.5, 4.5))
    for series in sys.argv[2:]:
        label, directory = labelled(series)
        rows = read_history(directory, ["free_surface_velocity"],
                            "spalling test")
        time = [1e6 * float(r["time"]) for r in rows]
        velocity = [float(r["free_surface_velocity"]) for r in rows]
        last = rows[-1]
        axes.plot(time, velocity, linewidth=1.2,
                  label="%s: f_td %.1f MPa, %d spall planes"
                  % (label, float(last["pullback_strength"]) / 1e6,
                     int(float(last.get("spall_planes", 0)))))
    axes.set_xlabel("time (us)")
    axes.set_ylabel("free-surface velocity (m/s)")
    axes.legend(fontsize=9)
    axes.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(sys.argv[1], dpi=120)
    print("wrote %s" % sys.argv[1])


if __name__ == "__main__":
    main()
