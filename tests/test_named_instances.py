"""Two plugins of one kind, each a named instance with its own subsection:
two loads (`Active loads = left: velocity, right: velocity') and two
postprocessors (`List of postprocessors = ..., west: gauges, east: gauges').
A bar pulled at both ends at equal and opposite speeds is symmetric about
its middle, so the two reactions are equal and opposite at every row, and so
are the x-velocities at two gauge points mirrored about the middle, each
gauge in its own instance, whose columns carry its name. A named instance is
the plugin itself: naming the left load `velocity' and the west gauges
`gauges' (the registered names, read from their own subsections) changes no
figure of history.csv. A mistyped plugin or a name used twice is refused by
name."""

import os
import tempfile

from grainfrac_testing import check, history, run

LENGTH, SPEED = 0.04, 1.0
folder = tempfile.mkdtemp(prefix="grainfrac_named_", dir=os.getcwd())
common = """
set End time = 1.5e-5
subsection Geometry
  set Model = box
  subsection box
    set Lengths             = %(length)g, 0.005, 0.005
    set Cells per direction = %(cells)d, 2, 2
  end
end
subsection Output
  set Write solution   = false
  set History interval = 1e-6
end
subsection Postprocess
  set List of postprocessors = boundary forces, west: gauges, east: gauges
  subsection west
    set Points = a: %(west)g, 0.0025, 0.0025
  end
  subsection east
    set Points = a: %(east)g, 0.0025, 0.0025
  end
end
"""


def write(name, text):
    path = os.path.join(folder, name)
    with open(path, "w") as stream:
        stream.write(text)
    return path


both_ends = write("both_ends.prm", common % {
    "length": LENGTH, "cells": 16, "west": 0.3 * LENGTH, "east": 0.7 * LENGTH} + """
subsection Boundary conditions
  set Active loads = left: velocity, right: velocity
  subsection left
    set Boundary ids = 0
    set Components   = x
    set Velocity     = -%(v)g; 0; 0
    subsection Pulse
      set Shape     = ramp
      set Rise time = 2e-6
    end
  end
  subsection right
    set Boundary ids = 1
    set Components   = x
    set Velocity     = %(v)g; 0; 0
    subsection Pulse
      set Shape     = ramp
      set Rise time = 2e-6
    end
  end
end
""" % {"v": SPEED})


_, output = run(both_ends)
h = history(output)
left, right = h["force_left_x"], h["force_right_x"]
scale = max(abs(f) for f in right)
check(scale > 0 and "force_velocity_x" not in h,
      "two velocity loads act, with columns named after their instances "
      "(largest reaction %.4g N)" % scale)
asymmetry = max(abs(a + b) for a, b in zip(left, right)) / scale
check(asymmetry < 1e-9,
      "the reactions of the two ends are equal and opposite at every row "
      "(largest |F_left + F_right| %.1e of the reaction; limit 1e-9)" % asymmetry)
west, east = h["west:gauge_a_vx"], h["east:gauge_a_vx"]
speed_scale = max(abs(v) for v in east)
check(speed_scale > 0.1 * SPEED and "gauge_a_vx" not in h,
      "two gauge instances write columns prefixed with their names (largest "
      "velocity %.3g m/s)" % speed_scale)
mirror = max(abs(a + b) for a, b in zip(west, east)) / speed_scale
check(mirror < 1e-9,
      "the x-velocities at the mirrored gauges are equal and opposite at every "
      "row (largest |v_west + v_east| %.1e of the velocity; limit 1e-9)" % mirror)
plain = write("plain.prm", open(both_ends).read()
              .replace("left: velocity, right", "velocity, right")
              .replace("subsection left", "subsection velocity")
              .replace("west: gauges", "gauges")
              .replace("subsection west", "subsection gauges"))
_, plain_output = run(plain)
p = history(plain_output)
check(p["force_velocity_x"] == left and p["force_right_x"] == right,
      "the left load under its registered name gives the same reactions, "
      "bit for bit")
check(p["gauge_a_vx"] == west and p["east:gauge_a_vx"] == east,
      "the west gauges under their registered name give the same velocities, "
      "bit for bit")

for label, entry, value, expected in (
        ("a mistyped load", "Boundary conditions/Active loads", "left: velocty",
         "`velocty' is not a boundary load"),
        ("a load name used twice", "Boundary conditions/Active loads",
         "left: velocity, left: fixed", "named twice"),
        ("a mistyped postprocessor", "Postprocess/List of postprocessors",
         "energy, west: gauge", "`gauge' is not a postprocessor"),
        ("a postprocessor name used twice", "Postprocess/List of postprocessors",
         "west: gauges, west: energy", "named twice")):
    result, _ = run(both_ends, [entry + "=" + value], expect_success=False)
    check(result.returncode == 1 and expected in result.stderr and
          entry in result.stderr and result.stderr.count("\n") == 1,
          "%s is refused by name: %s" % (label, result.stderr.strip()))
