"""No input crashes grainfrac: 100 mutated parameter files (values made
negative, zero, 1e300, NaN, inf, empty, garbage or a list of the wrong
length; lines removed, the file truncated, a stray `end', a duplicated
`subsection') each either run or end with exit code 1 and one line on
stderr that names the cause, never with a signal, a trace or a hang.

The mutations come from contrib/mutate_parameters.py (fixed seed, so the
sample is the same every run) applied to five small base files written
here: each has a few dozen grains, a short End time and a step limit, so
that a run takes a fraction of a second and 100 of them well under two
minutes with two jobs. The step limit and the End time come first in each
file, so that a truncated file keeps them."""

import os
import re
import subprocess
import sys
import tempfile

from grainfrac_testing import GRAINFRAC, PARAMETER_FILES, check, fail

HERE = os.path.dirname(os.path.abspath(__file__))
MUTATOR = os.path.join(HERE, "..", "contrib", "mutate_parameters.py")
SEED = 20240610
COUNT = 100
JOBS = 2
TIMEOUT = 60

# Every base file starts with the step limit and the End time.
HEADER = """set End time = %(end_time)s
subsection Time stepping
  set Maximum number of steps  = 20
  set Time step scale factor   = 0.5
  set Fixed time step          = 0
  set Mass damping coefficient = %(damping)s
  set Power iterations         = 20
  set Stability check interval = 5
end
set Output directory = output
subsection Output
  set Solution interval = 1e-6
  set History interval  = 2e-7
  set Write solution    = true
  set Write cracks      = true
  set Progress interval = 2
end
"""

BASES = {
    "elastic_box.prm": HEADER % {"end_time": "2e-6", "damping": "0"} + """
subsection Initial conditions
  set Velocity = 0.1 * x; 0; if(z > 0.005, 0.01, 0)
end
subsection Geometry
  set Model              = box
  set Global refinements = 0
  subsection box
    set Origin              = 0, 0, 0
    set Lengths             = 0.04, 0.01, 0.01
    set Cells per direction = 8, 2, 2
  end
end
subsection Grains
  set Young's modulus = 60e9
  set Poisson's ratio = 0.25
  set Density         = 2700
end
subsection Interfaces
  set Law                     = linear elastic
  set Integration             = gauss
  set Normal stiffness factor = 20
  set Shear stiffness factor  = 20
end
subsection Boundary conditions
  set Active loads = velocity, roller
  subsection velocity
    set Boundary ids = 0
    set Components   = x
    set Velocity     = 1; 0; 0
    subsection Pulse
      set Shape      = half-sine
      set Start time = 0
      set Duration   = 1e-6
    end
  end
  subsection roller
    set Boundary ids = 2, 3, 4, 5
  end
end
subsection Postprocess
  set List of postprocessors = energy, boundary forces, gauges
  subsection gauges
    set Points = near: 0.01, 0.005, 0.005; far: 0.03, 0.005, 0.005
  end
end
""",
    "cohesive_box.prm": HEADER % {"end_time": "2e-6", "damping": "0"} + """
subsection Geometry
  set Model = box
  subsection box
    set Lengths             = 0.04, 0.01, 0.01
    set Cells per direction = 8, 2, 2
    set Vertex perturbation = 0.1
    set Perturbation seed   = 3
  end
end
subsection Grains
  set Young's modulus = 60e9
  set Poisson's ratio = 0.25
  set Density         = 2700
end
subsection Interfaces
  set Law             = cohesive mixed mode
  set Integration     = nodal
  set Penalty factor  = 1
  subsection cohesive mixed mode
    set Tensile strength        = 1e6
    set Cohesion                = 3e6
    set Friction angle          = 35
    set Residual friction angle = 30
    set Mode I fracture energy  = 5
    set Mode II fracture energy = 25
    set Propagation criterion   = power law
    set Propagation exponent    = 2
    subsection Weibull
      set Scaled strengths  = tensile strength
      set Fracture energies = scale with strength
    end
  end
  set Initial cracks = 0.019, 0, 0, 0.021, 0.01, 0.01
  subsection Weibull
    set Homogeneity index = 3
    set Seed              = 7
    set Convention        = mean
    set Draw per          = point
  end
end
subsection Boundary conditions
  set Active loads = traction
  subsection traction
    set Boundary ids = 0
    set Type         = pressure
    set Traction     = 50e6; 0; 0
    subsection Pulse
      set Shape     = triangular
      set Rise time = 2e-7
      set Duration  = 1e-6
    end
  end
end
subsection Postprocess
  set List of postprocessors = energy, boundary forces, crack statistics, spalling test
  subsection spalling test
    set Free end boundary id            = 1
    set Axis                            = x
    set Wave speed                      = 4600
    set Spall plane broken fraction     = 0.5
    set Number of reported spall planes = 2
  end
end
""",
    "cohesive_gmsh.prm": HEADER % {"end_time": "2e-6", "damping": "2e5"} + """
subsection Geometry
  set Model = gmsh
  subsection gmsh
    set Mesh file = %(mesh)s
    set Scale     = 1
  end
end
subsection Grains
  set Young's modulus = 60e9, 50e9, 90e9
  set Poisson's ratio = 0.25, 0.2, 0.3
  set Density         = 2700, 2650, 2900
end
subsection Interfaces
  set Law = cohesive mixed mode
  subsection cohesive mixed mode
    set Tensile strength       = 10e6, 8e6, 6e6
    set Cohesion               = 30e6, 25e6, 20e6
    set Mode I fracture energy = 50, 40, 30
    set Propagation criterion  = benzeggagh-kenane
    set Propagation exponent   = 1.5
  end
  set Interface types = 1-1: 0, 1-2: 2, 2-2: 1
end
subsection Boundary conditions
  set Active loads = fixed, velocity
  subsection fixed
    set Boundary ids = 10
  end
  subsection velocity
    set Boundary ids = 11
    set Components   = x, y, z
    set Velocity     = -0.5; 0; 0.01 * t
    subsection Pulse
      set Shape     = trapezoid
      set Rise time = 5e-7
      set Hold time = 5e-7
      set Duration  = 2e-6
    end
  end
end
subsection Postprocess
  set List of postprocessors = energy, boundary forces, crack statistics, compression test
  subsection compression test
    set Load = velocity
    set Axis = x
  end
end
""",
    "notched_plate.prm": HEADER % {"end_time": "2e-6", "damping": "0"} + """
subsection Geometry
  set Model = notched plate
  subsection notched plate
    set Width                   = 0.03
    set Height                  = 0.025
    set Thickness               = 0.005
    set Notch depth             = 0.01
    set Notch width             = 0.002
    set Cells along width       = 6
    set Cells along height      = 5
    set Cells through thickness = 1
  end
end
subsection Interfaces
  set Law = cohesive mixed mode
  subsection cohesive mixed mode
    set Tensile strength = 5e6
    subsection Weibull
      set Fracture energies = fixed
    end
  end
end
subsection Boundary conditions
  set Active loads = traction
  subsection traction
    set Boundary ids = 2, 3
    set Type         = vector
    set Traction     = 0; -20e6 * (y < 0.01) + 20e6 * (y > 0.01); 0
    subsection Pulse
      set Shape     = ramp
      set Rise time = 1e-6
    end
  end
end
subsection Postprocess
  set List of postprocessors = energy, crack statistics, crack tip stress
  subsection crack tip stress
    set Crack plane        = 0.0125
    set Crack tip          = 0.01
    set Segment length     = 0.005
    set Number of segments = 3
  end
end
""",
    "brazilian_disc.prm": HEADER % {"end_time": "2e-6", "damping": "1e5"} + """
subsection Geometry
  set Model = brazilian disc
  subsection brazilian disc
    set Diameter                = 0.05
    set Thickness               = 0.01
    set Loading arc angle       = 60
    set Disc refinements        = 0
    set Cells through thickness = 1
  end
end
subsection Grains
  set Young's modulus = 60e9
  set Poisson's ratio = 0.25
  set Density         = 2700
end
subsection Interfaces
  set Law = cohesive mixed mode
  subsection cohesive mixed mode
    set Tensile strength = 10e6
    set Cohesion         = 30e6
  end
end
subsection Boundary conditions
  set Active loads = fixed, velocity
  subsection fixed
    set Boundary ids = 2
  end
  subsection velocity
    set Boundary ids = 1
    set Components   = x, y, z
    set Velocity     = 0; -0.1; 0
    subsection Pulse
      set Shape     = ramp
      set Rise time = 1e-6
    end
  end
end
subsection Postprocess
  set List of postprocessors = energy, boundary forces, brazilian test
  subsection brazilian test
    set Load        = velocity
    set Loaded axis = y
    set Split drop  = 0.3
  end
end
""",
}


