"""Render one time step of a GrainFrac solution to a PNG with ParaView.

Usage (headless):

    xvfb-run -a -s "-screen 0 1280x1024x24" \
        pvpython contrib/render_solution.py OUTPUT_DIR IMAGE.png \
        [--field NAME] [--time T] [--warp FACTOR] [--edges auto|on|off]
        [--cracks CRACK_FIELD] [--opacity O] [--min-damage D]
        [--view X,Y,Z] [--up X,Y,Z]

OUTPUT_DIR is the directory holding solution.pvd (the path of the .pvd file
itself is accepted too). The mesh is warped by the displacement field and
coloured by NAME; vector fields are coloured by their magnitude.

With --cracks, the damaged interfaces of cracks.pvd (same directory) are
drawn too, warped by the same factor and coloured by CRACK_FIELD (damage,
failure_mode, normal_opening, shear_opening, strength_factor); the grains
are then drawn translucent (--opacity, default 0.25) so that inner cracks
show, and the scalar bar is the crack field's. --min-damage keeps only the
interfaces whose damage is at least D (1: the broken ones).
"""

import argparse
import math
import os
import sys
import xml.etree.ElementTree as ElementTree

from paraview.simple import (ColorBy, GetColorTransferFunction,
                             GetScalarBar, PVDReader, Render, SaveScreenshot,
                             Show, Text, Threshold, WarpByVector,
                             CreateView, OpenDataFile)

IMAGE_SIZE = [1200, 800]

# Fraction of the specimen size that the largest displacement should appear
# as when the warp factor is chosen automatically. Elastic-wave displacements
# are microns on a 0.2 m bar, so without magnification nothing is visible.
AUTO_WARP_FRACTION = 0.05


def parse_arguments():
    parser = argparse.ArgumentParser(
        description="Render a GrainFrac solution time step to a PNG.")
    parser.add_argument("output_dir",
                        help="directory containing solution.pvd")
    parser.add_argument("image", help="PNG file to write")
    parser.add_argument("--field", default="von_mises_stress",
                        help="field to colour by (default: %(default)s)")
    parser.add_argument("--time", type=float, default=None,
                        help="time to show; the closest written step is "
                             "used (default: last step)")
    parser.add_argument("--warp", type=float, default=None,
                        help="displacement scale factor (default: chosen so "
                             "the largest displacement is ~5%% of the "
                             "specimen size; 0 disables warping)")
    parser.add_argument("--edges", choices=("auto", "on", "off"),
                        default="auto",
                        help="draw cell (grain) edges; 'auto' draws them "
                             "only if cells are large enough on screen "
                             "(default: %(default)s)")
    parser.add_argument("--cracks", default=None, metavar="CRACK_FIELD",
                        help="also draw cracks.pvd coloured by CRACK_FIELD")
    parser.add_argument("--min-damage", type=float, default=0.0,
                        help="draw only interfaces with at least this "
                             "damage (default: %(default)s)")
    parser.add_argument("--opacity", type=float, default=0.25,
                        help="opacity of the grains when cracks are drawn "
                             "(default: %(default)s)")
    parser.add_argument("--view", default="0.35,-1,0.55",
                        help="direction from the specimen to the camera, "
                             "x,y,z (default: %(default)s; 0,0,1 looks at "
                             "a disc face-on)")
    parser.add_argument("--up", default="0,0,1",
                        help="the direction shown upward, x,y,z (default: "
                             "%(default)s)")
    return parser.parse_args()


def vector_argument(text, option):
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 3 or not any(values):
        sys.exit("error: %s needs three numbers x,y,z, not all zero: %r"
                 % (option, text))
    return values


def field_unit(name):
    """Physical unit of a GrainFrac output field, or '' if dimensionless."""
    if name.startswith("stress") or name.endswith("_stress"):
        return "Pa"
    if name == "displacement":
        return "m"
    if name == "velocity":
        return "m/s"
    if name.endswith("opening"):
        return "m"
    # phase, grain_id, mpi_rank and anything unknown: no unit.
    return ""


def fail(message):
    """Report an error and stop with a non-zero status.

    os._exit rather than sys.exit, for the same reason as at the end of the
    script: a normal interpreter shutdown may crash in ParaView's teardown.
    """
    sys.stderr.write("error: %s\n" % message)
    sys.stderr.flush()
    os._exit(2)


