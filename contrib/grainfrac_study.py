"""Runs a parameter study of GrainFrac and collects the results in one table.

Usage:

    python3 contrib/grainfrac_study.py STUDY.json [options]

    --jobs N          runs at the same time (default: cores / ranks per run)
    --grainfrac PATH  the executable (default: $GRAINFRAC, build/grainfrac
                      next to this script, or grainfrac on the PATH)
    --mpiexec CMD     how to start an MPI run (default: $GRAINFRAC_MPIEXEC
                      or mpirun), used when "ranks per run" > 1
    --print-commands  print one command line per unfinished run and stop
                      (to submit the runs to a batch system as MPI jobs;
                      each line ends by recording its success with
                      --mark-finished RUN, so that --collect-only and a
                      later start know the run has finished)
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
         "parameter": "Interfaces/Weibull/Homogeneity index",
         "values": [0, 1.5, 3]},
        {"label": "seed",
         "parameter": "Interfaces/Weibull/Seed",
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
- "exclude" rule values for a variation of linked parameters are lists of
  such value lists.
- "output directory" is relative to the working directory; each run writes
  into OUTPUT/runs/<labels and values>/, with run.json (its settings, a
  checksum of the base file, and once it has succeeded its exit code 0),
  log.txt and grainfrac's own output. A run counts as finished when it
  exited with 0, left a summary.json, and its settings and base file are
  still those of the study: an interrupted study (Ctrl-C, SIGTERM, SIGHUP),
  started again, resumes with the runs it has not finished; failed runs,
  and runs whose base file has changed, run again. An unfinished run that
  left a checkpoint (grainfrac writes one when the driver stops it with
  SIGTERM, and periodically if the base file asks for it) continues from
  it with grainfrac --resume; --rerun starts it from the beginning. One driver works on a
  study at a time (OUTPUT/.lock).
- The table OUTPUT/table.csv has one row per run: run, status ("finished";
  "unfinished": started but failed, interrupted or still running; "not
  run"), the labels,
  the scalar entries of summary.json (cells, steps, wall_time, ...), the
  summary value of every history column (summary.json's `summary', as
  each postprocessor declares it) under its own name, and the derived columns,
  Python expressions of those names (math functions allowed).

The progress line (on stderr) shows the runs done, failed, and the time left
from the mean wall time of the runs finished so far.
"""

import argparse
import concurrent.futures
import csv
import fcntl
import glob
import hashlib
import itertools
import json
import math
import os
import re
import shlex
import shutil
import signal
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
    if not all(isinstance(b, (int, float)) and not isinstance(b, bool)
               for b in bounds):
        raise StudyError("%s: \"range\" takes numbers, not %s" %
                         (where, bounds))
    first, last = bounds[0], bounds[1]
    step = bounds[2] if len(bounds) == 3 else 1
    if step == 0 or (last - first) * step < 0:
        raise StudyError("%s: the range %s does not reach its end" %
                         (where, bounds))
    count = int(math.floor((last - first) / step + 1e-9)) + 1
    if all(isinstance(b, int) for b in bounds):
        return [first + k * step for k in range(count)]
    # Rounded to twelve digits of the range's scale: first + k step must not
    # hand grainfrac 5.55e-17 for 0.
    scale = max(abs(first), abs(last), abs(step))
    digits = 12 - int(math.floor(math.log10(scale)))
    return [round(first + k * step, digits) + 0.0 for k in range(count)]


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


