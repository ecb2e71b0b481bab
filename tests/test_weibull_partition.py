"""The Weibull strength field does not depend on the partition: the
histogram of the realised strengths, interface_strengths.csv, is identical
for np = 1 and np = 2, and its counts follow the expected ones (each bin
within 5 standard deviations of a binomial count)."""

import csv
import math
import os

from grainfrac_testing import check, run

settings = [
    "Interfaces/Law=cohesive mixed mode",
    "Interfaces/Weibull/Homogeneity index=2",
    "Interfaces/Weibull/Seed=11",
    "Geometry/box/Lengths=0.1, 0.02, 0.02",
    "Geometry/box/Cells per direction=40, 8, 8",
    "Postprocess/List of postprocessors=energy",
    "Output/Write solution=false",
    "Time stepping/Maximum number of steps=2",
]
_, serial = run(settings=settings)
_, parallel = run(settings=settings, ranks=2)
with open(os.path.join(serial, "interface_strengths.csv")) as a, \
        open(os.path.join(parallel, "interface_strengths.csv")) as b:
    one, two = a.read(), b.read()
check(one == two, "the strength histogram is identical on 1 and 2 ranks")

rows = list(csv.DictReader(one.splitlines()))
total = sum(float(r["count"]) for r in rows)
worst = 0.0
for r in rows:
    expected = float(r["expected"])
    p = expected / total
    sigma = math.sqrt(max(total * p * (1 - p), 1.0))
    worst = max(worst, abs(float(r["count"]) - expected) / sigma)
nx, ny, nz = 40, 8, 8
faces = (nx - 1) * ny * nz + nx * (ny - 1) * nz + nx * ny * (nz - 1)
check(total == faces, "one strength per interface: %d drawn, %d interfaces" % (total, faces))
check(worst < 5, "every bin within 5 sigma of the Weibull law (largest %.2f)" % worst)
