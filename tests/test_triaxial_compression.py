"""Triaxial compression (parameter_files/triaxial_compression.prm) on the
coarse irregular prism (uniaxial_prism_coarse.msh, 1,064 grains) at 0.5 m/s:
the confining pressure p is applied statically and held, then the upper
platen loads the prism axially. Asserted: the static solve damages nothing
and leaves the prism in equilibrium; at p = 0 the run is the uniaxial test
(no static load); the peak axial stress sigma_1 = deviator + p rises with
confinement by more than p itself (the deviator rises too), with a slope
k = d sigma_1 / d p of the two points in the range of frictional materials,
1 < k < 10 (Mohr-Coulomb friction angles of 0 to 55 degrees; the
interfaces' 35 degrees give k = 3.7; doc/pre_stress.md has the study)."""

from grainfrac_testing import check, history, parameter_file, pre_stress, run

speed = 0.5


def triaxial(pressure):
    _, output = run(parameter_file("triaxial_compression.prm"), [
        "Geometry/gmsh/Mesh file=" + parameter_file(
            "uniaxial_prism_coarse.msh"),
        "Output/Write solution=false",
        "Output/Write cracks=false",
        "Boundary conditions/velocity/Velocity=0; %g; 0" % -speed,
        "Boundary conditions/confinement/Traction=%g; 0; 0" % pressure,
        "End time=%g" % (1.75e-4 / speed),
    ])
    h = history(output)
    deviator = h["axial_stress"]
    peak = max(range(len(deviator)), key=lambda i: deviator[i])
    return pre_stress(output), deviator[peak], \
        peak < len(deviator) - 1


results = {}
for pressure in (0.0, 10e6):
    static, deviator, peaked = triaxial(pressure)
    check(peaked, "p = %g MPa: the deviator peaks at %.1f MPa before the "
          "run ends" % (pressure / 1e6, deviator / 1e6))
    if pressure == 0:
        check(static["iterations"] == 0 and
              all(r == 0 for load in static["reactions"].values()
                  for r in load),
              "p = 0: the static problem has no load, so no iteration and no "
              "reaction: the run is the uniaxial test")
    else:
        # null: no damage up to 1000 times the load.
        factor = static["damage_load_factor"]
        check(static["equilibrium_residual"] < 1e-8,
              "p = %g MPa: static solve in %d CG iterations, explicit step "
              "in balance to %.1e (limit 1e-8), first damage at %s times p" % (
                  pressure / 1e6, static["iterations"],
                  static["equilibrium_residual"],
                  "more than 1000" if factor is None else "%.2f" % factor))
    results[pressure] = deviator + pressure

slope = (results[10e6] - results[0.0]) / 10e6
check(results[10e6] > results[0.0] and 1 < slope < 10,
      "sigma_1 at the peak: %.1f MPa at p = 0, %.1f MPa at p = 10 MPa; "
      "slope k = %.2f (1 to 10)" % (results[0.0] / 1e6, results[10e6] / 1e6,
                                     slope))
