"""Crack patterns of several runs side by side in one PNG, rendered with
ParaView without a display.

Usage:

    /usr/bin/python3 contrib/render_crack_patterns.py IMAGE.png \
        [--field failure_mode] [--min-damage 1] [--warp 100] [--columns N] \
        [--view X,Y,Z] [--up X,Y,Z] [--trim] [--crop-x A,B] \
        "LABEL=OUTPUT_DIR" ["LABEL=OUTPUT_DIR" ...]

Each OUTPUT_DIR must hold solution.pvd and cracks.pvd (Output/Write cracks);
its last time step is drawn by contrib/render_solution.py under pvpython
and xvfb-run (both Debian packages: paraview, xvfb), and the pictures are
put in a grid with their labels. The label ends at the last "=". --view
and --up set the camera as in render_solution.py (0,0,1 and 0,1,0 show a
disc face-on). --trim cuts each picture to the specimen (without the
scalar bar: say in the caption what the colours mean), so that slender
specimens fill the panel; --crop-x A,B then keeps the fraction A to B of
its width (0.6,1 for the last 40 % of a bar).
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib
# A file-only backend, selected before pyplot: no display is needed.
matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

from grainfrac_output import labelled  # noqa: E402


def trimmed(image, crop_x):
    """The part of a render_solution.py picture that shows the specimen:
    the bounding box of its non-white pixels above the scalar bar strip
    (the lowest 22 % of the picture), with a margin; then the fraction
    crop_x = "A,B" of its width."""
    height = image.shape[0]
    upper = image[: int(0.78 * height), :, :3]
    # The time label at the top left is text: skip the first rows.
    upper = upper[int(0.08 * height):]
    ink = (upper < 0.9).any(axis=2)
    rows = ink.any(axis=1).nonzero()[0]
    columns = ink.any(axis=0).nonzero()[0]
    if len(rows) == 0:
        return image
    top = int(0.08 * height) + max(rows[0] - 10, 0)
    bottom = int(0.08 * height) + rows[-1] + 10
    left, right = max(columns[0] - 10, 0), columns[-1] + 10
    start, end = (float(v) for v in crop_x.split(","))
    width = right - left
    left, right = left + int(start * width), left + int(end * width)
    return image[top:bottom, left:right]


def main():
    parser = argparse.ArgumentParser(
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("image")
    parser.add_argument("runs", nargs="+", metavar="LABEL=OUTPUT_DIR")
    parser.add_argument("--field", default="failure_mode")
    parser.add_argument("--min-damage", default="1")
    parser.add_argument("--warp", default="100")
    parser.add_argument("--columns", type=int, default=0)
    # Camera: render_solution.py's own defaults unless given.
    parser.add_argument("--view")
    parser.add_argument("--up")
    parser.add_argument("--trim", action="store_true")
    parser.add_argument("--crop-x", default="0,1")
    arguments = parser.parse_args()
    for tool in ("pvpython", "xvfb-run"):
        if shutil.which(tool) is None:
            sys.exit("error: %s is not installed (apt-get install paraview "
                     "xvfb)" % tool)
    renderer = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                            "render_solution.py")
    pictures = []
    with tempfile.TemporaryDirectory() as scratch:
        for index, run in enumerate(arguments.runs):
            label, directory = labelled(run)
            if not os.path.isfile(os.path.join(directory, "cracks.pvd")):
                sys.exit("error: %s has no cracks.pvd (set Output/Write "
                         "cracks = true)" % directory)
            picture = os.path.join(scratch, "%d.png" % index)
            # ParaView under Xvfb now and then aborts while it sets up
            # its context; a second attempt then succeeds.
            for _ in range(3):
                result = subprocess.run(
                    ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24",
                     "pvpython", renderer, directory, picture,
                     "--cracks", arguments.field, "--min-damage",
                     arguments.min_damage, "--warp", arguments.warp] +
                    [a for option in ("view", "up")
                     if getattr(arguments, option)
                     for a in ("--" + option, getattr(arguments, option))],
                    stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                    text=True)
                if os.path.isfile(picture):
                    break
            if not os.path.isfile(picture):
                sys.exit("error: rendering %s failed:\n%s" %
                         (directory, result.stdout[-2000:]))
            image = mpimg.imread(picture)
            if arguments.trim:
                image = trimmed(image, arguments.crop_x)
            pictures.append((label, image))
        columns = arguments.columns or min(len(pictures), 4)
        rows = (len(pictures) + columns - 1) // columns
        # Panels keep the pictures' aspect ratio, plus room for the title.
        aspect = max(p.shape[0] / p.shape[1] for _, p in pictures)
        figure, grid = plt.subplots(
            rows, columns, figsize=(4.2 * columns,
                                    (4.2 * aspect + 0.4) * rows),
            squeeze=False)
        for axes in grid.flat:
            axes.axis("off")
        for axes, (label, picture) in zip(grid.flat, pictures):
            axes.imshow(picture)
            axes.set_title(label, fontsize=10)
        figure.tight_layout()
        figure.savefig(arguments.image, dpi=130)
    print("wrote %s (%d runs)" % (arguments.image, len(pictures)))


if __name__ == "__main__":
    main()
