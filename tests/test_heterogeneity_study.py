"""Reduced heterogeneity study (issue 5), run through the study driver
contrib/grainfrac_study.py: the spalling bar of parameter_files/
spalling_bar.prm at P_max = 20 MPa, homogeneous and with Weibull strengths
of homogeneity index 1.5 (normalised to mean 1), four seeds.

Asserted, as the full study (doc/heterogeneity.md) shows:
- heterogeneity lowers f_td by pull-back: the mean over the seeds at
  lambda = 1.5 lies below the homogeneous value by more than two standard
  errors of that mean (the full study: 1.15 +- 0.14 t_c against 1.50 t_c);
- heterogeneity spreads the damage: more damaged interfaces and more cracks
  than in the homogeneous bar for every seed.
And the driver itself: every combination but the excluded ones runs once,
the derived column is the expression of the table's own columns, a second
start runs nothing, a run whose summary is lost runs again and gives the
same figures, a run as a 2-rank MPI job gives the figure of the 1-rank run,
float ranges, linked parameters and exclusions expand as documented, runs
that would share a folder and unknown labels are refused, a changed setting
makes runs unfinished, a printed command run outside the driver is
collected, and a mistyped study entry is refused by name."""

import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

from grainfrac_testing import check, parameter_file

DRIVER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                      "contrib", "grainfrac_study.py")
t_c = 10e6
folder = tempfile.mkdtemp(prefix="grainfrac_test_", dir=os.getcwd())
study_file = os.path.join(folder, "study.json")
study = {
    "base": parameter_file("spalling_bar.prm"),
    "output directory": os.path.join(folder, "study"),
    "settings": {
        "Interfaces/Weibull/Convention": "mean",
        "Output/Write solution": "false",
    },
    "variations": [
        {"label": "homogeneity_index",
         "parameter": "Interfaces/Weibull/Homogeneity index",
         "values": [0, 1.5]},
        {"label": "seed",
         "parameter": "Interfaces/Weibull/Seed",
         "range": [1, 4]},
    ],
    "exclude": [{"homogeneity_index": 0, "seed": [2, 3, 4]}],
    "derived columns": {"strength_ratio": "pullback_strength / 10e6"},
}
with open(study_file, "w") as stream:
    json.dump(study, stream)


