"""A user plugin loaded from a shared library named in the parameter file
(contrib/plugin_example/momentum.cc) adds its columns to history.csv. The
plugin is built as a user builds one: GrainFrac is installed from this build
into a fresh prefix (cmake --install), and the plugin's own CMakeLists.txt
finds it there with find_package(GrainFrac), out of the source tree. Its
figure is a conservation law: without loads, the central difference scheme
keeps the linear momentum sum m v exactly, so it must stay at its initial
value sum m v_0 (the initial velocity is uniform here) to round-off."""

import glob
import os
import shutil
import subprocess
import tempfile

from grainfrac_testing import check, fail, history, run


def build_plugin():
    """Installs GrainFrac and builds the example plugin against it."""
    cmake = os.environ.get("GRAINFRAC_CMAKE", "cmake")
    work = tempfile.mkdtemp(prefix="grainfrac_plugin_", dir=os.getcwd())
    prefix = os.path.join(work, "prefix")
    steps = [
        [cmake, "--install", os.environ["GRAINFRAC_BUILD_DIR"], "--prefix",
         prefix],
        [cmake, "-S", os.environ["GRAINFRAC_PLUGIN_SOURCE"], "-B",
         os.path.join(work, "build"), "-DCMAKE_BUILD_TYPE=Release",
         "-DGRAINFRAC_DIR=" + prefix] +
        (["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"] if shutil.which("ccache")
         else []),
        [cmake, "--build", os.path.join(work, "build")],
    ]
    for step in steps:
        result = subprocess.run(step, capture_output=True, text=True)
        if result.returncode != 0:
            print(result.stdout[-3000:])
            print(result.stderr[-3000:])
            fail("plugin build step failed: " + " ".join(step))
    config = glob.glob(os.path.join(prefix, "lib*", "**", "GrainFracConfig.cmake"),
                       recursive=True)
    check(len(config) == 1 and
          os.path.isfile(os.path.join(prefix, "include", "grainfrac", "core",
                                      "simulator.h")),
          "cmake --install puts the CMake package and the headers in the prefix")
    plugins = glob.glob(os.path.join(work, "build", "libgrainfrac-momentum.so"))
    check(len(plugins) == 1, "the plugin builds against the installed GrainFrac "
          "with find_package(GrainFrac) and GRAINFRAC_SETUP_PLUGIN")
    return plugins[0]


plugin = os.environ.get("GRAINFRAC_PLUGIN") or build_plugin()
density, lengths = 2700.0, (0.05, 0.01, 0.01)
v0 = (0.3, -0.2, 0.1)
_, output = run(settings=[
    "Additional shared libraries=" + plugin,
    "Postprocess/List of postprocessors=energy, momentum",
    "Geometry/box/Lengths=%g, %g, %g" % lengths,
    "Geometry/box/Cells per direction=10, 2, 2",
    "Grains/Density=%g" % density,
    # A uniform drift plus a vibration with zero mean momentum.
    "Initial conditions/Velocity=%g + 0.5*cos(pi*x/0.05); %g; %g" % v0,
    "Boundary conditions/Active loads=",
    "Output/Write solution=false",
    "Time stepping/Maximum number of steps=300",
    "End time=1",
])
h = history(output)
mass = density * lengths[0] * lengths[1] * lengths[2]
for c, axis in enumerate("xyz"):
    expected = mass * v0[c]
    values = h["momentum_" + axis]
    worst = max(abs(p - expected) for p in values) / abs(expected)
    check(worst < 1e-10, "momentum along %s stays at m v0 = %.6e kg m/s "
          "(largest relative deviation %.1e)" % (axis, expected, worst))
