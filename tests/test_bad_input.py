"""Bad input ends with a clear one-line message that names the parameter or
the cause, a non-zero exit code, no exception trace, and no output."""

import os
import tempfile

from grainfrac_testing import check, run
from grainfrac_testing import parameter_file as shipped_file

folder = tempfile.mkdtemp(prefix="grainfrac_bad_input_", dir=os.getcwd())
typo = os.path.join(folder, "typo.prm")
with open(typo, "w") as stream:
    stream.write("subsection Grains\n  set Youngs modulus = 60e9\nend\n")
# A file of an earlier version, with the Weibull field inside the law.
moved = os.path.join(folder, "moved.prm")
with open(moved, "w") as stream:
    stream.write("subsection Interfaces\n  set Law = cohesive mixed mode\n"
                 "  subsection cohesive mixed mode\n    subsection Weibull\n"
                 "      set Homogeneity index = 3\n    end\n  end\nend\n")

cases = [
    ("mistyped entry", typo, [], ["Youngs modulus"]),
    ("entry of an earlier version", moved, [], ["Homogeneity index", "Interfaces/Weibull"]),
    ("negative modulus", None, ["Grains/Young's modulus=-5e9"], ["Young's modulus", "positive"]),
    ("modulus in GPa", None, ["Grains/Young's modulus=60"], ["Young's modulus", "in Pa"]),
    ("overflowing density", None, ["Grains/Density=1e300"], ["Density", "kg/m^3"]),
    ("initial crack in an unbreakable law", None, ["Interfaces/Initial cracks=0, 0, 0, 1, 1, 1"],
     ["Initial cracks", "breaks"]),
    ("initial cracks with extrinsic insertion", None,
     ["Interfaces/Insertion=extrinsic", "Interfaces/Law=cohesive mixed mode",
      "Interfaces/Initial cracks=0, 0, 0, 1, 1, 1"],
     ["Initial cracks", "Insertion = extrinsic"]),
    ("checkpoints of extrinsic insertion", None,
     ["Interfaces/Insertion=extrinsic", "Interfaces/Law=cohesive mixed mode",
      "Checkpointing/Steps between checkpoints=100"],
     ["Checkpointing", "Insertion = extrinsic"]),
    ("an output's name in the list", None,
     ["Postprocess/List of postprocessors=solution output: energy"],
     ["List of postprocessors", "solution output", "another name"]),
    ("missing mesh file", None, ["Geometry/Model=gmsh", "Geometry/gmsh/Mesh file=no_such_mesh.msh"],
     ["Mesh file", "no_such_mesh.msh"]),
    ("unknown --set entry", None, ["Grains/Colour=red"], ["Grains/Colour"]),
    ("out-of-range value", None, ["Time stepping/Time step scale factor=2"],
     ["Time step scale factor"]),
    ("malformed expression", None, ["Initial conditions/Velocity=sin(x; 0; 0"],
     ["Initial conditions/Velocity"]),
    ("missing parameter file", os.path.join(folder, "absent.prm"), [], ["absent.prm", "does not exist"]),
    ("Voronoi grains without a number or size", None, ["Grains/Grain model=voronoi"],
     ["Grain model = voronoi", "Number of grains", "Mean grain size"]),
    ("more Voronoi grains than cells", None,
     ["Grains/Grain model=voronoi", "Grains/Number of grains=100000"],
     ["100000 Voronoi grains", "Global refinements"]),
    ("phase fractions not adding up to 1", None,
     ["Grains/Phase volume fractions=0.5, 0.3"], ["Phase volume fractions", "not 1"]),
    ("more phases than materials", None,
     ["Grains/Phase volume fractions=0.5, 0.3, 0.2", "Grains/Young's modulus=60e9, 70e9"],
     ["Phase volume fractions", "3 phases", "one value per phase"]),
    ("initial crack through Voronoi grains", None,
     ["Grains/Grain model=voronoi", "Grains/Number of grains=10",
      "Interfaces/Law=cohesive mixed mode",
      "Interfaces/Initial cracks=0.05, 0, 0, 0.06, 0.02, 0.02"],
     ["Initial cracks", "inside grains", "grain boundaries"]),
    ("pre-stress without loads", None, ["Pre-stress/Enabled=true"],
     ["Pre-stress/Active loads", "empty"]),
    ("static load in the explicit run", None,
     ["Boundary conditions/Active loads=displacement",
      "Boundary conditions/displacement/Boundary ids=0"],
     ["displacement", "static load", "Pre-stress/Active loads"]),
    ("load both held and dynamic", None,
     ["Pre-stress/Enabled=true", "Pre-stress/Active loads=fixed",
      "Boundary conditions/Active loads=fixed",
      "Boundary conditions/fixed/Boundary ids=0"],
     ["both list", "`fixed'"]),
    ("pre-stress that breaks interfaces", None,
     ["Geometry/Model=box", "Interfaces/Law=cohesive mixed mode",
      "Pre-stress/Enabled=true", "Pre-stress/Active loads=fixed, pull: displacement",
      "Boundary conditions/fixed/Boundary ids=0",
      "Boundary conditions/pull/Boundary ids=1",
      "Boundary conditions/pull/Displacement=1e-4; 0; 0"],
     ["Pre-stress", "damages", "largest damage", "Lower the pre-load"]),
    ("static solve beyond its iteration limit", None,
     ["Geometry/Model=box", "Pre-stress/Enabled=true",
      "Pre-stress/Maximum iterations=1", "Pre-stress/Active loads=fixed, pull: displacement",
      "Boundary conditions/fixed/Boundary ids=0",
      "Boundary conditions/pull/Boundary ids=1",
      "Boundary conditions/pull/Displacement=1e-7; 0; 0"],
     ["Pre-stress", "Solver tolerance", "Maximum iterations"]),
    ("non-finite held load", None,
     ["Geometry/Model=box", "Pre-stress/Enabled=true",
      "Pre-stress/Active loads=fixed, pull: displacement",
      "Boundary conditions/fixed/Boundary ids=0",
      "Boundary conditions/pull/Boundary ids=1",
      "Boundary conditions/pull/Displacement=sqrt(-1); 0; 0"],
     ["Pre-stress", "not finite", "Displacement"]),
    ("pre-stress with initial cracks", None,
     ["Interfaces/Law=cohesive mixed mode", "Interfaces/Initial cracks=0, 0, 0, 1, 1, 1",
      "Pre-stress/Enabled=true", "Pre-stress/Active loads=fixed",
      "Boundary conditions/fixed/Boundary ids=0"],
     ["Pre-stress", "Initial cracks"]),
    ("unknown held load", None,
     ["Pre-stress/Enabled=true", "Pre-stress/Active loads=fixd"],
     ["Pre-stress/Active loads", "fixd"]),
    ("unknown boundary id", None, ["Boundary conditions/Active loads=fixed",
                                   "Boundary conditions/fixed/Boundary ids=42"],
     ["Boundary ids", "42"]),
    ("split span of stretches shorter than the interfaces",
     shipped_file("brazilian_disc.prm"),
     ["Geometry/brazilian disc/Disc refinements=2",
      "Postprocess/brazilian test/Split crack span=0.6"],
     ["Split crack span", "shorter than the interfaces", "refine the disc"]),
    ("blended mass with grains of many cells",
     shipped_file("granite_gbm.prm"),
     ["Grains/Intragranular cracks=false",
      "Interfaces/Intragranular interface types=",
      "Time stepping/Consistent mass fraction=0.5"],
     ["Consistent mass fraction", "share no nodes"]),
    ("platen friction on two prescribed components",
     shipped_file("uniaxial_compression.prm"),
     ["Boundary conditions/velocity/Components=x, y",
      "Boundary conditions/velocity/Friction coefficient=0.2"],
     ["velocity/Friction coefficient", "exactly one of Components"]),
    ("negative platen friction", shipped_file("uniaxial_compression.prm"),
     ["Boundary conditions/roller/Friction coefficient=-0.1"],
     ["Friction coefficient", "-0.1"]),
    ("platen friction on a curved surface", shipped_file("brazilian_disc.prm"),
     ["Boundary conditions/velocity/Components=y",
      "Boundary conditions/velocity/Friction coefficient=0.2"],
     ["velocity/Friction coefficient", "not normal to the prescribed"]),
    ("platen friction with the blended mass",
     shipped_file("uniaxial_compression.prm"),
     ["Boundary conditions/roller/Friction coefficient=0.2",
      "Time stepping/Consistent mass fraction=0.5"],
     ["Consistent mass fraction", "friction"]),
    ("platen friction in the static problem",
     shipped_file("triaxial_compression.prm"),
     ["Boundary conditions/roller/Friction coefficient=0.2"],
     ["Friction coefficient", "static problem"]),
]
for label, parameter_file, settings, expected in cases:
    result, output = run(parameter_file, settings + ["End time=1e-6"], expect_success=False)
    message = result.stderr.strip()
    check(result.returncode == 1, "%s: exit code %d" % (label, result.returncode))
    check(all(text in message for text in expected),
          "%s: message names %s: %s" % (label, expected, message))
    check(message.count("\n") == 0 and "Stacktrace" not in message and
          "An error occurred" not in message, "%s: one clean line" % label)
    check(not os.path.exists(output), "%s: no output written" % label)

# A face the load cannot act on may lie in one rank's part only: on two
# ranks the run still ends with the message, not waiting for the other.
result, output = run(shipped_file("brazilian_disc.prm"), [
    "Boundary conditions/velocity/Components=y",
    "Boundary conditions/velocity/Friction coefficient=0.2",
    "End time=1e-6"], ranks=2, expect_success=False)
check(result.returncode != 0 and
      "not normal to the prescribed" in result.stderr and
      not os.path.exists(output),
      "platen friction on a curved surface, 2 ranks: exit code %d, message "
      "given, no output" % result.returncode)
