"""The operators the benchmark compares compute the same forces: GrainFrac's
step, the MatrixFree peer, the textbook FEValues/FEInterfaceValues loop and
the assembled sparse matrix agree to 1e-10 of the largest force at a random
displacement (elastic case), one step of the cell-centric fused prototype
gives the velocity and displacement of GrainFrac's step, GrainFrac's cohesive law and the textbook loop
with the same law point by point agree in the fracture case, and GrainFrac
and MatrixFree still agree on 2 ranks; --case fracture runs the elastic
step and the fracture case alone. A reduced bar of 8 x 20 x 20 grains
and two steps: the figures it prints are not timed here (speed is measured
by running the benchmark itself, doc/benchmark.md); the test checks the
forces, the interfaces and grains of the bar it builds, and that every
documented key is there."""

import json
import os
import subprocess

from grainfrac_testing import MPIEXEC, check, fail

BENCHMARK = os.path.join(os.path.dirname(os.environ["GRAINFRAC"]),
                         "grainfrac-benchmark")
KEYS = ("cells", "interfaces", "ranks", "ns_per_cell_step",
        "bytes_per_cell_step", "floor_ns_per_cell_step", "step_over_floor",
        "matrix_free_ns_per_cell_step", "bytes_sent_per_rank_step",
        "memory_per_grain_bytes", "triad_bandwidth_GBps")


def run(ranks, options):
    command = [BENCHMARK, "--cells-along-bar", "8", "--steps", "2"] + options
    if ranks > 1:
        command = [MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np",
                   str(ranks)] + command
    result = subprocess.run(command, capture_output=True, text=True, timeout=300)
    if result.returncode != 0:
        print(result.stdout, result.stderr)
        fail("grainfrac-benchmark exited with %d: %s"
             % (result.returncode, result.stderr.strip()))
    return {line["case"]: line for line in
            (json.loads(text) for text in result.stdout.splitlines()
             if text.startswith("{"))}


serial = run(1, [])
elastic, fracture = serial["elastic"], serial["fracture"]
check(all(key in elastic and key in fracture for key in KEYS),
      "both cases print every documented key")
fused_bytes = elastic.get("fused_bytes_per_cell_step") or float("inf")
check(elastic.get("fused_ns_per_cell_step") is not None
      and fused_bytes < elastic["bytes_per_cell_step"],
      "the fused prototype runs and streams %.0f bytes per cell-step against "
      "%.0f" % (fused_bytes, elastic["bytes_per_cell_step"]))
check(elastic["cells"] == 3200 and elastic["ranks"] == 1, "8 x 20 x 20 grains, 1 rank")
for name in ("reference", "sparse", "matrix_free"):
    difference = elastic["force_difference_" + name]
    check(difference < 1e-10,
          "elastic: GrainFrac's forces equal the %s operator's to %.1e (limit 1e-10)"
          % (name, difference))
def fused_difference(case):
    """The fused step's difference; infinite when it was not run."""
    value = case.get("fused_difference")
    return float("inf") if value is None else value


check(fused_difference(elastic) < 1e-12,
      "elastic: one step of the fused prototype gives GrainFrac's velocity and "
      "displacement to %.1e (limit 1e-12)" % fused_difference(elastic))
check(fracture["force_difference_reference"] < 1e-10,
      "fracture: the cohesive law's forces equal the textbook loop's to %.1e"
      % fracture["force_difference_reference"])
# The bar the benchmark builds through GrainAssembly and InterfaceSet: one
# interface per interior face of the 8 x 20 x 20 grains, and the Voronoi
# structure of about 27 cells a grain that its tied-grain case times.
nx, ny, nz = 8, 20, 20
interior_faces = (nx - 1) * ny * nz + nx * (ny - 1) * nz + nx * ny * (nz - 1)
check(elastic["interfaces"] == interior_faces == fracture["interfaces"],
      "one interface per interior face of the bar: %d (expected %d)"
      % (elastic["interfaces"], interior_faces))
grains = elastic.get("voronoi_grains") or 0
check(abs(grains - round(3200 / 27)) <= 0.05 * 3200 / 27 and
      0 < elastic.get("voronoi_interfaces", 0) < interior_faces,
      "the Voronoi bar has %d grains (%d asked) and %s interfaces, fewer than "
      "the one-cell grains' %d" % (grains, round(3200 / 27),
                                   elastic.get("voronoi_interfaces"),
                                   interior_faces))

parallel = run(2, [])["elastic"]
check(parallel["ranks"] == 2 and parallel["cells"] == 3200
      and parallel["reference_ns_per_cell_step"] is None,
      "on 2 ranks: all 3,200 grains, the serial references skipped")
check(parallel["force_difference_matrix_free"] < 1e-10
      and parallel["bytes_sent_per_rank_step"] > 0,
      "on 2 ranks GrainFrac's forces equal MatrixFree's to %.1e, with %d bytes "
      "of ghost values sent per rank and step"
      % (parallel["force_difference_matrix_free"],
         parallel["bytes_sent_per_rank_step"]))
check(fused_difference(parallel) < 1e-12,
      "on 2 ranks the fused prototype, reading its neighbours' ghost values, "
      "still gives GrainFrac's step to %.1e" % fused_difference(parallel))

# --case fracture: the elastic step and the fracture case alone, the same
# bar and the same check of the cohesive law against the textbook loop; a
# case it does not know is refused with the usage line.
quick = run(1, ["--case", "fracture"])
check(sorted(quick) == ["elastic", "fracture"]
      and quick["elastic"]["matrix_free_ns_per_cell_step"] is None
      and quick["elastic"]["reference_ns_per_cell_step"] is None
      and quick["elastic"].get("fused_ns_per_cell_step") is None,
      "--case fracture prints the elastic step alone (peers and prototypes "
      "null or absent) and the fracture case")
check(quick["fracture"]["interfaces"] == interior_faces
      and quick["fracture"]["force_difference_reference"] < 1e-10,
      "--case fracture: the cohesive law's forces equal the textbook loop's "
      "to %.1e" % quick["fracture"]["force_difference_reference"])
refused = subprocess.run([BENCHMARK, "--case", "fractures"],
                         capture_output=True, text=True, timeout=60)
check(refused.returncode == 2 and "--case all|elastic-step|fracture"
      in refused.stderr,
      "a mistyped --case is refused with the usage (exit %d)"
      % refused.returncode)
