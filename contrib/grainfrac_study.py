"""Runs a parameter study of GrainFrac and collects the results in one table.

Usage:

    python3 contrib/grainfrac_study.py STUDY.json [options]

    --jobs N          runs at the same time (default: cores / ranks per run)
    --grainfrac PATH  the executable (default: $GRAINFRAC, build/grainfrac
                      next to this script, or grainfrac on the PATH)
    --mpiexec CMD     how to start an MPI run (default: $GRAINFRAC_MPIEXEC
                      or mpirun), used when "ranks per run" > 1
    --print-commands  print one command line per unfinished run and stop
                      (to submit the runs to a batch system as MPI jobs)
    --collect-only    do not run anything; write the table from the runs
                      that have finished
    --limit N         run at most N of the unfinished runs (then collect)
    --rerun           run every combination again, finished or not (after
                      a change of the executable, say)

The study file (JSON, paths relative to it) names a base parameter file and
the variations; every combination of the variations is one run:

    {
      "base": "../spalling_bar.prm",
      "output directory": "study-spalling",
      "ranks per run": 1,
      "settings": {"Output/Write solution": "false"},
      "variations": [
        {"label": "homogeneity_index",
         "parameter": "Interfaces/cohesive mixed mode/Weibull/Homogeneity index",
         "values": [0, 1.5, 3]},
        {"label": "seed",
         "parameter": "Interfaces/cohesive mixed mode/Weibull/Seed",
         "range": [1, 5]},
        {"label": "pulse_amplitude",
         "parameter": "Boundary conditions/traction/Traction",
         "format": "{}; 0; 0",
         "values": [20e6, 40e6]}
      ],
      "exclude": [{"homogeneity_index": 0, "seed": [2, 3, 4, 5]}],
      "derived columns": {"strength_ratio": "pullback_strength / 10e6"}
    }

- "range": [first, last] counts integers from first to last; [first, last,
  step] steps by step (last included within round-off).
- "parameter" may be a list of entries that take the value together (each
  value then a list, one item per entry; "format" a list too). Values are
  written into "format" (default "{}") and passed as --set "entry=value".
- "exclude" drops the combinations whose labels all match one rule (a value
  or a list of values per label): for example the seeds of a homogeneous
  run, which does not depend on them.
- "output directory" is relative to the working directory; each run writes
  into OUTPUT/runs/<labels and values>/, with run.json (its settings) and
  grainfrac's own output. A run counts as finished when its summary.json
  exists and run.json matches the study: an interrupted study, started
  again, resumes with the runs it has not finished (failed runs are tried
  again).
- The table OUTPUT/table.csv has one row per run: run, status ("finished",
  "failed or interrupted", "not run"), the labels,
  the scalar entries of summary.json (cells, steps, wall_time, ...), the
  peak of every history column under its own name, and the derived columns,
  Python expressions of those names (math functions allowed).

The progress line (on stderr) shows the runs done, failed, and the time left
from the mean wall time of the runs finished so far.
"""

import argparse
import concurrent.futures
import csv
import itertools
import json
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
import threading
import time


class StudyError(Exception):
    pass


# The grainfrac processes now running, so that an interrupt can stop them
# (they are not always in the terminal's process group, under nohup say).
RUNNING = set()
RUNNING_LOCK = threading.Lock()
INTERRUPTED = threading.Event()


def expand_values(variation, index):
    where = "variation %d (%s)" % (index + 1, variation.get("label", "?"))
    if ("values" in variation) == ("range" in variation):
        raise StudyError("%s: give exactly one of \"values\" or \"range\""
                         % where)
    if "values" in variation:
        values = variation["values"]
        if not isinstance(values, list) or not values:
            raise StudyError("%s: \"values\" must be a non-empty list" % where)
        return values
    bounds = variation["range"]
    if not isinstance(bounds, list) or len(bounds) not in (2, 3):
        raise StudyError("%s: \"range\" must be [first, last] or [first, "
                         "last, step]" % where)
    first, last = bounds[0], bounds[1]
    step = bounds[2] if len(bounds) == 3 else 1
    if step == 0 or (last - first) * step < 0:
        raise StudyError("%s: the range %s does not reach its end" %
                         (where, bounds))
    count = int(math.floor((last - first) / step + 1e-9)) + 1
    values = [first + k * step for k in range(count)]
    if all(isinstance(b, int) for b in bounds):
        values = [int(v) for v in values]
    return values