def find_field(source, name):
    """Return (association, array_info) for NAME, preferring point data.

    deal.II may write a quantity either per point or per cell depending on
    the postprocessor, so the script must not assume one or the other.
    """
    for association, arrays in (("POINTS", source.PointData),
                                ("CELLS", source.CellData)):
        if name in arrays.keys():
            return association, arrays[name]
    available = sorted(set(source.PointData.keys()) |
                       set(source.CellData.keys()))
    fail("field '%s' not found; available fields: %s"
         % (name, ", ".join(available)))


def specimen_size(bounds):
    """Largest edge of the axis-aligned bounding box."""
    return max(bounds[1] - bounds[0], bounds[3] - bounds[2],
               bounds[5] - bounds[4])


def choose_time(available, requested):
    if not available:
        # A single data set without time information.
        return None
    if requested is None:
        return available[-1]
    return min(available, key=lambda t: abs(t - requested))


def nice_ticks(lo, hi, target=5):
    """Round tick values (1, 2, 2.5 or 5 times a power of ten) inside [lo, hi].

    Ticks too close to either end are dropped: the scalar bar always prints
    the exact range at the ends, and a tick there would overlap that label.
    """
    span = hi - lo
    if span <= 0.0:
        return []
    raw = span / target
    power = 10.0 ** math.floor(math.log10(raw))
    step = next(m * power for m in (1.0, 2.0, 2.5, 5.0, 10.0)
                if m * power >= raw)
    margin = 0.12 * span
    ticks = []
    tick = math.ceil(lo / step) * step
    while tick <= hi:
        if lo + margin < tick < hi - margin:
            # Snap values that should be zero but come out as 1e-22 or so.
            ticks.append(0.0 if abs(tick) < 1e-9 * step else tick)
        tick += step
    return ticks


def set_camera(view, bounds, image_size, direction, view_up):
    """Isometric-ish view from the front, slightly above and to the right.

    A true isometric view (1,1,1) would leave a long bar as a thin diagonal
    sliver, so the direction is mostly side-on with enough elevation and
    azimuth to show the top and end faces (and thus the 3D shape).

    ResetCamera fits the bounding sphere, which for a slender specimen leaves
    most of the picture empty. Instead, the parallel projection is fitted to
    the bounding box as seen from the camera, keeping the bottom strip of the
    image free for the scalar bar.
    """
    centre = [0.5 * (bounds[0] + bounds[1]),
              0.5 * (bounds[2] + bounds[3]),
              0.5 * (bounds[4] + bounds[5])]
    direction = normalised(list(direction))
    view_up = list(view_up)
    # Screen axes: the camera looks along -direction, so its right-hand axis
    # is (-direction) x up = up x direction; "up" is then re-orthogonalised.
    right = cross(view_up, direction)
    if dot(right, right) < 1e-12:
        sys.exit("error: --up must not be parallel to --view")
    right = normalised(right)
    up = cross(direction, right)

    # Half extents of the bounding box on screen, in model units.
    corners = [[bounds[i], bounds[2 + j], bounds[4 + k]]
               for i in (0, 1) for j in (0, 1) for k in (0, 1)]
    half_width = max(abs(dot(sub(c, centre), right)) for c in corners)
    half_height = max(abs(dot(sub(c, centre), up)) for c in corners)

    aspect = float(image_size[0]) / image_size[1]
    bottom_reserve = 0.22  # fraction of the height kept for the scalar bar
    margin = 1.08          # a little white space around the specimen
    usable_height = 1.0 - bottom_reserve
    scale = margin * max(half_height / usable_height, half_width / aspect)

    # Move the focal point down so the specimen sits centred in the part of
    # the image above the scalar bar.
    focal = [c - bottom_reserve * scale * u for c, u in zip(centre, up)]
    distance = 3.0 * specimen_size(bounds)
    view.CameraFocalPoint = focal
    view.CameraPosition = [f + distance * d for f, d in zip(focal, direction)]
    view.CameraViewUp = up
    view.CameraParallelProjection = 1
    view.CameraParallelScale = scale
    # Pixels per model length unit, for deciding whether edges fit.
    return image_size[1] / (2.0 * scale)


def cells_large_enough(bounds, n_cells, pixels_per_unit, min_pixels=8.0):
    """Whether a typical cell is at least MIN_PIXELS wide on screen.

    The typical cell size is estimated from the bounding box volume, which
    is exact for a box and good enough for anything else; directions of zero
    extent (flat specimens) are left out of the estimate.
    """
    extents = [bounds[2 * i + 1] - bounds[2 * i] for i in range(3)]
    extents = [e for e in extents if e > 0.0]
    if not extents or n_cells <= 0:
        return False
    volume = 1.0
    for e in extents:
        volume *= e
    cell_size = (volume / n_cells) ** (1.0 / len(extents))
    return cell_size * pixels_per_unit >= min_pixels


