"""The time loop's one sweep (the update, then block by block the grain and
face forces), and the same with each chunk of cells updated inside the
sweep just before its grain forces, against the first versions' step (the
update pass, then all grains, then all faces: Time stepping/Step order =
three passes): the same history.csv and summary.json byte for byte, with
everything the update and the loads do between the blocks: mass damping
with prescribed
nodes (restored block by block), frictional platens on a curved Gmsh
cylinder, the blended mass, tractions, grains of many cells (tied nodes) on
two ranks, where the cells on the partition boundary move before the
exchange."""

import json
import os

from grainfrac_testing import check, parameter_file, run

ORDERS = ("one sweep", "update in the sweep", "three passes")
TIMING = ("wall_time", "ns_per_cell_step", "step_ns_per_cell_step",
          "loop_ns_per_cell_step", "setup_time")

CASES = [
    ("gmsh block: damping, fixed and moving nodes, three materials",
     "gmsh_block.prm", ["End time=2e-5"], 1),
    ("UCS cylinder: frictional platens, curved cells with deferred sides",
     "ucs_cylinder.prm", ["Time stepping/Maximum number of steps=400",
                          "Output/History interval=2e-8",
                          "Boundary conditions/roller/Friction coefficient=0.3",
                          "Boundary conditions/velocity/Friction coefficient=0.3"],
     1),
    ("spalling bar: blended mass, a pressure pulse",
     "spalling_bar.prm", ["Time stepping/Consistent mass fraction=0.5",
                          "Geometry/box/Cells per direction=160, 2, 2",
                          "Time stepping/Maximum number of steps=1500"], 1),
    ("Weibull bar of Voronoi grains, damped, on 2 ranks",
     "pulled_bar_weibull.prm", ["Grains/Grain model=voronoi",
                                "Grains/Number of grains=60",
                                "Time stepping/Mass damping coefficient=1e5",
                                "Time stepping/Maximum number of steps=600"], 2),
]


def read(folder, name):
    with open(os.path.join(folder, name)) as stream:
        return stream.read()


def non_timing_summary(folder):
    with open(os.path.join(folder, "summary.json")) as stream:
        summary = json.load(stream)
    return {key: value for key, value in summary.items() if key not in TIMING}


for label, name, settings, ranks in CASES:
    prm = parameter_file(name)
    outputs = {}
    for order in ORDERS:
        _, outputs[order] = run(prm, settings + ["Time stepping/Step order=" +
                                                 order], ranks=ranks)
    passes = outputs["three passes"]
    rows = read(passes, "history.csv").count("\n") - 1
    for order in ORDERS[:-1]:
        check(rows > 10 and read(outputs[order], "history.csv") ==
              read(passes, "history.csv"),
              "%s: history.csv with %s is the three passes' byte for byte "
              "(%d rows)" % (label, order, rows))
        check(non_timing_summary(outputs[order]) == non_timing_summary(passes),
              "%s: with %s every non-timing entry of summary.json is the "
              "same" % (label, order))
