"""Helpers shared by GrainFrac's whole-run tests: run the executable, read
history.csv and summary.json, and assert with a message that says what
physical fact failed."""

import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

GRAINFRAC = os.environ.get("GRAINFRAC", "grainfrac")
MPIEXEC = os.environ.get("GRAINFRAC_MPIEXEC", "mpirun")
PARAMETER_FILES = os.environ.get("GRAINFRAC_PARAMETER_FILES", "")


def parameter_file(name):
    return os.path.join(PARAMETER_FILES, name)


def run(parameter_file=None, settings=(), ranks=1, expect_success=True):
    """Runs grainfrac in a fresh output folder; returns (result, folder).

    settings: iterable of "Section/Entry=value" strings passed as --set."""
    folder = tempfile.mkdtemp(prefix="grainfrac_test_", dir=os.getcwd())
    output = os.path.join(folder, "output")
    command = [GRAINFRAC]
    if ranks > 1:
        command = [MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np",
                   str(ranks), GRAINFRAC]
    for setting in list(settings) + ["Output directory=" + output]:
        command += ["--set", setting]
    if parameter_file is not None:
        command.append(parameter_file)
    # Below ctest's TIMEOUT (600 s), so that a hang is reported here.
    result = subprocess.run(command, capture_output=True, text=True,
                            cwd=folder, timeout=500)
    if expect_success and result.returncode != 0:
        print(result.stdout)
        print(result.stderr)
        fail("grainfrac exited with %d: %s" % (result.returncode, " ".join(command)))
    return result, output


def history(output):
    """history.csv as a dict of column name -> list of floats."""
    with open(os.path.join(output, "history.csv")) as stream:
        rows = list(csv.DictReader(stream))
    return {name: [float(row[name]) for row in rows] for name in rows[0]}


def summary(output):
    with open(os.path.join(output, "summary.json")) as stream:
        return json.load(stream)


def pre_stress(output):
    """pre_stress.json: the report of the static solve of Pre-stress."""
    with open(os.path.join(output, "pre_stress.json")) as stream:
        return json.load(stream)


def fail(message):
    print("FAILED: " + message)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)
    print("ok: " + message)


# Two-sided 95 % quantiles of Student's t by degrees of freedom.
T_95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447,
        7: 2.365, 8: 2.306, 9: 2.262}


def confidence_interval_95(values):
    """Half-width of the 95 % confidence interval of the mean of a few
    values (Student's t)."""
    return T_95[len(values) - 1] * statistics.stdev(values) / \
        math.sqrt(len(values))


def relative_difference(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


def peak_time(times, values):
    """Time of the largest value, refined by a parabola through the three
    samples around it (the history is sampled once per step)."""
    i = max(range(len(values)), key=lambda k: values[k])
    if 0 < i < len(values) - 1:
        y0, y1, y2 = values[i - 1], values[i], values[i + 1]
        denominator = y0 - 2 * y1 + y2
        if denominator != 0:
            shift = 0.5 * (y0 - y2) / denominator
            dt = 0.5 * (times[i + 1] - times[i - 1])
            return times[i] + shift * dt, y1 - 0.25 * (y0 - y2) * shift
    return times[i], values[i]


def pulse_centroid(times, values):
    """Centroid sum t v / sum v of a pulse: in a linear, lossless,
    dispersive medium it travels at the zero-frequency group velocity."""
    return sum(t * v for t, v in zip(times, values)) / sum(values)


def all_finite(columns):
    return all(math.isfinite(v) for values in columns.values() for v in values)


def new_crack_centroid(h, row, axis):
    """Centroid along axis ("x", "y" or "z") of the interfaces that broke
    between history row `row - 1` and `row`, from crack_area and
    crack_centroid_*: (A_1 c_1 - A_0 c_0) / (A_1 - A_0)."""
    area, centre = h["crack_area"], h["crack_centroid_" + axis]
    before = (area[row - 1], centre[row - 1]) if row > 0 else (0.0, 0.0)
    new_area = area[row] - before[0]
    return (area[row] * centre[row] - before[0] * before[1]) / new_area