class Variation:
    def __init__(self, description, index):
        if "label" not in description or "parameter" not in description:
            raise StudyError("variation %d needs a \"label\" and a "
                             "\"parameter\"" % (index + 1))
        self.label = description["label"]
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", self.label):
            raise StudyError("variation %d: the label \"%s\" must be a name "
                             "(letters, digits, _)" % (index + 1, self.label))
        parameters = description["parameter"]
        self.parameters = (parameters if isinstance(parameters, list)
                           else [parameters])
        formats = description.get("format", "{}")
        self.formats = formats if isinstance(formats, list) else [formats]
        if len(self.formats) == 1:
            self.formats = self.formats * len(self.parameters)
        if len(self.formats) != len(self.parameters):
            raise StudyError("variation \"%s\": one format per parameter"
                             % self.label)
        self.values = expand_values(description, index)
        for value in self.values:
            if len(self.parameters) > 1 and (
                    not isinstance(value, list)
                    or len(value) != len(self.parameters)):
                raise StudyError(
                    "variation \"%s\": each value must be a list of %d items, "
                    "one per parameter" % (self.label, len(self.parameters)))

    def settings(self, value):
        items = value if len(self.parameters) > 1 else [value]
        return ["%s=%s" % (parameter, form.format(item))
                for parameter, form, item in zip(self.parameters,
                                                 self.formats, items)]


def value_text(value):
    if isinstance(value, list):
        return "_".join(value_text(v) for v in value)
    return ("%g" % value) if isinstance(value, float) else str(value)


def matches(rule, labels):
    for label, wanted in rule.items():
        if label not in labels:
            raise StudyError("exclude rule %s names \"%s\", which is not a "
                             "label" % (json.dumps(rule), label))
        options = wanted if isinstance(wanted, list) else [wanted]
        if labels[label] not in options:
            return False
    return True


class Study:
    def __init__(self, path):
        try:
            with open(path) as stream:
                description = json.load(stream)
        except OSError as error:
            raise StudyError("cannot read the study file %s: %s" %
                             (path, error.strerror))
        except json.JSONDecodeError as error:
            raise StudyError("%s is not valid JSON: %s" % (path, error))
        known = {"base", "output directory", "ranks per run", "settings",
                 "variations", "exclude", "derived columns", "description"}
        unknown = set(description) - known
        if unknown:
            raise StudyError("%s: unknown entries %s (known: %s)" %
                             (path, ", ".join(sorted(unknown)),
                              ", ".join(sorted(known))))
        folder = os.path.dirname(os.path.abspath(path))
        if "base" not in description:
            raise StudyError("%s: \"base\" (the parameter file) is missing"
                             % path)
        self.base = os.path.normpath(os.path.join(folder,
                                                  description["base"]))
        if not os.path.isfile(self.base):
            raise StudyError("%s: the base parameter file %s does not exist"
                             % (path, self.base))
        self.output = os.path.abspath(description.get(
            "output directory",
            os.path.splitext(os.path.basename(path))[0]))
        self.ranks = int(description.get("ranks per run", 1))
        if self.ranks < 1:
            raise StudyError("%s: \"ranks per run\" must be at least 1"
                             % path)
        self.settings = ["%s=%s" % (k, v) for k, v in
                         description.get("settings", {}).items()]
        self.variations = [Variation(v, i) for i, v in
                           enumerate(description.get("variations", []))]
        labels = [v.label for v in self.variations]
        if len(set(labels)) != len(labels):
            raise StudyError("%s: two variations have the same label" % path)
        self.exclude = description.get("exclude", [])
        self.derived = description.get("derived columns", {})
        self.runs = []
        for combination in itertools.product(
                *[v.values for v in self.variations]):
            labels = {v.label: value for v, value in
                      zip(self.variations, combination)}
            if any(matches(rule, labels) for rule in self.exclude):
                continue
            name = "_".join("%s-%s" % (label, value_text(value))
                            for label, value in labels.items()) or "base"
            name = re.sub(r"[^A-Za-z0-9_.+-]", "", name)
            settings = list(self.settings)
            for v, value in zip(self.variations, combination):
                settings += v.settings(value)
            self.runs.append({"name": name, "labels": labels,
                              "settings": settings})

    def directory(self, run):
        return os.path.join(self.output, "runs", run["name"])

    def record(self, run):
        return {"base": self.base, "ranks": self.ranks,
                "settings": run["settings"]}

    def finished(self, run):
        folder = self.directory(run)
        try:
            with open(os.path.join(folder, "run.json")) as stream:
                recorded = json.load(stream)
        except (OSError, json.JSONDecodeError):
            return False
        return (recorded == self.record(run) and
                os.path.isfile(os.path.join(folder, "output",
                                            "summary.json")))


