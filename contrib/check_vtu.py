"""Sanity-check the VTK output of a GrainFrac run.

Usage:

    /usr/bin/python3 contrib/check_vtu.py OUTPUT_DIR

Reads every .pvtu file listed in OUTPUT_DIR/solution.pvd and checks that it
can be read, that it holds the arrays GrainFrac always writes, and that no
array contains NaN (or infinite) values. Prints cell/point counts and the
range of |displacement| for each time. Exit status: 0 if everything is fine,
1 if any check failed, 2 for usage errors.
"""

import argparse
import os
import sys
import xml.etree.ElementTree as ElementTree

import numpy
import vtk
from vtkmodules.util.numpy_support import vtk_to_numpy

# Array name -> required number of components.
EXPECTED_ARRAYS = {
    "displacement": 3,
    "velocity": 3,
    "von_mises_stress": 1,
    "phase": 1,
    "grain_id": 1,
    "mpi_rank": 1,
}


def parse_arguments():
    parser = argparse.ArgumentParser(
        description="Check the .pvtu files of a GrainFrac run.")
    parser.add_argument("output_dir",
                        help="directory containing solution.pvd")
    return parser.parse_args()


def read_collection(pvd_path):
    """Return [(time, absolute path)] of the data sets listed in a .pvd."""
    root = ElementTree.parse(pvd_path).getroot()
    directory = os.path.dirname(os.path.abspath(pvd_path))
    entries = []
    for data_set in root.iter("DataSet"):
        name = data_set.get("file")
        time = float(data_set.get("timestep", "nan"))
        # File names in a .pvd are relative to the .pvd itself.
        entries.append((time, os.path.join(directory, name)))
    return entries


def find_array(grid, name):
    """Look NAME up in point data first, then cell data.

    Which one deal.II uses depends on how the field was added to DataOut,
    so both are accepted.
    """
    for association, data in (("point", grid.GetPointData()),
                              ("cell", grid.GetCellData())):
        array = data.GetArray(name)
        if array is not None:
            return association, array
    return None, None


def non_finite_arrays(grid):
    """Names of all point/cell arrays (and the points) with NaN or Inf."""
    bad = []
    if grid.GetPoints() is not None:
        points = vtk_to_numpy(grid.GetPoints().GetData())
        if not numpy.isfinite(points).all():
            bad.append("points")
    for association, data in (("point", grid.GetPointData()),
                              ("cell", grid.GetCellData())):
        for i in range(data.GetNumberOfArrays()):
            array = data.GetArray(i)
            # GetArray returns None for non-numeric (e.g. string) arrays.
            if array is None:
                continue
            values = vtk_to_numpy(array)
            if values.dtype.kind == "f" and not numpy.isfinite(values).all():
                count = int(values.size - numpy.isfinite(values).sum())
                bad.append("%s array %s (%d non-finite values)"
                           % (association, array.GetName(), count))
    return bad


def vtk_errors(log):
    """Split output-window text into one-line error messages.

    Each VTK error arrives as "ERROR: In FILE, line N" followed by the
    message on the next line(s); only the message itself is of interest.
    """
    messages = []
    for block in log.split("ERROR: ")[1:]:
        lines = [line.strip() for line in block.strip().splitlines()]
        # Drop the source location line, keep the text after it.
        text = " ".join(lines[1:]) if len(lines) > 1 else lines[0]
        messages.append(text)
    return messages


def check_file(path, errors_window):
    """Check one .pvtu; return (problems, grid or None)."""
    problems = []
    if not os.path.isfile(path):
        return ["file does not exist"], None

    # VTK readers report most failures (missing or corrupt .vtu pieces,
    # bad XML) through the output window instead of a return value. The
    # window only accumulates text, so look at what this read added.
    log_start = len(errors_window.GetOutput())
    reader = vtk.vtkXMLPUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    log = errors_window.GetOutput()[log_start:]
    problems.extend("VTK: " + message for message in vtk_errors(log))

    grid = reader.GetOutput()
    if grid is None or grid.GetNumberOfCells() == 0:
        problems.append("no cells were read")
        return problems, None

    for name, components in EXPECTED_ARRAYS.items():
        association, array = find_array(grid, name)
        if array is None:
            problems.append("array '%s' is missing" % name)
        elif array.GetNumberOfComponents() != components:
            problems.append("array '%s' has %d components, expected %d"
                            % (name, array.GetNumberOfComponents(),
                               components))

    for what in non_finite_arrays(grid):
        problems.append("NaN/Inf in %s" % what)
    return problems, grid


def main():
    args = parse_arguments()
    pvd = os.path.join(args.output_dir, "solution.pvd")
    if not os.path.isfile(pvd):
        sys.stderr.write("error: %s does not exist\n" % pvd)
        return 2

    try:
        entries = read_collection(pvd)
    except ElementTree.ParseError as error:
        print("FAILED: cannot parse %s: %s" % (pvd, error))
        return 1
    if not entries:
        print("FAILED: %s lists no data sets" % pvd)
        return 1

    # Collect VTK's error messages instead of letting them go to stderr
    # unattributed, so that each can be reported with its file.
    errors_window = vtk.vtkStringOutputWindow()
    vtk.vtkOutputWindow.SetInstance(errors_window)
    # VTK >= 9 also echoes every error through vtkLogger to stderr; those
    # copies would duplicate the per-file report below.
    if hasattr(vtk, "vtkLogger"):
        vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)

    failures = 0
    header = "%-14s %-22s %8s %8s %13s %13s" % (
        "time [s]", "file", "cells", "points", "min |u| [m]", "max |u| [m]")
    print(header)
    print("-" * len(header))
    for time, path in entries:
        problems, grid = check_file(path, errors_window)
        name = os.path.basename(path)
        if grid is not None:
            _, displacement = find_array(grid, "displacement")
            if displacement is not None:
                magnitude = numpy.linalg.norm(
                    vtk_to_numpy(displacement).reshape(
                        -1, displacement.GetNumberOfComponents()), axis=1)
                u_range = "%13.6e %13.6e" % (magnitude.min(),
                                              magnitude.max())
            else:
                u_range = "%13s %13s" % ("-", "-")
            print("%-14.6e %-22s %8d %8d %s"
                  % (time, name, grid.GetNumberOfCells(),
                     grid.GetNumberOfPoints(), u_range))
        else:
            print("%-14.6e %-22s %8s %8s" % (time, name, "-", "-"))
        for problem in problems:
            print("    ERROR: %s" % problem)
        if problems:
            failures += 1

    print()
    if failures:
        print("FAILED: %d of %d files have problems (see ERROR lines above)"
              % (failures, len(entries)))
        return 1
    print("OK: %d files read, all expected arrays present, no NaN/Inf"
          % len(entries))
    return 0


if __name__ == "__main__":
    sys.exit(main())
