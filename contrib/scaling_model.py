#!/usr/bin/env python3
"""Strong and weak scaling of GrainFrac's explicit step to 1,000 ranks, modelled
from figures measured on one machine (doc/scaling.md explains the model).

Usage: contrib/scaling_model.py BENCHMARK_NP1.json BENCHMARK_NP2.json

Each file is the output of `grainfrac-benchmark --no-references` (one JSON
line per case) on 1 and on 2 ranks. From them the model takes, per case, the
step's time per cell on one core, the bytes it moves per cell (its floor) and
the bytes of a ghost cell; the cluster's figures below are assumptions,
printed with the tables."""

import json
import sys

CORES_PER_NODE = 64          # ranks per node
NODE_BANDWIDTH = 200e9       # B/s of memory bandwidth, shared by a node's ranks
LATENCY = 2e-6               # s per message over the network
NETWORK_BANDWIDTH = 10e9     # B/s per node (InfiniBand HDR class)
NEIGHBOURS = 26              # messages per rank and step, at most
GHOST_CELL_BYTES = 24 * 8    # the displacement of a cell, sent each step


def load(path):
    cases = {}
    with open(path) as stream:
        for text in stream:
            if text.strip().startswith("{"):
                line = json.loads(text)
                cases[line["case"]] = line
    return cases


def step_time(case, cells_per_rank, ranks):
    """(seconds per step, seconds of communication) on `ranks` ranks."""
    on_node = min(ranks, CORES_PER_NODE)
    # A rank streams its bytes at its share of the node's bandwidth, or runs
    # at the speed measured on one core, whichever is slower.
    share = min(case["triad_bandwidth_GBps"] * 1e9, NODE_BANDWIDTH / on_node)
    per_cell = max(case["ns_per_cell_step"] * 1e-9,
                   case["bytes_per_cell_step"] / share)
    compute = cells_per_rank * per_cell
    if ranks == 1:
        return compute, 0.0
    side = cells_per_rank ** (1 / 3)
    # Within a node the ghost layers are copied through memory; between nodes
    # they cross the network: the surface of the node's block of k^3 compact
    # partitions.
    communication = min(NEIGHBOURS, ranks - 1) * LATENCY
    if ranks > CORES_PER_NODE:
        k = CORES_PER_NODE ** (1 / 3)
        node_surface_cells = 6 * (k * side) ** 2
        communication += node_surface_cells * GHOST_CELL_BYTES / NETWORK_BANDWIDTH
    communication += 6 * side ** 2 * GHOST_CELL_BYTES / share
    # The grain forces and the inner faces of the first of the three passes
    # run while the exchange is in flight.
    parts = (case["bulk_ns_per_cell_step"], case["interface_ns_per_cell_step"],
             case["update_ns_per_cell_step"])
    overlap = compute * (parts[0] + parts[1] / 3) / sum(parts)
    return compute + max(0.0, communication - overlap), communication


def main():
    one, two = load(sys.argv[1]), load(sys.argv[2])
    print("Assumed: %d ranks per node sharing %.0f GB/s; network %.0f us per "
          "message, %.0f GB/s per node; at most %d neighbours per rank."
          % (CORES_PER_NODE, NODE_BANDWIDTH * 1e-9, LATENCY * 1e6,
             NETWORK_BANDWIDTH * 1e-9, NEIGHBOURS))
    for name in ("elastic", "fracture"):
        case, measured = one[name], two[name]
        print("\n### %s\n\nMeasured: %.0f ns per cell-step on 1 rank, %.0f on 2 "
              "(%.2f times faster); %.0f bytes sent per rank and step on 2 ranks "
              "of %d cells; %.0f bytes moved per cell-step.\n"
              % (name, case["ns_per_cell_step"], measured["ns_per_cell_step"],
                 case["ns_per_cell_step"] / measured["ns_per_cell_step"],
                 measured["bytes_sent_per_rank_step"], measured["cells"],
                 case["bytes_per_cell_step"]))
        total = 1e7
        one_rank, _ = step_time(case, total, 1)
        one_node, _ = step_time(case, total / CORES_PER_NODE, CORES_PER_NODE)
        print("Strong scaling, 10^7 grains:\n")
        print("| ranks | grains per rank | step (ms) | exchange (us) | "
              "speed-up over 1 rank | efficiency from one node |")
        print("|---|---|---|---|---|---|")
        for ranks in (1, 8, 64, 128, 256, 512, 1000):
            time, exchange = step_time(case, total / ranks, ranks)
            efficiency = ("%.2f" % (one_node * CORES_PER_NODE / (ranks * time))
                          if ranks >= CORES_PER_NODE else "-")
            print("| %d | %.0f | %.2f | %.0f | %.0f | %s |" % (
                ranks, total / ranks, time * 1e3, exchange * 1e6,
                one_rank / time, efficiency))
        per_rank = 1e5
        base, _ = step_time(case, per_rank, CORES_PER_NODE)
        print("\nWeak scaling, 10^5 grains per rank:\n")
        print("| ranks | grains | step (ms) | efficiency from one node |")
        print("|---|---|---|---|")
        for ranks in (1, 8, 64, 512, 1000):
            time, _ = step_time(case, per_rank, ranks)
            print("| %d | %.0e | %.2f | %s |" % (
                ranks, per_rank * ranks, time * 1e3,
                "%.2f" % (base / time) if ranks >= CORES_PER_NODE else "-"))


if __name__ == "__main__":
    main()