def write_base_files(folder):
    """Writes the base files into folder; returns their paths."""
    mesh = os.path.abspath(os.path.join(
        PARAMETER_FILES or os.path.join(HERE, "..", "parameter_files"),
        "gmsh_block.msh"))
    paths = []
    for name, text in sorted(BASES.items()):
        path = os.path.join(folder, name)
        with open(path, "w") as stream:
            stream.write(text.replace("%(mesh)s", mesh))
        paths.append(path)
    return paths


def main():
    folder = tempfile.mkdtemp(prefix="grainfrac_input_fuzz_", dir=os.getcwd())
    bases = write_base_files(folder)

    # The base files themselves must run, or every mutation would fail for
    # the same reason and test nothing.
    for base in bases:
        result = subprocess.run(
            [GRAINFRAC, "--set",
             "Output directory=" + os.path.join(folder, "base_output"), base],
            capture_output=True, text=True, cwd=folder, timeout=TIMEOUT)
        if result.returncode != 0:
            print(result.stderr)
        check(result.returncode == 0,
              "base file %s runs (exit code %d)" % (os.path.basename(base),
                                                     result.returncode))

    jobs = int(os.environ.get("GRAINFRAC_FUZZ_JOBS", JOBS))
    command = [sys.executable, MUTATOR, "--run", GRAINFRAC, "--seed", str(SEED),
               "--count", str(COUNT), "--jobs", str(jobs), "--timeout",
               str(TIMEOUT), "--output-dir", os.path.join(folder, "mutated")]
    result = subprocess.run(command + bases, capture_output=True, text=True,
                            cwd=folder, timeout=500)
    print(result.stdout, end="")
    if result.stderr:
        print(result.stderr, end="")
    counts = re.search(r"^OK (\d+), CLEAN (\d+), BAD (\d+)$", result.stdout,
                       re.MULTILINE)
    if counts is None:
        fail("the mutator printed no summary (exit code %d)"
             % result.returncode)
    ok, clean, bad = (int(n) for n in counts.groups())
    print("%d mutated files: %d OK (exit 0), %d CLEAN (one-line error)"
          % (ok + clean + bad, ok, clean))
    check(ok + clean + bad == COUNT, "all %d mutated files ran" % COUNT)
    check(bad == 0 and result.returncode == 0,
          "every mutated file runs or ends with exit code 1 and one line "
          "naming the cause (%d did not: listed above, files kept in %s)"
          % (bad, os.path.join(folder, "mutated")))


if __name__ == "__main__":
    main()
