#!/usr/bin/env python3
"""Mutates GrainFrac parameter files, and optionally runs grainfrac on them.

"No input crashes it": whatever a parameter file says, grainfrac either runs
(exit code 0) or ends with one line `grainfrac: error: ...` and exit code 1.
This script makes broken copies of ParameterHandler .prm files to check that.

Each mutated file comes from one base file and 1 to --max-mutations
mutations, each one of:

  value mutations of one `set` entry (of one element of a list, or of the
  whole value): negative, zero, huge (1e300), NaN, nan, inf, -inf, empty,
  wrong-length list (an element added to or dropped from a `,` or `;` list;
  a scalar gets a second element), garbage text;
  structural mutations: a line removed, the file truncated at a random byte,
  a stray `end` inserted, a `subsection` line duplicated.

File i of a campaign (0-based) mutates base file i % len(BASES) with
random.Random(seed + i), so a campaign is reproducible from its seed, and
file i is the same whatever --count is.

Generate only:

  mutate_parameters.py --seed 1 --count 100 --output-dir fuzz BASE.prm...

writes fuzz/mutant_00000.prm ... and fuzz/mutations.tsv (file, base,
description).

Generate and run:

  mutate_parameters.py --run build/grainfrac --jobs 2 --timeout 60 \\
      --seed 1 --count 100 --output-dir fuzz BASE.prm...

runs `BINARY --set "Output directory=<fresh temporary folder>" FILE` for
each mutated file (in a fresh temporary working folder, which is removed
afterwards) and classifies the result:

  OK     exit code 0;
  CLEAN  exit code 1 and stderr exactly one non-empty line without
         `Stacktrace', `An error occurred', `terminate called', `Aborted',
         `Segmentation', `what()' or `exception';
  BAD    anything else: a signal (negative return code), another exit
         code, several lines on stderr, trace text, or no end within
         --timeout seconds.

It prints one line per BAD case (the outcome, the mutations and the path
of the mutated file, which is kept together with NAME.stderr), then
`OK a, CLEAN b, BAD c` and a last line `N passed, M failed` (passed = OK or
CLEAN), and exits with 1 if any case is BAD. The files of OK and CLEAN
cases are deleted unless --keep; results.tsv in the output folder lists
every case with its outcome and the first line of its stderr.

Timeouts: a mutation may legitimately ask for a long run (remove the
`Maximum number of steps` line and raise Young's modulus to 1e13, the
largest it accepts, in the same file: the stable step shrinks 13 times). Base files should therefore
be short both by `Maximum number of steps` and by `End time`, and put these
entries first so that truncation keeps them; the default --timeout of 60 s
is far above the fraction of a second such a base file takes, so a timeout
is reported as BAD (a hang, or a run of the length the mutated input asked
for: look at the file to tell which).

Python 3 standard library only.
"""

import argparse
import concurrent.futures
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile

VALUE_KINDS = ["negative", "zero", "huge", "NaN", "nan", "inf", "-inf",
               "empty", "wrong-length list", "garbage"]
STRUCTURE_KINDS = ["remove line", "truncate", "stray end",
                   "duplicate subsection"]
KINDS = VALUE_KINDS + STRUCTURE_KINDS

SPECIAL_VALUES = {"zero": "0", "huge": "1e300", "NaN": "NaN", "nan": "nan",
                  "inf": "inf", "-inf": "-inf", "empty": ""}

GARBAGE = ["x7q", "1e", "1e+", "--1", "3.14.15", "1,,2", "0x1p3", ";;", "((",
           "sin(", "1/0", "true", "%s%n%x", "e\u0301\u00e9", "NULL", "-",
           "1e-400", "1e400", "99999999999999999999", "2147483648", "-0",
           "a" * 3000, "\\", "{}", "$x", "1 2 3", ":", "=", "0.5 = 1",
           "subsection", "end", "set", "nan; nan; nan", "x: 1, 2, 3",
           "0-0: 5", "0, 0, 0, 1, 1", "velocity", "box"]

TRACE_MARKERS = ["Stacktrace", "An error occurred", "terminate called",
                 "Aborted", "Segmentation", "what()", "exception"]

SET_LINE = re.compile(r"^(\s*set\s+)([^=]*?)(\s*=\s*)(.*?)(\s*)$")
SUBSECTION_LINE = re.compile(r"^\s*subsection\s+(.*?)\s*$")
END_LINE = re.compile(r"^\s*end\s*$")


def _strip_comment(line):
    return line.split("#", 1)[0]


def _path_of_line(lines, index):
    """The subsection path (list) in effect at lines[index]."""
    path = []
    for line in lines[:index]:
        text = _strip_comment(line)
        match = SUBSECTION_LINE.match(text)
        if match:
            path.append(match.group(1))
        elif END_LINE.match(text) and path:
            path.pop()
    return path


