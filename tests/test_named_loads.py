"""Two loads of one kind, each a named instance with its own subsection
(`Active loads = left: velocity, right: velocity'). A bar pulled at both
ends at equal and opposite speeds is symmetric about its middle, so the two
reactions are equal and opposite at every row; and a named instance is the
load itself: naming the left one `velocity' (the registered name, read from
its own subsection) changes no figure of history.csv. A mistyped load or a
name used twice is refused by name."""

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
  set List of postprocessors = boundary forces
end
"""


def write(name, text):
    path = os.path.join(folder, name)
    with open(path, "w") as stream:
        stream.write(text)
    return path


both_ends = write("both_ends.prm", common % {"length": LENGTH, "cells": 16} + """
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
plain = write("plain.prm", open(both_ends).read()
              .replace("left: velocity, right", "velocity, right")
              .replace("subsection left", "subsection velocity"))
_, plain_output = run(plain)
p = history(plain_output)
check(p["force_velocity_x"] == left and p["force_right_x"] == right,
      "the left load under its registered name gives the same reactions, "
      "bit for bit")

for label, loads, expected in (
        ("a mistyped load", "left: velocty", "`velocty' is not a boundary load"),
        ("a name used twice", "left: velocity, left: fixed", "named twice")):
    result, _ = run(both_ends, ["Boundary conditions/Active loads=" + loads],
                    expect_success=False)
    check(result.returncode == 1 and expected in result.stderr and
          "Active loads" in result.stderr and result.stderr.count("\n") == 1,
          "%s is refused by name: %s" % (label, result.stderr.strip()))
