"""A shipped parameter file (named on the command line) runs, shortened to
200 steps; its energy
account closes (over the second half of the shortened run the balance error
stays below 1 %; at the very start all energies are round-off small); and
its results are those of its reference output in tests/baselines/.

The reference output (ASPECT's tests/<name>/ in spirit) catches a change of
results where no analytic reference exists: every column of history.csv and
every non-timing entry of summary.json must equal the baseline to 1e-8 of
the largest magnitude of that column (round-off of another compiler or CPU
target is about 1e-15; any change of the physics, the loads or the output is
far above it), and the columns must be the same. When a change of results is
meant, write new baselines with contrib/update_baselines.sh and say why in
the commit.

Without an argument: the inventory, every shipped file with its baselines
and no baseline without its file."""

import csv
import glob
import json
import math
import os
import sys

from grainfrac_testing import PARAMETER_FILES, check, fail, history, run, summary

BASELINES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "baselines")
UPDATE = os.environ.get("GRAINFRAC_UPDATE_BASELINES") == "1"
TOLERANCE = 1e-8
# Not compared: the timings, and the warnings, sentences that quote
# figures the comparison covers already.
TIMING = ("wall_time", "ns_per_cell_step", "step_ns_per_cell_step",
          "loop_ns_per_cell_step",
          "setup_time", "warnings")


def read_csv(path):
    with open(path) as stream:
        rows = list(csv.DictReader(stream))
    return {name: [float(row[name]) for row in rows] for name in rows[0]}


def flat(entries, prefix=""):
    values = {}
    for key, value in entries.items():
        if key in TIMING:
            continue
        if isinstance(value, dict):
            values.update(flat(value, prefix + key + "/"))
        else:
            values[prefix + key] = value
    return values


def compare(label, name, results, reference):
    """Columns (name -> list) or scalars (name -> number) against a baseline."""
    if sorted(results) != sorted(reference):
        fail("%s: %s has columns %s, the baseline %s" % (
            label, name, sorted(set(results) ^ set(reference)), "differs"))
    worst, where = 0.0, ""
    for key, values in results.items():
        expected = reference[key]
        if not isinstance(values, list):
            values, expected = [values], [expected]
        if len(values) != len(expected):
            fail("%s: %s `%s' has %d rows, the baseline %d" %
                 (label, name, key, len(values), len(expected)))
        scale = max([abs(v) for v in expected] + [1e-300])
        error = max(abs(a - b) for a, b in zip(values, expected)) / scale
        if error > worst:
            worst, where = error, key
    check(worst <= TOLERANCE,
          "%s: %s equals the baseline (largest difference %.1e of its "
          "column's scale%s; limit %.0e)" %
          (label, name, worst, ", in " + where if where else "", TOLERANCE))


files = sorted(glob.glob(os.path.join(PARAMETER_FILES, "*.prm")) +
               glob.glob(os.path.join(PARAMETER_FILES, "*.json")))
if len(sys.argv) < 2:
    # The inventory: every shipped file has its baselines, and every
    # baseline belongs to a shipped file (a stale one would hide that its
    # file was renamed or removed).
    stems = {os.path.splitext(os.path.basename(name))[0] for name in files}
    baselines = {os.path.basename(name).split(".")[0]
                 for name in glob.glob(os.path.join(BASELINES, "*.csv")) +
                 glob.glob(os.path.join(BASELINES, "*.json"))}
    check(stems == baselines, "the shipped parameter files and the baselines "
          "match one to one (files without baselines: %s; baselines without "
          "files: %s)" % (sorted(stems - baselines), sorted(baselines - stems)))
    for stem in sorted(stems):
        check(all(os.path.exists(os.path.join(BASELINES, stem + suffix))
                  for suffix in (".history.csv", ".summary.json")),
              "%s has both baselines" % stem)
    sys.exit(0)
# One file, named on the command line (one ctest entry per file).
files = [name for name in files if os.path.basename(name) == sys.argv[1]]
check(len(files) == 1, "%s is a shipped parameter file" % sys.argv[1])
steps = 200
for name in files:
    label = os.path.basename(name)
    stem = os.path.splitext(label)[0]
    _, output = run(name, ["Time stepping/Maximum number of steps=%d" % steps,
                           "Output/Solution interval=0"])
    s = summary(output)
    h = history(output)
    check(s["steps"] == steps, "%s ran %d steps" % (label, steps))
    check(all(math.isfinite(v) for values in h.values() for v in values),
          "%s: history is finite" % label)
    if "energy_balance_error" in h:
        rows = len(h["energy_balance_error"])
        error = max(abs(e) for e in h["energy_balance_error"][rows // 2:])
        check(error < 1e-2, "%s: energy balance error %.2e below 1 %%"
              % (label, error))

    history_baseline = os.path.join(BASELINES, stem + ".history.csv")
    summary_baseline = os.path.join(BASELINES, stem + ".summary.json")
    if UPDATE:
        os.makedirs(BASELINES, exist_ok=True)
        with open(os.path.join(output, "history.csv")) as source, \
                open(history_baseline, "w") as target:
            target.write(source.read())
        with open(summary_baseline, "w") as target:
            json.dump(flat(s), target, indent=1, sort_keys=True)
            target.write("\n")
        print("wrote the baselines of %s" % label)
        continue
    if not os.path.exists(history_baseline):
        fail("%s has no baseline in tests/baselines/: run "
             "contrib/update_baselines.sh" % label)
    compare(label, "history.csv", h, read_csv(history_baseline))
    with open(summary_baseline) as stream:
        compare(label, "summary.json", flat(s), json.load(stream))
