#!/usr/bin/env python3
"""Writes parameter_files/gmsh_block.msh: a hexahedral block in Gmsh's MSH 2.2
ASCII format, made of two mineral phases, as an example of a Gmsh mesh with
physical tags. Physical volume 1 (x < L/2) and 2 (x >= L/2) become material
ids; physical surfaces 10 (x = 0), 11 (x = L) and 12 (the other faces) become
boundary ids. Gmsh itself writes the same format with
`gmsh -3 -format msh2 file.geo` from a transfinite, recombined geometry."""

import sys

length, width, height = 0.04, 0.02, 0.02
nx, ny, nz = 8, 4, 4


def node_id(i, j, k):
    return 1 + i + (nx + 1) * (j + (ny + 1) * k)


nodes = []
for k in range(nz + 1):
    for j in range(ny + 1):
        for i in range(nx + 1):
            nodes.append((node_id(i, j, k), i * length / nx, j * width / ny, k * height / nz))

elements = []
# Boundary quadrilaterals (type 3), counter-clockwise seen from outside is
# not required by deal.II, which orients faces itself.
for j in range(ny):
    for k in range(nz):
        elements.append((3, 10, [node_id(0, j, k), node_id(0, j + 1, k),
                                 node_id(0, j + 1, k + 1), node_id(0, j, k + 1)]))
        elements.append((3, 11, [node_id(nx, j, k), node_id(nx, j + 1, k),
                                 node_id(nx, j + 1, k + 1), node_id(nx, j, k + 1)]))
for i in range(nx):
    for k in range(nz):
        for j in (0, ny):
            elements.append((3, 12, [node_id(i, j, k), node_id(i + 1, j, k),
                                     node_id(i + 1, j, k + 1), node_id(i, j, k + 1)]))
    for j in range(ny):
        for k in (0, nz):
            elements.append((3, 12, [node_id(i, j, k), node_id(i + 1, j, k),
                                     node_id(i + 1, j + 1, k), node_id(i, j + 1, k)]))
# Hexahedra (type 5): bottom face counter-clockwise, then the top face.
for k in range(nz):
    for j in range(ny):
        for i in range(nx):
            phase = 1 if i < nx // 2 else 2
            elements.append((5, phase, [node_id(i, j, k), node_id(i + 1, j, k),
                                        node_id(i + 1, j + 1, k), node_id(i, j + 1, k),
                                        node_id(i, j, k + 1), node_id(i + 1, j, k + 1),
                                        node_id(i + 1, j + 1, k + 1), node_id(i, j + 1, k + 1)]))

out = open(sys.argv[1] if len(sys.argv) > 1 else "gmsh_block.msh", "w")
out.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % len(nodes))
for n in nodes:
    out.write("%d %.10g %.10g %.10g\n" % n)
out.write("$EndNodes\n$Elements\n%d\n" % len(elements))
for number, (kind, tag, vertices) in enumerate(elements, start=1):
    out.write("%d %d 2 %d %d %s\n" % (number, kind, tag, tag, " ".join(map(str, vertices))))
out.write("$EndElements\n")
