"""Output/Format = hdf5: solution.xdmf and cracks.xdmf index one parallel
HDF5 file per output time. Checked against facts the run fixes: the output
times are those of the VTU series; the pulled end of a bar moves by the
integral of its prescribed velocity; np=2 writes the field of np=1; the
crack surfaces are the damaged interfaces that history.csv counts; and the
.xdmf names its .h5 files relative to itself, so a moved copy opens.
Needs Debian's python3-h5py (this script runs under /usr/bin/python3)."""

import os
import shutil
import subprocess
import tempfile
import xml.etree.ElementTree as ElementTree

import h5py
import numpy

from grainfrac_testing import check, history, parameter_file, run

BAR = parameter_file("pulled_bar_weibull.prm")
LENGTH, SPEED, RISE = 0.02, 2.0, 2e-6
SETTINGS = ["Geometry/box/Lengths=%g, 0.005, 0.005" % LENGTH,
            "Geometry/box/Cells per direction=20, 5, 5",
            "End time=3e-5", "Output/Solution interval=5e-6"]
HDF5 = ["Output/Format=hdf5"]


def series(folder, stem):
    """[(time, {dataset: array})] of folder/stem.xdmf, read through the
    file names the .xdmf gives, relative to its own folder."""
    root = ElementTree.parse(os.path.join(folder, stem + ".xdmf")).getroot()
    times = []
    for grid in root.iter("Grid"):
        if grid.get("GridType") != "Uniform":
            continue
        data = {}
        for item in grid.iter("DataItem"):
            file_name, dataset = item.text.strip().split(":/")
            check_relative = os.sep not in file_name
            if not check_relative:
                raise AssertionError("absolute or nested HDF5 name " + file_name)
            with h5py.File(os.path.join(folder, file_name), "r") as h5:
                data[dataset] = numpy.array(h5[dataset])
            shape = tuple(int(n) for n in item.get("Dimensions").split())
            if data[dataset].shape != shape:
                raise AssertionError("%s: shape %s, xdmf says %s" %
                                     (dataset, data[dataset].shape, shape))
        times.append((float(grid.find("Time").get("Value")), data))
    return times


def prescribed_displacement(t):
    return SPEED * (t * t / (2 * RISE) if t < RISE else t - RISE / 2)


def by_cell(data, field):
    """{rounded cell centre: the field at its vertices}, partition-free."""
    centres = data["nodes"][data["cells"]].mean(axis=1)
    values = data[field][data["cells"]]
    return {tuple(numpy.round(c, 7)): v for c, v in zip(centres, values)}


result, vtu = run(BAR, SETTINGS)
result, one = run(BAR, SETTINGS + HDF5)
result, two = run(BAR, SETTINGS + HDF5, ranks=2)

with open(os.path.join(vtu, "solution.pvd")) as stream:
    vtu_times = [float(element.get("timestep")) for element in
                 ElementTree.parse(stream).getroot().iter("DataSet")]
solution = series(one, "solution")
# solution.pvd rounds its times to 6 digits.
check(len(solution) == len(vtu_times) and
      all(abs(t - t_vtu) <= 1e-5 * max(t, 1e-30)
          for (t, _), t_vtu in zip(solution, vtu_times)),
      "solution.xdmf has the %d output times of solution.pvd" % len(vtu_times))
check(not any(name.endswith(".vtu") or name.endswith(".pvtu")
              for name in os.listdir(one)), "no VTU file is written")

worst = 0
for t, data in solution[1:]:
    end = numpy.abs(data["nodes"][:, 0] - LENGTH) < 1e-9
    moved = data["displacement"][end, 0].mean()
    worst = max(worst, abs(moved / prescribed_displacement(t) - 1))
check(worst < 1e-4,
      "the pulled end moves by the integral of its velocity at every output "
      "time (largest relative error %.1e; limit 1e-4)" % worst)

solution_two = series(two, "solution")
check(len(solution_two) == len(solution), "np=2 writes as many times")
difference = 0
for (t, data), (_, data_two) in zip(solution, solution_two):
    cells_one, cells_two = by_cell(data, "displacement"), by_cell(data_two, "displacement")
    if set(cells_one) != set(cells_two):
        raise AssertionError("np=1 and np=2 write different cells at t=%g" % t)
    scale = max(1e-30, numpy.abs(data["displacement"]).max())
    difference = max(difference, max(numpy.abs(cells_one[c] - cells_two[c]).max()
                                     for c in cells_one) / scale)
check(difference < 1e-5,
      "np=2 writes the displacement of np=1 in one file per time (largest "
      "difference %.1e of the largest displacement; limit 1e-5)" % difference)

for folder, label in ((one, "np=1"), (two, "np=2")):
    rows = history(folder)
    for t, data in series(folder, "cracks"):
        row = min(range(len(rows["time"])), key=lambda i: abs(rows["time"][i] - t))
        # Partly damaged faces and broken ones, which history.csv counts by
        # failure mode.
        damaged = sum(rows[name][row] for name in (
            "damaged_interfaces", "tensile_cracks", "shear_cracks",
            "initial_cracks"))
        if len(data["cells"]) != damaged:
            raise AssertionError("%s, t=%g: %d crack faces, history has %d damaged"
                                 % (label, t, len(data["cells"]), damaged))
        if not (numpy.all(data["damage"] >= 0) and numpy.all(data["damage"] <= 1)
                and set(numpy.unique(data["failure_mode"])) <= {0, 1, 2, 3}):
            raise AssertionError("%s, t=%g: damage or failure mode out of range"
                                 % (label, t))
    check(len(series(folder, "cracks")) > 0,
          "%s: every cracks.xdmf time has one surface per damaged interface "
          "and crack of history.csv" % label)

moved = tempfile.mkdtemp(prefix="grainfrac_moved_", dir=os.getcwd())
copy = os.path.join(moved, "copy")
shutil.copytree(one, copy)
shutil.rmtree(one)
check(len(series(copy, "solution")) == len(vtu_times),
      "a moved copy of the output folder still reads through its .xdmf")

# ParaView itself, where it is installed (not a GrainFrac dependency).
pvbatch = shutil.which("pvbatch")
if pvbatch and shutil.which("xvfb-run"):
    script = os.path.join(moved, "open.py")
    with open(script, "w") as stream:
        stream.write(
            "import os, sys\nfrom paraview.simple import *\n"
            "from paraview import servermanager as sm\n"
            "r = OpenDataFile(sys.argv[1])\n"
            "r.UpdatePipeline(list(r.TimestepValues)[-1])\n"
            "d = sm.Fetch(r)\n"
            "while d.IsA('vtkMultiBlockDataSet'): d = d.GetBlock(0)\n"
            "print('POINTS', d.GetNumberOfPoints())\nos._exit(0)\n")
    for cwd, path in (("/", os.path.join(copy, "solution.xdmf")),
                      (copy, "./solution.xdmf")):
        opened = subprocess.run(["xvfb-run", "-a", pvbatch, script, path],
                                cwd=cwd, capture_output=True, text=True,
                                timeout=300)
        points = [line for line in opened.stdout.splitlines()
                  if line.startswith("POINTS")]
        check(points == ["POINTS %d" % len(solution[-1][1]["nodes"])],
              "ParaView opens %s from %s: %s" % (path, cwd, points))
else:
    print("note: pvbatch or xvfb-run not installed; ParaView not tried")
shutil.rmtree(moved)