def drive(*options):
    result = subprocess.run([sys.executable, DRIVER, study_file, "--jobs",
                             "2"] + list(options), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    return result.returncode, result.stdout + result.stderr


def table():
    with open(os.path.join(folder, "study", "table.csv")) as stream:
        return {row["run"]: row for row in csv.DictReader(stream)}


code, text = drive()
check(code == 0, "the study ran (exit %d): %s" % (code, text.splitlines()[0]))
rows = table()
check(len(rows) == 5 and all(r["status"] == "finished"
                             for r in rows.values()),
      "5 runs (2 indices x 4 seeds less 3 excluded homogeneous seeds), all "
      "finished")
check(all(float(r["strength_ratio"]) == float(r["pullback_strength"]) / t_c
          for r in rows.values()),
      "the derived column is pullback_strength / t_c")

homogeneous = [r for r in rows.values() if r["homogeneity_index"] == "0"][0]
weibull = [r for r in rows.values() if r["homogeneity_index"] == "1.5"]
f_0 = float(homogeneous["strength_ratio"])
f = [float(r["strength_ratio"]) for r in weibull]
mean, error = statistics.fmean(f), statistics.stdev(f) / math.sqrt(len(f))
check(mean < f_0 - 2 * error,
      "lambda = 1.5: f_td / t_c = %.3f +- %.3f (standard error; seeds %s) "
      "below the homogeneous %.3f" % (mean, error,
                                      ", ".join("%.3f" % v for v in f), f_0))
for column in ("damaged_interfaces", "tensile_cracks"):
    values = [float(r[column]) for r in weibull]
    check(min(values) > float(homogeneous[column]),
          "%s: %s at lambda = 1.5, %d homogeneous" % (
              column, ", ".join("%d" % v for v in values),
              float(homogeneous[column])))

code, text = drive()
check(code == 0 and "0 to run" in text, "a second start runs nothing")
lost = sorted(rows)[-1]
os.remove(os.path.join(folder, "study", "runs", lost, "output",
                       "summary.json"))
code, text = drive()
again = table()
check(code == 0 and "1 to run" in text and
      again[lost]["pullback_strength"] == rows[lost]["pullback_strength"],
      "a run whose summary was lost runs again, to the same f_td %s Pa"
      % again[lost]["pullback_strength"])

# An interrupted study continues its runs from their checkpoints: the
# driver stops the running case with SIGTERM, grainfrac writes a checkpoint
# and exits 75, and the next start resumes it, to the same figures.
import signal  # noqa: E402
import time  # noqa: E402

interrupted_file = os.path.join(folder, "interrupted.json")
interrupted = dict(study, **{"output directory": os.path.join(folder, "stop"),
                             "exclude": [{"homogeneity_index": 1.5},
                                         {"seed": [2, 3, 4]}]})
with open(interrupted_file, "w") as stream:
    json.dump(interrupted, stream)
driver = subprocess.Popen([sys.executable, DRIVER, interrupted_file],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True)
run_history = os.path.join(folder, "stop", "runs", homogeneous["run"],
                           "output", "history.csv")
run_summary = os.path.join(os.path.dirname(run_history), "summary.json")


def child_of(pid):
    """The process whose parent is pid (the driver runs one case here)."""
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open("/proc/%s/status" % entry) as stream:
                    if "PPid:\t%d\n" % pid in stream.read():
                        return int(entry)
            except OSError:
                pass
    return None


def sigterm_pending(pid):
    """Whether a SIGTERM waits for pid (or pid is gone)."""
    try:
        with open("/proc/%d/status" % pid) as stream:
            for line in stream:
                if line.startswith(("ShdPnd:", "SigPnd:")) and \
                        int(line.split()[1], 16) & (1 << (signal.SIGTERM - 1)):
                    return True
    except OSError:
        return True
    return False


# The run lasts about a second: it is frozen (SIGSTOP) as soon as its
# history starts, the driver gets the SIGTERM and passes it on, and the run
# is let go once the signal waits for it, so that it arrives mid-run on a
# machine of any speed. Without /proc, a pause stands in for the freeze.
deadline = time.time() + 120
while not os.path.exists(run_history) and time.time() < deadline:
    time.sleep(0.002)
case = child_of(driver.pid)
if case is not None:
    try:
        os.kill(case, signal.SIGSTOP)
        finished_before = os.path.exists(run_summary)
    except ProcessLookupError:
        finished_before = True
    driver.send_signal(signal.SIGTERM)
    while not sigterm_pending(case) and time.time() < deadline:
        time.sleep(0.005)
    try:
        os.kill(case, signal.SIGCONT)
    except ProcessLookupError:
        pass
    check(not finished_before,
          "the driver's SIGTERM reached the run before its end")
else:
    time.sleep(0.5)
    driver.send_signal(signal.SIGTERM)
driver.communicate(timeout=120)
log_file = os.path.join(folder, "stop", "runs", homogeneous["run"], "log.txt")
with open(log_file) as stream:
    first_log = stream.read()
check("stopped by SIGTERM" in first_log,
      "the driver's SIGTERM stops the run after a checkpoint: %s" %
      [line for line in first_log.splitlines() if "stopped" in line])
result = subprocess.run([sys.executable, DRIVER, interrupted_file],
                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                        text=True)
with open(log_file) as stream:
    second_log = stream.read()
with open(os.path.join(folder, "stop", "table.csv")) as stream:
    resumed_rows = list(csv.DictReader(stream))
check(result.returncode == 0 and "resumed from" in second_log and
      resumed_rows[0]["status"] == "finished" and
      resumed_rows[0]["pullback_strength"] == homogeneous["pullback_strength"],
      "started again, the driver resumes the run from its checkpoint, to the "
      "same f_td %s Pa" % resumed_rows[0].get("pullback_strength"))

# The same homogeneous run as an MPI job of two ranks: the driver starts it
# with mpirun, and it gives the figure of the one-rank run.
parallel_file = os.path.join(folder, "parallel.json")
parallel = dict(study, **{"output directory": os.path.join(folder, "mpi"),
                          "ranks per run": 2,
                          "exclude": [{"homogeneity_index": 1.5},
                                      {"seed": [2, 3, 4]}]})
with open(parallel_file, "w") as stream:
    json.dump(parallel, stream)
result = subprocess.run([sys.executable, DRIVER, parallel_file],
                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                        text=True)
with open(os.path.join(folder, "mpi", "table.csv")) as stream:
    mpi_rows = list(csv.DictReader(stream))
check(result.returncode == 0 and len(mpi_rows) == 1 and
      mpi_rows[0]["ranks"] == "2" and
      abs(float(mpi_rows[0]["strength_ratio"]) / f_0 - 1) < 1e-6,
      "the homogeneous run as a 2-rank MPI job: f_td / t_c = %s (1 rank: "
      "%.12g)" % (mpi_rows[0].get("strength_ratio"), f_0))

# The study file's rules, on the Study class itself (no runs).
sys.path.insert(0, os.path.dirname(DRIVER))
import grainfrac_study  # noqa: E402


def expand(changes, name="toy.json"):
    path = os.path.join(folder, name)
    with open(path, "w") as stream:
        json.dump(dict(study, **changes), stream)
    return grainfrac_study.Study(path)


def refused(changes, words):
    try:
        expand(changes)
    except grainfrac_study.StudyError as error:
        return words in str(error)
    return False


seeds = {"label": "seed", "parameter": "Interfaces/Weibull/Seed",
         "range": [1, 2]}
toy = expand({"variations": [dict(seeds, label="x", range=[-0.3, 0.3, 0.1])],
              "exclude": [{"x": 0}]})
check([r["labels"]["x"] for r in toy.runs] == [-0.3, -0.2, -0.1, 0.1, 0.2,
                                                0.3],
      "a float range gives its values without round-off, and 0 is excluded")
close = {"label": "t_c", "values": [1.0000001e7, 1.0000002e7],
         "parameter": "Interfaces/cohesive mixed mode/Tensile strength"}
check(refused({"variations": [close], "exclude": []}, "share the folder"),
      "values that would share a run folder are refused")
check(refused({"exclude": [{"homogeneity_index": 0, "sed": 2}]},
              "names \"sed\", which is not a label"),
      "an exclude rule with an unknown label is refused")
energies = {"label": "energy", "parameter": [
    "Interfaces/cohesive mixed mode/Mode I fracture energy",
    "Interfaces/cohesive mixed mode/Mode II fracture energy"],
    "values": [[0.5, 2.5], [50, 250]]}
linked = expand({"variations": [energies],
                 "exclude": [{"energy": [[0.5, 2.5]]}]})
check([r["labels"]["energy"] for r in linked.runs] == [[50, 250]] and
      linked.runs[0]["settings"][-1].endswith("Mode II fracture energy=250"),
      "linked parameters take their values together and can be excluded")
changed = expand({"settings": dict(study["settings"],
                                   **{"End time": "1.5e-4"})})
check(not any(changed.finished(r) for r in changed.runs),
      "a changed setting makes every run of the study unfinished")

# The batch-system workflow: printed commands, run by hand, then collected.
batch_file = os.path.join(folder, "batch.json")
with open(batch_file, "w") as stream:
    json.dump(dict(study, **{"output directory": os.path.join(folder,
                                                              "batch"),
                             "exclude": [{"homogeneity_index": 1.5},
                                         {"seed": [2, 3, 4]}]}), stream)
printed = subprocess.run([sys.executable, DRIVER, batch_file,
                          "--print-commands"], stdout=subprocess.PIPE,
                         text=True).stdout.splitlines()
subprocess.run(["bash", "-c", printed[0]], stdout=subprocess.DEVNULL,
               check=True)
collected = subprocess.run([sys.executable, DRIVER, batch_file,
                            "--collect-only"], stdout=subprocess.PIPE,
                           text=True).stdout
check(len(printed) == 1 and "1 of 1 runs finished" in collected,
      "a printed command, run outside the driver, counts as finished")

study["variatons"] = study.pop("variations")
with open(study_file, "w") as stream:
    json.dump(study, stream)
code, text = drive()
check(code == 1 and "unknown entries variatons" in text,
      "a mistyped entry is refused by name: " + text.strip().splitlines()[-1])

# The shipped studies expand to the documented number of runs (the two
# main ones: 6 indices x 10 seeds x 3 loadings + 3 homogeneous), and
# grainfrac accepts the settings of the first and the last (10 steps each).
expected_runs = {"brazilian_heterogeneity.json": 183,
                 "spalling_heterogeneity.json": 183,
                 "spalling_strength_model.json": 162,
                 "granite_grain_size.json": 9,
                 "triaxial_confinement.json": 5,
                 "spalling_prestress.json": 35,
                 "brazilian_prestress.json": 12,
                 "brazilian_convergence.json": 12,
                 "crack_tip_convergence.json": 3,
                 "uniaxial_convergence.json": 3,
                 "spalling_dif_dynamic.json": 242,
                 "spalling_dif_static.json": 121,
                 "brazilian_dif_dynamic.json": 122,
                 "brazilian_dif_static.json": 61,
                 "spalling_stiffness_dynamic.json": 102,
                 "spalling_stiffness_static.json": 51,
                 "spalling_phases_dynamic.json": 102,
                 "spalling_phases_static.json": 51,
                 "spalling_convergence.json": 54}
from grainfrac_testing import run  # noqa: E402

studies = os.path.join(os.path.dirname(parameter_file("x")), "studies")
for name in sorted(os.listdir(studies)):
    shipped = grainfrac_study.Study(os.path.join(studies, name))
    check(len(shipped.runs) == expected_runs.get(name),
          "%s: %d runs" % (name, len(shipped.runs)))
    for case in (shipped.runs[0], shipped.runs[-1]):
        result, _ = run(shipped.base, case["settings"] +
                        ["Time stepping/Maximum number of steps=10",
                         "Output/Write solution=false"])
        check(result.returncode == 0, "%s: %s runs" % (name, case["name"]))
