"""Uniaxial compression (METHOD 5.4) of an irregular prism, as issue 4 asks:
the UCS over the Brazilian tensile strength with the same interfaces
(t_c = 10 MPa, c_c = 30 MPa, phi = 35 degrees, G_I = 5, G_II = 25 J/m^2)
between 5 and 25. The prism is parameter_files/uniaxial_compression_
irregular.prm on its coarse mesh (uniaxial_prism_coarse.msh, 1,064 grains,
against 3,072 in the file), the Brazilian disc parameter_files/
brazilian_disc.prm with those interfaces, as in run/brazilian_disc.
Asserted too: the stress softens after the peak (falls below half the
UCS), the UCS changes by less than 5 % when the platen speed is halved
(quasi-static), and the crack counts the compression test reports at the
peak are those of the history row of the peak."""

from grainfrac_testing import check, history, parameter_file, run, summary

interfaces = [
    "Interfaces/cohesive mixed mode/Mode I fracture energy=5",
    "Interfaces/cohesive mixed mode/Mode II fracture energy=25",
    "Output/Write solution=false",
]
_, output = run(parameter_file("brazilian_disc.prm"), interfaces + [
    "Boundary conditions/velocity/Pulse/Rise time=2e-5",
    "End time=4.5e-4",
])
sigma_t = summary(output)["summary"]["brazilian_strength"]


def prism(speed):
    _, output = run(parameter_file("uniaxial_compression_irregular.prm"), [
        "Geometry/gmsh/Mesh file=" + parameter_file(
            "uniaxial_prism_coarse.msh"),
        "Output/Write solution=false",
        "Boundary conditions/velocity/Velocity=0; %g; 0" % -speed,
        "End time=%g" % (1.25e-4 / speed),
    ])
    return history(output)


h = prism(0.5)
stress = h["axial_stress"]
peak = max(range(len(stress)), key=lambda i: stress[i])
ucs = stress[peak]
check(5 <= ucs / sigma_t <= 25,
      "UCS = %.1f MPa, sigma_t = %.2f MPa: UCS / sigma_t = %.1f (5 to 25)"
      % (ucs / 1e6, sigma_t / 1e6, ucs / sigma_t))
check(h["compressive_strength"][-1] == ucs and stress[-1] < 0.5 * ucs,
      "the stress softens after the peak: %.1f MPa at the end, %.0f %% of "
      "the UCS" % (stress[-1] / 1e6, 100 * stress[-1] / ucs))
check(h["tensile_cracks_at_peak"][-1] == h["tensile_cracks"][peak] and
      h["shear_cracks_at_peak"][-1] == h["shear_cracks"][peak],
      "at the peak %d tensile and %d shear cracks (%d damaged interfaces); "
      "%d and %d at the end" % (h["tensile_cracks"][peak],
                                h["shear_cracks"][peak],
                                h["damaged_interfaces"][peak],
                                h["tensile_cracks"][-1],
                                h["shear_cracks"][-1]))
slower = max(prism(0.25)["axial_stress"])
check(abs(slower / ucs - 1) < 0.05,
      "half the platen speed: UCS %.1f MPa (%+.1f %%)"
      % (slower / 1e6, 100 * (slower / ucs - 1)))