def matches(rule, labels, linked):
    """Whether the combination @p labels matches every label of @p rule; a
    rule value is one value or a list of them (for a variation of linked
    parameters, whose values are lists, a list of such lists)."""
    for label, wanted in rule.items():
        several = isinstance(wanted, list) and (
            label not in linked or (wanted and isinstance(wanted[0], list)))
        if labels[label] not in (wanted if several else [wanted]):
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
        self.ranks = description.get("ranks per run", 1)
        if not isinstance(self.ranks, int) or self.ranks < 1:
            raise StudyError("%s: \"ranks per run\" must be a whole number "
                             "of at least 1" % path)
        settings = description.get("settings", {})
        if not isinstance(settings, dict):
            raise StudyError("%s: \"settings\" must be an object of "
                             "\"Section/Entry\": value" % path)
        self.settings = ["%s=%s" % (k, v) for k, v in settings.items()]
        if not isinstance(description.get("variations", []), list):
            raise StudyError("%s: \"variations\" must be a list" % path)
        self.variations = [Variation(v, i) for i, v in
                           enumerate(description.get("variations", []))]
        labels = [v.label for v in self.variations]
        if len(set(labels)) != len(labels):
            raise StudyError("%s: two variations have the same label" % path)
        self.exclude = description.get("exclude", [])
        for rule in self.exclude:
            if not isinstance(rule, dict) or not rule:
                raise StudyError("%s: each exclude rule is an object of "
                                 "label: value(s)" % path)
            for label in rule:
                if label not in labels:
                    raise StudyError("%s: exclude rule %s names \"%s\", "
                                     "which is not a label (labels: %s)" %
                                     (path, json.dumps(rule), label,
                                      ", ".join(labels)))
        linked = {v.label for v in self.variations if len(v.parameters) > 1}
        self.derived = description.get("derived columns", {})
        if not isinstance(self.derived, dict):
            raise StudyError("%s: \"derived columns\" must be an object of "
                             "name: expression" % path)
        with open(self.base, "rb") as stream:
            self.base_digest = hashlib.sha256(stream.read()).hexdigest()
        self.runs = []
        for combination in itertools.product(
                *[v.values for v in self.variations]):
            labels = {v.label: value for v, value in
                      zip(self.variations, combination)}
            if any(matches(rule, labels, linked) for rule in self.exclude):
                continue
            name = "_".join("%s-%s" % (label, value_text(value))
                            for label, value in labels.items()) or "base"
            name = re.sub(r"[^A-Za-z0-9_.+-]", "", name)
            settings = list(self.settings)
            for v, value in zip(self.variations, combination):
                settings += v.settings(value)
            if any(run["name"] == name for run in self.runs):
                raise StudyError(
                    "%s: two runs would share the folder %s: make the "
                    "values of a variation differ in their first six "
                    "digits and in their letters and digits" % (path, name))
            self.runs.append({"name": name, "labels": labels,
                              "settings": settings})

    def directory(self, run):
        return os.path.join(self.output, "runs", run["name"])

    def record(self, run):
        """What makes a run the same run: the base file (path and contents),
        the ranks and the settings."""
        return {"base": self.base, "base sha256": self.base_digest,
                "ranks": self.ranks, "settings": run["settings"]}

    def recorded(self, run):
        try:
            with open(os.path.join(self.directory(run), "run.json")) as stream:
                return json.load(stream)
        except (OSError, json.JSONDecodeError):
            return None

    def finished(self, run):
        """The run ended with exit code 0 and left a summary, with the
        settings of this study."""
        recorded = self.recorded(run)
        if not isinstance(recorded, dict) or \
                recorded.pop("returncode", None) != 0:
            return False
        return (recorded == self.record(run) and
                os.path.isfile(os.path.join(self.directory(run), "output",
                                            "summary.json")))

    def prepare(self, run):
        """Writes run.json without an exit code and removes a summary left
        by an earlier run: until the run succeeds it is not finished."""
        folder = self.directory(run)
        os.makedirs(folder, exist_ok=True)
        summary = os.path.join(folder, "output", "summary.json")
        if os.path.exists(summary):
            os.remove(summary)
        self.write_record(run, None)

    def write_record(self, run, returncode):
        record = self.record(run)
        if returncode is not None:
            record["returncode"] = returncode
        path = os.path.join(self.directory(run), "run.json")
        with open(path + ".part", "w") as stream:
            json.dump(record, stream, indent=1)
        os.replace(path + ".part", path)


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


