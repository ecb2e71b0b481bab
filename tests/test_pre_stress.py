"""The static problem of Pre-stress (Trilinos CG + ML AMG), against exact
solutions and the explicit run that starts from it.

1. A cube of 6^3 one-cell grains on rollers (x = 0, y = 0, z = 0) under a
   confining pressure p on its other faces: every stress component of every
   grain is -p (normal) or 0 (shear) to 1e-8 p, on 1 and 2 ranks, and the
   rollers carry p times the face area. The discrete field is exactly
   uniform (affine in every cell, the interfaces closed by p / k_n), so
   only the solver's tolerance (1e-12) separates it from the solution.
2. A bar of N one-cell grains along x with a prescribed end displacement u
   (`displacement' load) on rollers: the reaction is the series stiffness
   of the grains and the N - 1 interface layers, F = A u / (L / E +
   (N - 1) / k_t), to 1e-8, on 1 and 2 ranks.
3. Equilibrium that holds: Voronoi grains of many cells, the mixed-mode law
   with k_penalty = 3 k_t (so that the solve repeats until no interface
   point changes between tension and compression), on a roller under
   confining pressure, which leaves two translations and a rotation free
   (held at three nodes in the static solve only). With the pressure held
   and nothing else applied, the kinetic energy of 1,000 explicit steps
   stays below 1e-6 of the strain energy, on 2 ranks; the range of the
   static cell stresses (smallest and largest of each component) of 1 and 2
   ranks agrees to 1e-7 of p.
"""

from grainfrac_testing import check, history, pre_stress, run

p = 20e6
cube = [
    "Geometry/Model=box",
    "Geometry/box/Lengths=0.01, 0.01, 0.01",
    "Geometry/box/Cells per direction=6, 6, 6",
    "Interfaces/Law=cohesive mixed mode",
    "Pre-stress/Enabled=true",
    "Pre-stress/Active loads=roller, confinement: traction",
    "Pre-stress/Solver tolerance=1e-12",
    "Boundary conditions/Active loads=",
    "Boundary conditions/roller/Boundary ids=0, 2, 4",
    "Boundary conditions/confinement/Boundary ids=1, 3, 5",
    "Boundary conditions/confinement/Type=pressure",
    "Boundary conditions/confinement/Traction=%g; 0; 0" % p,
    "Output/Write solution=false",
    "Postprocess/List of postprocessors=energy",
    "Time stepping/Maximum number of steps=10",
    "End time=1",
]
for ranks in (1, 2):
    _, output = run(settings=cube, ranks=ranks)
    s = pre_stress(output)
    low, high = s["cell_stress_min"], s["cell_stress_max"]
    error = max(max(abs(v - (-p if i < 3 else 0)) for v in (low[i], high[i]))
                for i in range(6))
    check(error <= 1e-8 * p,
          "cube under %g MPa, %d rank(s): every grain's stress is -p I to "
          "%.1e p (CG + AMG: %d iterations, relative residual %.1e)" % (
              p / 1e6, ranks, error / p, s["iterations"], s["solver_residual"]))
    reaction = s["reactions"]["roller"]
    area = 0.01 * 0.01
    check(all(abs(r - p * area) <= 1e-8 * p * area for r in reaction),
          "cube, %d rank(s): the rollers carry p A = %.1f N in x, y, z "
          "(%s)" % (ranks, p * area, ", ".join("%.9g" % r for r in reaction)))

E, length, width, cells, k_t, u = 60e9, 0.02, 0.005, 8, 4e15, 1e-6
bar = [
    "Grains/Young's modulus=%g" % E,
    "Grains/Poisson's ratio=0.25",
    "Interfaces/Normal stiffness=%g" % k_t,
    "Geometry/Model=box",
    "Geometry/box/Lengths=%g, %g, %g" % (length, width, width),
    "Geometry/box/Cells per direction=%d, 2, 2" % cells,
    "Pre-stress/Enabled=true",
    "Pre-stress/Active loads=roller, end: displacement",
    "Pre-stress/Solver tolerance=1e-12",
    "Boundary conditions/Active loads=",
    "Boundary conditions/roller/Boundary ids=0, 2, 4",
    "Boundary conditions/end/Boundary ids=1",
    "Boundary conditions/end/Components=x",
    "Boundary conditions/end/Displacement=%g; 0; 0" % u,
    "Output/Write solution=false",
    "Postprocess/List of postprocessors=energy",
    "Time stepping/Maximum number of steps=10",
    "End time=1",
]
expected = width * width * u / (length / E + (cells - 1) / k_t)
for ranks in (1, 2):
    _, output = run(settings=bar, ranks=ranks)
    force = pre_stress(output)["reactions"]["end"][0]
    check(abs(force - expected) <= 1e-8 * expected,
          "bar of %d grains pulled by %g m, %d rank(s): reaction %.9g N, "
          "series stiffness of grains and %d interfaces %.9g N" % (
              cells, u, ranks, force, cells - 1, expected))

granite = [
    "Geometry/Model=box",
    "Geometry/box/Lengths=0.01, 0.02, 0.01",
    "Geometry/box/Cells per direction=8, 16, 8",
    "Grains/Grain model=voronoi",
    "Grains/Mean grain size=0.004",
    "Grains/Phase volume fractions=0.7, 0.3",
    "Grains/Young's modulus=70e9, 95e9",
    "Grains/Poisson's ratio=0.28, 0.08",
    "Grains/Density=2600, 2650",
    "Interfaces/Law=cohesive mixed mode",
    "Interfaces/Penalty factor=3",
    "Pre-stress/Enabled=true",
    "Pre-stress/Active loads=roller, confinement: traction",
    "Boundary conditions/Active loads=",
    "Boundary conditions/roller/Boundary ids=2",
    "Boundary conditions/confinement/Boundary ids=0, 1, 3, 4, 5",
    "Boundary conditions/confinement/Type=pressure",
    "Boundary conditions/confinement/Traction=1e6; 0; 0",
    "Output/Write solution=false",
    "Output/History interval=0",
    "Postprocess/List of postprocessors=energy",
    "Time stepping/Maximum number of steps=1000",
    "End time=1",
]
stresses = []
for ranks in (1, 2):
    _, output = run(settings=granite, ranks=ranks)
    s = pre_stress(output)
    stresses.append(s["cell_stress_min"] + s["cell_stress_max"])
    check(s["solves"] > 1 and s["free_rigid_motions"] == 3,
          "Voronoi grains, %d rank(s): %d solves until no interface point "
          "changed side, %d iterations in the last; 3 free rigid motions "
          "held in the static solve" % (ranks, s["solves"], s["iterations"]))
h = history(output)
strain = [a + b for a, b in zip(h["grain_strain_energy"], h["interface_energy"])]
ratio = max(k / e for k, e in zip(h["kinetic_energy"], strain))
check(len(h["time"]) >= 1000 and ratio < 1e-6,
      "held confinement on 2 ranks: over %d steps the kinetic energy stays "
      "below %.1e of the strain energy (limit 1e-6)" % (len(h["time"]) - 1,
                                                      ratio))
difference = max(abs(a - b) for a, b in zip(*stresses))
check(difference <= 1e-7 * 1e6,
      "the static cell stresses of 1 and 2 ranks agree to %.1e of p"
      % (difference / 1e6))