def _split_list(value):
    """(separator, elements) of a `;' or `,' list, or (None, [value])."""
    for separator in (";", ","):
        if separator in value:
            return separator, [part.strip() for part in value.split(separator)]
    return None, [value]


def _mutate_value(rng, kind, value):
    """Returns (new value, what was done)."""
    separator, elements = _split_list(value)
    if kind == "wrong-length list":
        if separator is None:
            return value + ", " + value, "scalar made a 2-element list"
        if len(elements) > 1 and rng.random() < 0.5:
            drop = rng.randrange(len(elements))
            del elements[drop]
            return (separator + " ").join(elements), \
                "element %d dropped" % drop
        add = rng.randrange(len(elements) + 1)
        elements.insert(add, rng.choice(elements) or "1")
        return (separator + " ").join(elements), "element added at %d" % add

    def replacement(old):
        if kind == "negative":
            return "-" + old.lstrip("+-") if old.strip() else "-1"
        if kind == "garbage":
            return rng.choice(GARBAGE)
        return SPECIAL_VALUES[kind]

    if separator is not None and rng.random() < 0.6:
        where = rng.randrange(len(elements))
        elements[where] = replacement(elements[where])
        return (separator + " ").join(elements), \
            "%s in element %d" % (kind, where)
    return replacement(value), kind


def mutate(text, rng, max_mutations=2):
    """Returns (mutated text, list of descriptions)."""
    lines = text.split("\n")
    descriptions = []
    truncate = False
    n_mutations = rng.randint(1, max(1, max_mutations))
    for _ in range(n_mutations):
        set_lines = [i for i, line in enumerate(lines)
                     if SET_LINE.match(_strip_comment(line))]
        subsection_lines = [i for i, line in enumerate(lines)
                            if SUBSECTION_LINE.match(_strip_comment(line))]
        content_lines = [i for i, line in enumerate(lines)
                         if _strip_comment(line).strip()]
        kinds = [k for k in KINDS
                 if not (k in VALUE_KINDS and not set_lines)
                 and not (k == "duplicate subsection" and not subsection_lines)
                 and not (k == "remove line" and not content_lines)
                 and not (k == "truncate" and truncate)]
        kind = rng.choice(kinds)
        if kind in VALUE_KINDS:
            i = rng.choice(set_lines)
            match = SET_LINE.match(_strip_comment(lines[i]))
            head, entry, equals, value, _ = match.groups()
            new_value, what = _mutate_value(rng, kind, value)
            lines[i] = head + entry + equals + new_value
            shown = new_value if len(new_value) <= 60 else \
                new_value[:20] + "...(%d chars)" % len(new_value)
            descriptions.append("%s: `%s' -> `%s' (%s)" % (
                "/".join(_path_of_line(lines, i) + [entry]), value, shown,
                what))
        elif kind == "remove line":
            i = rng.choice(content_lines)
            descriptions.append("line %d removed: `%s'" % (i + 1,
                                                           lines[i].strip()))
            del lines[i]
        elif kind == "stray end":
            i = rng.randrange(len(lines) + 1)
            lines.insert(i, "end")
            descriptions.append("stray `end' inserted as line %d" % (i + 1))
        elif kind == "duplicate subsection":
            i = rng.choice(subsection_lines)
            lines.insert(i + 1, lines[i])
            descriptions.append("line %d `%s' duplicated" % (
                i + 1, lines[i].strip()))
        else:
            truncate = True
    result = "\n".join(lines)
    if truncate:
        data = result.encode("utf-8")
        cut = rng.randrange(len(data)) if data else 0
        result = data[:cut].decode("utf-8", errors="ignore")
        descriptions.append("truncated at byte %d of %d" % (cut, len(data)))
    return result, descriptions


def generate(bases, seed, count, output_dir, max_mutations):
    """Writes the mutated files; returns a list of (path, base, descriptions)."""
    texts = []
    for base in bases:
        with open(base, encoding="utf-8") as stream:
            texts.append(stream.read())
    os.makedirs(output_dir, exist_ok=True)
    cases = []
    for index in range(count):
        b = index % len(bases)
        rng = random.Random(seed + index)
        text, descriptions = mutate(texts[b], rng, max_mutations)
        path = os.path.join(output_dir, "mutant_%05d.prm" % index)
        with open(path, "w", encoding="utf-8") as stream:
            stream.write(text)
        cases.append((path, bases[b], descriptions))
    with open(os.path.join(output_dir, "mutations.tsv"), "w",
              encoding="utf-8") as stream:
        for path, base, descriptions in cases:
            stream.write("%s\t%s\t%s\n" % (os.path.basename(path), base,
                                            "; ".join(descriptions)))
    return cases