def resumable(study, run):
    """An unfinished run with this study's settings and base file that left
    a checkpoint (it was stopped by SIGTERM, or killed) continues from it
    with grainfrac --resume instead of starting again."""
    recorded = study.recorded(run)
    if not isinstance(recorded, dict):
        return False
    recorded.pop("returncode", None)
    return recorded == study.record(run) and bool(glob.glob(os.path.join(
        study.directory(run), "output", "checkpoints", "checkpoint-*.h5")))


def command(study, run, grainfrac, mpiexec, resume=False):
    line = []
    if study.ranks > 1:
        line += shlex.split(mpiexec) + ["-np", str(study.ranks)]
    line += [grainfrac] + (["--resume"] if resume else []) + [study.base, "--set",
             "Output directory=" + os.path.join(study.directory(run),
                                                "output")]
    for setting in run["settings"]:
        line += ["--set", setting]
    return line


def execute(study, run, grainfrac, mpiexec, may_resume=True):
    """Runs one case; returns (run, success, seconds, message)."""
    if INTERRUPTED.is_set():
        return run, False, 0., "not started: interrupted"
    folder = study.directory(run)
    resume = may_resume and resumable(study, run)
    study.prepare(run)
    summary = os.path.join(folder, "output", "summary.json")
    start = time.time()
    with open(os.path.join(folder, "log.txt"), "w") as log:
        with RUNNING_LOCK:
            if INTERRUPTED.is_set():
                return run, False, 0., "not started: interrupted"
            try:
                process = subprocess.Popen(
                    command(study, run, grainfrac, mpiexec, resume), stdout=log,
                    stderr=subprocess.STDOUT)
            except OSError as error:
                return run, False, 0., "cannot start %s: %s" % (
                    command(study, run, grainfrac, mpiexec)[0],
                    error.strerror)
            RUNNING.add(process)
        returncode = process.wait()
        with RUNNING_LOCK:
            RUNNING.discard(process)
    seconds = time.time() - start
    if returncode == 0 and os.path.isfile(summary):
        study.write_record(run, 0)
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
        summary = None
        if study.finished(run):
            try:
                with open(os.path.join(study.directory(run), "output",
                                       "summary.json")) as stream:
                    summary = json.load(stream)
            except (OSError, json.JSONDecodeError) as error:
                sys.stderr.write("warning: run %s: unreadable summary.json "
                                 "(%s); counted as not finished\n"
                                 % (run["name"], error))
        if summary is not None:
            row["status"] = "finished"
            values = flatten(summary)
            values.update({k: v for k, v in run["labels"].items()
                           if not isinstance(v, list)})
            for name, expression in study.derived.items():
                names = dict(vars(math))
                names.update(values)
                try:
                    values[name] = eval(expression, {"__builtins__": {}},
                                        names)
                except Exception as error:
                    # One bad expression must not cost the whole table.
                    values[name] = ""
                    sys.stderr.write("warning: derived column \"%s\" = %s, "
                                     "run %s: %s\n" % (name, expression,
                                                       run["name"], error))
            for label in run["labels"]:
                values.pop(label, None)
            row.update(values)
        else:
            row["status"] = ("unfinished"
                             if study.recorded(run) is not None
                             else "not run")
        for key in row:
            if key not in fields:
                fields.append(key)
        rows.append(row)
    os.makedirs(study.output, exist_ok=True)
    table = os.path.join(study.output, "table.csv")
    with open(table + ".part", "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(table + ".part", table)
    return table, rows


def mark_finished(study, name):
    run = next((r for r in study.runs if r["name"] == name), None)
    if run is None:
        raise StudyError("the study has no run %s" % name)
    if not os.path.isfile(os.path.join(study.directory(run), "output",
                                       "summary.json")):
        raise StudyError("run %s has no summary.json: it did not finish"
                         % name)
    study.write_record(run, 0)
    return 0


def stop_on_signal(number, frame):
    """SIGTERM and SIGHUP end a study as Ctrl-C does."""
    raise KeyboardInterrupt


def lock(study):
    """One driver per study at a time: a second one would start the same
    runs in the same folders."""
    os.makedirs(study.output, exist_ok=True)
    handle = open(os.path.join(study.output, ".lock"), "w")
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        raise StudyError("another grainfrac_study.py is working on %s"
                         % study.output)
    return handle


def run_all(study, pending, grainfrac, arguments):
    jobs = arguments.jobs or max(1, (os.cpu_count() or 1) // study.ranks)
    progress = Progress(len(pending), jobs)
    pool = concurrent.futures.ThreadPoolExecutor(jobs)
    try:
        # --rerun starts every run again, even one that left a checkpoint.
        futures = [pool.submit(execute, study, run, grainfrac,
                               arguments.mpiexec, not arguments.rerun)
                   for run in pending]
        for future in concurrent.futures.as_completed(futures):
            progress.update(*future.result())
    except KeyboardInterrupt:
        # Queued runs must not start, running ones stop; all of them count
        # as unfinished when the study starts again.
        with RUNNING_LOCK:
            INTERRUPTED.set()
            for process in RUNNING:
                process.terminate()
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def main():
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("study", help="the study file (JSON)")
    parser.add_argument("--jobs", type=int, default=0,
                        help="runs at the same time (default: the cores "
                        "divided by the study's ranks per run)")
    parser.add_argument("--grainfrac", help="path of the executable")
    parser.add_argument("--mpiexec",
                        default=os.environ.get("GRAINFRAC_MPIEXEC", "mpirun"),
                        help="command that starts an MPI run, before -np N "
                        "(default: %(default)s)")
    parser.add_argument("--print-commands", action="store_true",
                        help="print the command of every unfinished run and "
                        "stop (for a batch system)")
    parser.add_argument("--collect-only", action="store_true",
                        help="write the table from the finished runs only")
    parser.add_argument("--limit", type=int, default=-1,
                        help="run at most this many unfinished runs")
    parser.add_argument("--rerun", action="store_true",
                        help="run every combination again")
    parser.add_argument("--mark-finished", metavar="RUN",
                        help="record that RUN, started from a printed "
                        "command, has succeeded (the printed commands end "
                        "with it)")
    arguments = parser.parse_args()
    for number in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(number, stop_on_signal)
    try:
        study = Study(arguments.study)
        if arguments.mark_finished:
            return mark_finished(study, arguments.mark_finished)
        handle = lock(study)
        pending = [run for run in study.runs
                   if arguments.rerun or not study.finished(run)]
        # On stderr: with --print-commands stdout is the list of commands.
        sys.stderr.write("study %s: %d runs, %d finished before, %d to run\n"
                         % (arguments.study, len(study.runs),
                            sum(1 for run in study.runs
                                if study.finished(run)), len(pending)))
        if arguments.limit >= 0:
            pending = pending[:arguments.limit]
        if not arguments.collect_only and pending:
            grainfrac = find_grainfrac(arguments.grainfrac)
            if arguments.print_commands:
                marker = [sys.executable, os.path.abspath(__file__),
                          os.path.abspath(arguments.study), "--mark-finished"]
                for run in pending:
                    resume = not arguments.rerun and resumable(study, run)
                    study.prepare(run)
                    print("%s && %s" % (
                        " ".join(shlex.quote(a) for a in command(
                            study, run, grainfrac, arguments.mpiexec,
                            resume)),
                        " ".join(shlex.quote(a) for a in
                                 marker + [run["name"]])))
                return 0
            run_all(study, pending, grainfrac, arguments)
        table, rows = collect(study)
        handle.close()
        finished = sum(1 for row in rows if row["status"] == "finished")
        failed = sum(1 for row in rows
                     if row["status"] == "unfinished")
        print("wrote %s: %d of %d runs finished, %d unfinished" %
              (table, finished, len(rows), failed))
        if failed and not arguments.collect_only:
            return 1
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