def find_grainfrac(option):
    candidates = [option, os.environ.get("GRAINFRAC"),
                  os.path.join(os.path.dirname(os.path.abspath(__file__)),
                               "..", "build", "grainfrac"),
                  shutil.which("grainfrac")]
    for candidate in candidates:
        if candidate and os.path.isfile(candidate) and \
                os.access(candidate, os.X_OK):
            return os.path.abspath(candidate)
    raise StudyError("no grainfrac executable: build it (bash "
                     "contrib/build.sh) or pass --grainfrac PATH")


def command(study, run, grainfrac, mpiexec):
    line = []
    if study.ranks > 1:
        line += shlex.split(mpiexec) + ["-np", str(study.ranks)]
    line += [grainfrac, study.base, "--set",
             "Output directory=" + os.path.join(study.directory(run),
                                                "output")]
    for setting in run["settings"]:
        line += ["--set", setting]
    return line


def execute(study, run, grainfrac, mpiexec):
    """Runs one case; returns (run, success, seconds, message)."""
    folder = study.directory(run)
    os.makedirs(folder, exist_ok=True)
    # A stale summary must not make an interrupted run look finished.
    summary = os.path.join(folder, "output", "summary.json")
    if os.path.exists(summary):
        os.remove(summary)
    with open(os.path.join(folder, "run.json"), "w") as stream:
        json.dump(study.record(run), stream, indent=1)
    start = time.time()
    with open(os.path.join(folder, "log.txt"), "w") as log:
        with RUNNING_LOCK:
            if INTERRUPTED.is_set():
                return run, False, 0., "not started: interrupted"
            process = subprocess.Popen(command(study, run, grainfrac,
                                               mpiexec),
                                       stdout=log, stderr=subprocess.STDOUT)
            RUNNING.add(process)
        returncode = process.wait()
        with RUNNING_LOCK:
            RUNNING.discard(process)
    seconds = time.time() - start
    if returncode == 0 and os.path.isfile(summary):
        return run, True, seconds, ""
    with open(os.path.join(folder, "log.txt")) as log:
        lines = [line.strip() for line in log if line.strip()]
    return run, False, seconds, lines[-1] if lines else "no output"


def clock(seconds):
    seconds = int(round(seconds))
    return "%d:%02d:%02d" % (seconds // 3600, seconds // 60 % 60,
                             seconds % 60)


class Progress:
    """One line on a terminal, one line per run otherwise."""

    def __init__(self, total, jobs):
        self.total, self.jobs = total, jobs
        self.done = self.failed = 0
        self.seconds = []
        self.start = time.time()
        self.terminal = sys.stderr.isatty()

    def update(self, run, success, seconds, message):
        self.done += 1
        self.failed += 0 if success else 1
        self.seconds.append(seconds)
        remaining = self.total - self.done
        left = (sum(self.seconds) / len(self.seconds) * remaining /
                min(self.jobs, max(remaining, 1)))
        width = 30
        filled = int(width * self.done / max(self.total, 1))
        line = ("[%s%s] %d/%d runs, %d failed, %s elapsed, about %s left"
                % ("#" * filled, "." * (width - filled), self.done,
                   self.total, self.failed, clock(time.time() - self.start),
                   clock(left)))
        if not success:
            sys.stderr.write("%s\nrun %s failed: %s\n" %
                             ("\r" + " " * 100 + "\r" if self.terminal
                              else "", run["name"], message))
        if self.terminal:
            sys.stderr.write("\r" + line)
            if self.done == self.total:
                sys.stderr.write("\n")
        else:
            sys.stderr.write("%s (%s)\n" % (line, run["name"]))
        sys.stderr.flush()


