"""The `compression test' postprocessor on the structured prism of
parameter_files/uniaxial_compression.prm (vertex perturbation 0), loaded
quasi-statically in its elastic range. The 16 grains and 15 interfaces along
the axis act in series, so the slope of axial_stress against axial_strain
(mean platen displacement over the length) must be

    E_eff = E / (1 + (n - 1) / (n k)),  n = 16 grains, k_t = k E / h, k = 20,

within 0.5 %, and compressive_strength must be the running peak of the
stress."""

from grainfrac_testing import check, history, parameter_file, run

E, n, k = 60e9, 16, 20.0
expected = E / (1 + (n - 1) / (n * k))
_, output = run(parameter_file("uniaxial_compression.prm"), [
    "Geometry/box/Vertex perturbation=0",
    "End time=1e-3",
    "Output/Write solution=false",
])
h = history(output)
points = [(e, s) for e, s in zip(h["axial_strain"], h["axial_stress"])
          if 5e-4 < e < 2.5e-3]
mean_e = sum(p[0] for p in points) / len(points)
mean_s = sum(p[1] for p in points) / len(points)
slope = sum((e - mean_e) * (s - mean_s) for e, s in points) / \
    sum((e - mean_e) ** 2 for e, _ in points)
check(len(points) > 20 and abs(slope / expected - 1) < 0.005,
      "stress-strain slope %.3f GPa, grains and interfaces in series %.3f GPa "
      "(%+.2f %%)" % (slope / 1e9, expected / 1e9, 100 * (slope / expected - 1)))
running = 0.0
worst = 0.0
for s, strength in zip(h["axial_stress"], h["compressive_strength"]):
    running = max(running, s)
    worst = max(worst, abs(strength - running))
check(worst <= 1e-10 * running and h["damaged_interfaces"][-1] == 0 and
      h["tensile_cracks"][-1] + h["shear_cracks"][-1] == 0,
      "compressive_strength is the running peak (%.3e Pa), and the run stayed "
      "elastic" % running)