def classify(returncode, stderr, timed_out):
    """("OK" | "CLEAN" | "BAD", reason)."""
    if timed_out:
        return "BAD", "timeout"
    if returncode == 0:
        return "OK", ""
    if returncode < 0:
        return "BAD", "signal %d" % -returncode
    if returncode != 1:
        return "BAD", "exit code %d" % returncode
    lines = stderr.strip("\n").split("\n")
    if len(lines) != 1 or not lines[0].strip():
        return "BAD", "%d lines on stderr" % len(
            [line for line in lines if line.strip()])
    for marker in TRACE_MARKERS:
        if marker in lines[0]:
            return "BAD", "`%s' on stderr" % marker
    return "CLEAN", ""


def run_one(binary, path, timeout):
    """Runs binary on path; returns (outcome, reason, returncode, stderr)."""
    work = tempfile.mkdtemp(prefix="grainfrac_fuzz_")
    try:
        command = [binary, "--set",
                   "Output directory=" + os.path.join(work, "output"),
                   os.path.abspath(path)]
        try:
            process = subprocess.Popen(command, cwd=work,
                                       stdout=subprocess.DEVNULL,
                                       stderr=subprocess.PIPE,
                                       start_new_session=True)
        except OSError as error:
            return "BAD", "cannot start: %s" % error, None, ""
        timed_out = False
        try:
            _, stderr = process.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            timed_out = True
            # The whole session: BINARY may be a wrapper (mpirun, a script).
            try:
                os.killpg(process.pid, signal.SIGKILL)
            except OSError:
                process.kill()
            _, stderr = process.communicate()
        stderr = stderr.decode("utf-8", errors="replace")
        outcome, reason = classify(process.returncode, stderr, timed_out)
        return outcome, reason, process.returncode, stderr
    finally:
        shutil.rmtree(work, ignore_errors=True)


def run_campaign(binary, cases, jobs, timeout, output_dir, keep):
    """Runs every case; prints the BAD ones and the summary; returns the
    counts {"OK": a, "CLEAN": b, "BAD": c}."""
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) \
            as pool:
        results = list(pool.map(lambda case: run_one(binary, case[0], timeout),
                                cases))
    counts = {"OK": 0, "CLEAN": 0, "BAD": 0}
    with open(os.path.join(output_dir, "results.tsv"), "w",
              encoding="utf-8") as table:
        for (path, base, descriptions), result in zip(cases, results):
            outcome, reason, returncode, stderr = result
            counts[outcome] += 1
            first_line = stderr.strip().split("\n")[0] if stderr.strip() else ""
            table.write("%s\t%s\t%s\t%s\t%s\t%s\n" % (
                os.path.basename(path), outcome, reason, returncode,
                "; ".join(descriptions), first_line[:300]))
            if outcome == "BAD":
                with open(path + ".stderr", "w", encoding="utf-8") as stream:
                    stream.write(stderr)
                print("BAD (%s): %s [base %s]: %s" % (
                    reason, "; ".join(descriptions), os.path.basename(base),
                    path))
            elif not keep:
                os.remove(path)
    print("OK %d, CLEAN %d, BAD %d" % (counts["OK"], counts["CLEAN"],
                                       counts["BAD"]))
    print("%d passed, %d failed" % (counts["OK"] + counts["CLEAN"],
                                    counts["BAD"]))
    sys.stdout.flush()
    return counts


def main(arguments=None):
    parser = argparse.ArgumentParser(
        description="Write mutated copies of GrainFrac .prm files and "
        "optionally check that grainfrac ends cleanly on each.",
        epilog="See the module docstring for the mutations and outcomes.")
    parser.add_argument("bases", nargs="+", metavar="BASE.prm",
                        help="base parameter files (used in turn)")
    parser.add_argument("--seed", type=int, default=1,
                        help="file i uses random.Random(seed + i) (default 1)")
    parser.add_argument("--count", type=int, default=100,
                        help="number of mutated files (default 100)")
    parser.add_argument("--output-dir", default="mutated_parameters",
                        help="folder for the mutated files")
    parser.add_argument("--max-mutations", type=int, default=2,
                        help="at most this many mutations per file "
                        "(default 2)")
    parser.add_argument("--run", metavar="BINARY",
                        help="run BINARY on each file and classify the "
                        "outcome")
    parser.add_argument("--timeout", type=float, default=60,
                        help="seconds per run before it counts as a hang "
                        "(default 60)")
    parser.add_argument("--jobs", type=int, default=1,
                        help="runs in parallel (default 1)")
    parser.add_argument("--keep", action="store_true",
                        help="keep the files of OK and CLEAN cases too")
    options = parser.parse_args(arguments)
    if options.count < 0 or options.max_mutations < 1:
        parser.error("--count must be >= 0 and --max-mutations >= 1")

    cases = generate(options.bases, options.seed, options.count,
                     options.output_dir, options.max_mutations)
    if options.run is None:
        print("wrote %d mutated files to %s (list in mutations.tsv)" % (
            len(cases), options.output_dir))
        return 0
    counts = run_campaign(options.run, cases, options.jobs, options.timeout,
                          options.output_dir, options.keep)
    return 1 if counts["BAD"] else 0


if __name__ == "__main__":
    sys.exit(main())
