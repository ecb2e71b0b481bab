#!/usr/bin/env python3
"""Measures the static solve of Pre-stress (Trilinos CG + ML AMG): a cube of
one-cell grains on rollers under a confining pressure, at about 10^5 and
10^6 unknowns, on 1 and 2 ranks, and the same cube as Voronoi grains of
many cells (ties) at 10^5. Prints per case the unknowns, CG iterations, the
wall times of assembly, AMG set-up and CG, the matrix's nonzeros and
memory, and the cost of the whole static solve in explicit steps of the
same run (the ratio to a reference measured alongside: the run's own step
time, from step_ns_per_cell_step), with the absolute ns per unknown and CG
iteration next to it.

    python3 contrib/static_solve_benchmark.py [--grainfrac build/grainfrac]
        [--sizes 16,35] [--ranks 1,2]

Timings compare only within one run of this script (doc/benchmark.md)."""

import argparse
import json
import os
import subprocess
import tempfile


def case(cells, voronoi):
    settings = [
        "Geometry/Model=box",
        "Geometry/box/Lengths=0.02, 0.02, 0.02",
        "Geometry/box/Cells per direction=%d, %d, %d" % (cells, cells, cells),
        "Interfaces/Law=cohesive mixed mode",
        "Pre-stress/Enabled=true",
        "Pre-stress/Active loads=roller, confinement: traction",
        "Boundary conditions/Active loads=",
        "Boundary conditions/roller/Boundary ids=0, 2, 4",
        "Boundary conditions/confinement/Boundary ids=1, 3, 5",
        "Boundary conditions/confinement/Type=pressure",
        "Boundary conditions/confinement/Traction=10e6; 0; 0",
        "Output/Write solution=false",
        "Postprocess/List of postprocessors=energy",
        "Time stepping/Maximum number of steps=20",
        "End time=1",
    ]
    if voronoi:
        settings += ["Grains/Grain model=voronoi",
                     "Grains/Mean grain size=%g" % (0.02 / cells * 3),
                     # Planar boundaries do not carry a hydrostatic
                     # pressure exactly (doc/pre_stress.md).
                     "Grains/Grain boundaries=cell faces"]
    return settings


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--grainfrac", default="build/grainfrac")
    parser.add_argument("--mpiexec", default="mpirun")
    parser.add_argument("--sizes", default="16,35",
                        help="cells per edge of the cube (16: 98,304 DoFs; "
                             "35: 1,029,000)")
    parser.add_argument("--ranks", default="1,2")
    arguments = parser.parse_args()
    sizes = [int(s) for s in arguments.sizes.split(",")]
    ranks = [int(r) for r in arguments.ranks.split(",")]
    cases = [(n, False, r) for n in sizes for r in ranks]
    cases += [(sizes[0], True, r) for r in ranks]
    print("| grains | cells | ranks | unknowns | CG iterations | assembly (s) "
          "| AMG set-up (s) | CG (s) | matrix nonzeros | matrix (MiB) "
          "| solve / explicit step | ns per unknown and iteration |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for cells, voronoi, np in cases:
        folder = tempfile.mkdtemp(prefix="static_solve_")
        output = os.path.join(folder, "output")
        command = [os.path.abspath(arguments.grainfrac)]
        if np > 1:
            command = [arguments.mpiexec, "--allow-run-as-root",
                       "--oversubscribe", "-np", str(np)] + command
        for setting in case(cells, voronoi) + ["Output directory=" + output]:
            command += ["--set", setting]
        subprocess.run(command, check=True, cwd=folder,
                       stdout=subprocess.DEVNULL)
        with open(os.path.join(output, "summary.json")) as stream:
            summary = json.load(stream)
        with open(os.path.join(output, "pre_stress.json")) as stream:
            s = json.load(stream)
        total = s["assembly_seconds"] + s["preconditioner_seconds"] + \
            s["solve_seconds"]
        step = summary["step_ns_per_cell_step"] * 1e-9 * summary["cells"]
        per_iteration = 1e9 * s["solve_seconds"] / max(s["iterations"], 1) \
            / s["unknowns"]
        print("| %s | %d | %d | %d | %d | %.2f | %.2f | %.2f | %d | %.0f "
              "| %.0f | %.1f |" % (
                  "Voronoi (%d)" % summary["grains"] if voronoi else "cells",
                  summary["cells"], np, s["unknowns"], s["iterations"],
                  s["assembly_seconds"], s["preconditioner_seconds"],
                  s["solve_seconds"], s["matrix_nonzeros"],
                  s["matrix_bytes"] / 2**20, total / step, per_iteration),
              flush=True)


if __name__ == "__main__":
    main()
