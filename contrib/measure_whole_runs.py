#!/usr/bin/env python3
"""Whole run against its step, for every shipped parameter file.

    python3 contrib/measure_whole_runs.py build/grainfrac [--max-steps N]
        [--output-root DIR] [FILES...]

Runs each file (default: parameter_files/*.prm) as shipped, on one rank, and
prints from its summary.json the cost of the whole time loop
(ns_per_cell_step: forces, update, history rows, postprocessors, output,
progress) next to that of the step alone (step_ns_per_cell_step: update and
forces) and their ratio, as a Markdown table (doc/benchmark.md). Both are
measured in the same run, so their ratio does not depend on the machine.
--max-steps caps long runs (the ratio of a capped run describes its first
steps only, which the table says).
"""

import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("grainfrac")
    parser.add_argument("files", nargs="*")
    parser.add_argument("--max-steps", type=int, default=0)
    parser.add_argument("--output-root", default=None)
    arguments = parser.parse_args()
    here = os.path.dirname(os.path.abspath(__file__))
    files = arguments.files or sorted(
        glob.glob(os.path.join(here, "..", "parameter_files", "*.prm")))
    root = arguments.output_root or tempfile.mkdtemp(prefix="grainfrac_runs_")
    print("| file | grains | steps | whole loop (ns/cell-step) | step (ns/cell-step) | ratio |")
    print("|---|---|---|---|---|---|")
    for path in files:
        name = os.path.splitext(os.path.basename(path))[0]
        output = os.path.join(root, name)
        command = [arguments.grainfrac, "--set", "Output directory=" + output]
        if arguments.max_steps > 0:
            command += ["--set", "Time stepping/Maximum number of steps=%d"
                        % arguments.max_steps]
        result = subprocess.run(command + [path], capture_output=True, text=True)
        if result.returncode != 0:
            print("| %s | failed: %s | | | | |" % (name, result.stderr.strip()))
            continue
        with open(os.path.join(output, "summary.json")) as stream:
            summary = json.load(stream)
        whole = summary["ns_per_cell_step"]
        step = summary.get("step_ns_per_cell_step")  # older versions: none
        print("| `%s` | %d | %d | %.0f | %s | %s |" % (
            name, summary["cells"], summary["steps"], whole,
            "%.0f" % step if step else "-", "%.2f" % (whole / step) if step else "-"))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