def normalised(v):
    length = math.sqrt(dot(v, v))
    return [x / length for x in v]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0]]


def main():
    args = parse_arguments()

    pvd = args.output_dir
    if os.path.isdir(pvd):
        pvd = os.path.join(pvd, "solution.pvd")
    if not os.path.isfile(pvd):
        fail("%s does not exist" % pvd)

    reader = PVDReader(FileName=pvd)
    time = choose_time(list(reader.TimestepValues or []), args.time)
    if time is None:
        reader.UpdatePipeline()
    else:
        reader.UpdatePipeline(time)

    association, info = find_field(reader, args.field)
    is_vector = info.GetNumberOfComponents() > 1

    # Warp by displacement. The automatic factor uses the displacement at
    # the displayed time so that every picture shows a visible deformation.
    source = reader
    warp = args.warp
    if "displacement" in reader.PointData.keys():
        if warp is None:
            max_u = reader.PointData["displacement"].GetRange(-1)[1]
            size = specimen_size(reader.GetDataInformation().GetBounds())
            warp = AUTO_WARP_FRACTION * size / max_u if max_u > 0 else 0.0
        if warp != 0.0:
            source = WarpByVector(Input=reader,
                                  Vectors=["POINTS", "displacement"],
                                  ScaleFactor=warp)
    else:
        warp = 0.0
        print("warning: no point field 'displacement', not warping")

    view = CreateView("RenderView")
    view.ViewSize = IMAGE_SIZE
    if time is not None:
        view.ViewTime = time
    # ParaView >= 5.10 takes the background from the colour palette unless
    # told otherwise; a white background suits documentation.
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    view.OrientationAxesVisibility = 1
    if hasattr(view, "OrientationAxesLabelColor"):
        view.OrientationAxesLabelColor = [0.0, 0.0, 0.0]

    display = Show(source, view)
    display.Representation = "Surface"
    # More ambient, less diffuse light than the default: with ParaView's
    # light kit alone the faces turned away from the key light get so dark
    # that the low end of the colour map is hard to tell apart.
    display.Ambient = 0.6
    display.Diffuse = 0.5
    if is_vector:
        ColorBy(display, (association, args.field, "Magnitude"))
    else:
        ColorBy(display, (association, args.field))

    # The cracks: their own reader, warped alike, and they own the colour bar.
    if args.cracks is not None:
        crack_file = os.path.join(os.path.dirname(pvd), "cracks.pvd")
        if not os.path.isfile(crack_file):
            fail("%s does not exist (a law without damage, or Output/Write "
                 "cracks = false)" % crack_file)
        # The record of the displayed time, read directly: ParaView 5.11
        # crashes when a Threshold follows a PVDReader of these pieces.
        records = [(float(entry.get("timestep")), entry.get("file"))
                   for entry in ElementTree.parse(crack_file).iter("DataSet")]
        chosen = records[-1] if time is None else min(
            records, key=lambda record: abs(record[0] - time))
        # Times before the first damage have no record.
        if time is not None and time < records[0][0] * (1 - 1e-9):
            fail("no interface is damaged yet at t = %g s (the first crack "
                 "record is at %g s)" % (time, records[0][0]))
        cracks = OpenDataFile(os.path.join(os.path.dirname(crack_file),
                                           chosen[1]))
        cracks.UpdatePipeline()
        if args.cracks not in cracks.PointData.keys():
            fail("crack field '%s' not found; available: %s"
                 % (args.cracks, ", ".join(sorted(cracks.PointData.keys()))))
        crack_source = cracks
        if args.min_damage > 0:
            crack_source = Threshold(Input=cracks,
                                     Scalars=["POINTS", "damage"])
            # ParaView 5.10 and later name the range LowerThreshold and
            # UpperThreshold; older versions ThresholdRange.
            if hasattr(crack_source, "LowerThreshold"):
                crack_source.LowerThreshold = args.min_damage
                crack_source.UpperThreshold = 1.0
            else:
                crack_source.ThresholdRange = [args.min_damage, 1.0]
        if warp:
            crack_source = WarpByVector(Input=crack_source,
                                        Vectors=["POINTS", "displacement"],
                                        ScaleFactor=warp)
        display.Opacity = args.opacity
        ColorBy(display, None)
        display.AmbientColor = display.DiffuseColor = [0.75, 0.75, 0.75]
        crack_display = Show(crack_source, view)
        crack_display.Representation = "Surface"
        crack_display.Ambient = 0.6
        crack_display.Diffuse = 0.5
        ColorBy(crack_display, ("POINTS", args.cracks))
        display = crack_display
        association, info = "POINTS", cracks.PointData[args.cracks]
        args.field = args.cracks
        is_vector = False

    # Take the colour range from the displayed time step only, not from the
    # whole series, so a pulse that is weaker at this time is still visible.
    lo, hi = info.GetRange(-1 if is_vector else 0)
    lut = GetColorTransferFunction(args.field)
    # Keep the range set below; otherwise rendering may reset it to the
    # data range.
    lut.AutomaticRescaleRangeMode = "Never"
    if lo < 0.0 < hi and not is_vector:
        # Signed quantity (e.g. stress_xx): symmetric range with a diverging
        # map so that zero is the neutral colour and signs are comparable.
        hi = max(-lo, hi)
        lo = -hi
        lut.ApplyPreset("Cool to Warm", True)
    else:
        # Non-negative quantities (von Mises stress, magnitudes) start at 0
        # so that the colour is proportional to the value; a range starting
        # at some small noise level would only clutter the labels.
        if lo >= 0.0:
            lo = 0.0
        if hi <= lo:
            # Constant field (e.g. time 0): any non-empty range will do.
            hi = lo + 1.0
        lut.ApplyPreset("Viridis (matplotlib)", True)
    lut.RescaleTransferFunction(lo, hi)

    # "magnitude" spelt out: the scalar bar font has no glyph for "|".
    label = "%s magnitude" % args.field if is_vector else args.field
    unit = field_unit(args.field)
    bar = GetScalarBar(lut, view)
    # Parentheses rather than brackets: with the fonts of the Debian
    # ParaView build "[" is rendered as "(" anyway.
    bar.Title = "%s (%s)" % (label, unit) if unit else label
    bar.ComponentTitle = ""
    bar.Orientation = "Horizontal"
    bar.WindowLocation = "Any Location"
    bar.Position = [0.25, 0.05]
    bar.ScalarBarLength = 0.5
    bar.TitleColor = [0.0, 0.0, 0.0]
    bar.LabelColor = [0.0, 0.0, 0.0]
    bar.TitleFontSize = 18
    bar.LabelFontSize = 16
    # ParaView's automatic ticks put long labels like "1.0e+6" so close
    # together that they run into each other; a few round values read better.
    bar.AutomaticLabelFormat = 0
    bar.UseCustomLabels = 1
    bar.CustomLabels = nice_ticks(lo, hi)
    bar.LabelFormat = "%.3g"
    bar.AddRangeLabels = 1
    bar.RangeLabelFormat = "%.3g"
    bar.Visibility = 1
    display.SetScalarBarVisibility(view, True)

    # State the time and magnification in the picture: a warped picture
    # without its warp factor invites misreading the deformation.
    caption = []
    if time is not None:
        caption.append("t = %.3g s" % time)
    if warp:
        caption.append("displacement scaled by %s"
                       % ("%.0f" % warp if warp >= 10 else "%.3g" % warp))
    if caption:
        text = Text(Text=",   ".join(caption))
        text_display = Show(text, view)
        text_display.Color = [0.0, 0.0, 0.0]
        text_display.FontSize = 18
        text_display.WindowLocation = "Upper Left Corner"

    # paraview.simple resets the camera on a view's first Render(), which
    # would discard a camera set beforehand; so render once, then set it.
    Render(view)
    data_info = source.GetDataInformation()
    bounds = data_info.GetBounds()
    pixels_per_unit = set_camera(view, bounds, IMAGE_SIZE,
                                 vector_argument(args.view, "--view"),
                                 vector_argument(args.up, "--up"))

    # Outlining every cell shows the grain structure (one cell per grain in
    # the default case), but on fine meshes the lines merge into a dark
    # smear, so 'auto' draws them only where they stay apart.
    if args.edges == "auto":
        draw_edges = cells_large_enough(bounds, data_info.GetNumberOfCells(),
                                        pixels_per_unit)
    else:
        draw_edges = args.edges == "on"
    if draw_edges:
        display.Representation = "Surface With Edges"
        display.EdgeColor = [0.3, 0.3, 0.3]
    Render(view)
    SaveScreenshot(args.image, view, ImageResolution=IMAGE_SIZE,
                   TransparentBackground=0, CompressionLevel="9")
    print("wrote %s (field %s, t = %s, warp %.4g)"
          % (args.image, args.field, time, warp))


if __name__ == "__main__":
    main()
    # Leave without running interpreter/ParaView teardown: destroying the
    # GLX context under Xvfb can crash and turn a successful run into a
    # non-zero exit status.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)