def flatten(summary):
    row = {}
    for key, value in summary.items():
        if isinstance(value, dict):
            for column, peak in value.items():
                if column not in ("time", "step"):
                    row[column] = peak
        elif isinstance(value, (int, float)):
            row[key] = value
    return row


def collect(study):
    rows, fields = [], ["run", "status"] + [v.label for v in
                                            study.variations]
    for run in study.runs:
        row = {"run": run["name"]}
        for label, value in run["labels"].items():
            row[label] = value_text(value)
        if study.finished(run):
            row["status"] = "finished"
            with open(os.path.join(study.directory(run), "output",
                                   "summary.json")) as stream:
                values = flatten(json.load(stream))
            values.update({k: v for k, v in run["labels"].items()
                           if not isinstance(v, list)})
            for name, expression in study.derived.items():
                names = dict(vars(math))
                names.update(values)
                try:
                    values[name] = eval(expression, {"__builtins__": {}},
                                        names)
                except Exception as error:
                    raise StudyError("derived column \"%s\" = %s, run %s: %s"
                                     % (name, expression, run["name"], error))
            for label in run["labels"]:
                values.pop(label, None)
            row.update(values)
        else:
            row["status"] = ("failed or interrupted" if os.path.isfile(
                os.path.join(study.directory(run), "run.json"))
                else "not run")
        for key in row:
            if key not in fields:
                fields.append(key)
        rows.append(row)
    os.makedirs(study.output, exist_ok=True)
    table = os.path.join(study.output, "table.csv")
    with open(table, "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
    return table, rows


def main():
    parser = argparse.ArgumentParser(
        description="Runs every combination of a GrainFrac study and "
        "collects summary.json of each run into one CSV table.")
    parser.add_argument("study")
    parser.add_argument("--jobs", type=int, default=0)
    parser.add_argument("--grainfrac")
    parser.add_argument("--mpiexec",
                        default=os.environ.get("GRAINFRAC_MPIEXEC", "mpirun"))
    parser.add_argument("--print-commands", action="store_true")
    parser.add_argument("--collect-only", action="store_true")
    parser.add_argument("--limit", type=int, default=-1)
    parser.add_argument("--rerun", action="store_true")
    arguments = parser.parse_args()
    try:
        study = Study(arguments.study)
        pending = [run for run in study.runs
                   if arguments.rerun or not study.finished(run)]
        print("study %s: %d runs, %d finished before, %d to run"
              % (arguments.study, len(study.runs),
                 sum(1 for run in study.runs if study.finished(run)),
                 len(pending)))
        if arguments.limit >= 0:
            pending = pending[:arguments.limit]
        if not arguments.collect_only and pending:
            grainfrac = find_grainfrac(arguments.grainfrac)
            if arguments.print_commands:
                for run in pending:
                    print(" ".join(shlex.quote(a) for a in
                                   command(study, run, grainfrac,
                                           arguments.mpiexec)))
                return 0
            jobs = arguments.jobs or max(1, (os.cpu_count() or 1) //
                                         study.ranks)
            progress = Progress(len(pending), jobs)
            pool = concurrent.futures.ThreadPoolExecutor(jobs)
            try:
                futures = [pool.submit(execute, study, run, grainfrac,
                                       arguments.mpiexec)
                           for run in pending]
                for future in concurrent.futures.as_completed(futures):
                    progress.update(*future.result())
            except KeyboardInterrupt:
                # Queued runs must not start, running ones stop; all of
                # them count as unfinished when the study starts again.
                with RUNNING_LOCK:
                    INTERRUPTED.set()
                    for process in RUNNING:
                        process.terminate()
                pool.shutdown(wait=True, cancel_futures=True)
                raise
            pool.shutdown()
        table, rows = collect(study)
        finished = sum(1 for row in rows if row["status"] == "finished")
        print("wrote %s: %d of %d runs finished" % (table, finished,
                                                    len(rows)))
        return 0 if finished == len(rows) or arguments.limit >= 0 or \
            arguments.collect_only else 1
    except StudyError as error:
        sys.stderr.write("error: %s\n" % error)
        return 1
    except KeyboardInterrupt:
        sys.stderr.write("\ninterrupted: start the study again to resume\n")
        return 130


if __name__ == "__main__":
    sys.exit(main())
