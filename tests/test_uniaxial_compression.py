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
peak are those of the history row of the peak.

The cylindrical core of parameter_files/ucs_cylinder.prm, on its coarse
mesh (ucs_cylinder_coarse.msh, 1,580 grains) at 0.5 m/s: the compression
test divides the platen force by the platen's own area (that of the mesh's
polygon, read here from the .msh file; the bounding box would be 27 % too
large), the core peaks and softens, and its UCS is that of the prism within
10 %: the cross-section's shape does not set the strength."""

import math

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


def platen_area(mesh_file, physical_tag):
    """Area of the quadrilaterals of a physical surface of a Gmsh 2 file."""
    with open(mesh_file) as stream:
        lines = stream.read().split("\n")
    first = lines.index("$Nodes")
    nodes = {}
    for line in lines[first + 2:first + 2 + int(lines[first + 1])]:
        fields = line.split()
        nodes[int(fields[0])] = [float(x) for x in fields[1:4]]
    first = lines.index("$Elements")
    area = 0.0
    for line in lines[first + 2:first + 2 + int(lines[first + 1])]:
        fields = [int(x) for x in line.split()]
        if fields[1] == 3 and fields[3] == physical_tag:
            q = [nodes[k] for k in fields[3 + fields[2]:]]
            d1 = [q[2][c] - q[0][c] for c in range(3)]
            d2 = [q[3][c] - q[1][c] for c in range(3)]
            cross = [d1[1] * d2[2] - d1[2] * d2[1],
                     d1[2] * d2[0] - d1[0] * d2[2],
                     d1[0] * d2[1] - d1[1] * d2[0]]
            area += 0.5 * math.sqrt(sum(c * c for c in cross))
    return area


core_mesh = parameter_file("ucs_cylinder_coarse.msh")
_, output = run(parameter_file("ucs_cylinder.prm"), [
    "Geometry/gmsh/Mesh file=" + core_mesh,
    "Output/Write solution=false",
    "Output/Write cracks=false",
    "Boundary conditions/velocity/Velocity=0; -0.5; 0",
    "End time=2.5e-4",
])
core = history(output)
area = platen_area(core_mesh, 3)
check(abs(area / (math.pi * 0.01 ** 2) - 1) < 0.02,
      "the core's platen is %.4e m^2, %+.1f %% of pi D^2 / 4 (the mesh's "
      "polygon)" % (area, 100 * (area / (math.pi * 0.01 ** 2) - 1)))
worst = max(abs(sigma * area - abs(force)) / max(abs(force), 1e-300)
            for sigma, force in zip(core["axial_stress"][1:],
                                    core["force_velocity_y"][1:]))
check(worst < 1e-9,
      "axial_stress is the platen force over the platen's own area "
      "(largest relative difference %.1e)" % worst)
core_ucs = max(core["axial_stress"])
check(5 <= core_ucs / sigma_t <= 25 and
      core["axial_stress"][-1] < 0.5 * core_ucs,
      "the core peaks at UCS = %.1f MPa (UCS / sigma_t = %.1f) and softens "
      "to %.1f MPa" % (core_ucs / 1e6, core_ucs / sigma_t,
                       core["axial_stress"][-1] / 1e6))
check(abs(core_ucs / ucs - 1) < 0.10,
      "the core's UCS is the prism's %+.1f %% (limit 10 %%)"
      % (100 * (core_ucs / ucs - 1)))
