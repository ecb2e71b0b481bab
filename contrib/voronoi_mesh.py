"""A Voronoi grain structure of a box as a Gmsh mesh whose grain boundaries
are the Voronoi planes themselves (issue 12, doc/granite.md): each grain is
a polyhedron of the tessellation, meshed by Gmsh into tetrahedra split into
hexahedra, so that the mesh conforms to every grain boundary. With
--structured it writes the same grains on a structured mesh instead, each
cell the grain of the seed nearest its centre (the staircase of `Grain
model = voronoi'), so that the two can be compared grain for grain.

Usage (Debian's python3-scipy and gmsh):

    /usr/bin/python3 contrib/voronoi_mesh.py granite.msh \
        --lengths 0.02,0.04,0.02 --mean-grain-size 0.006 --seed 1 \
        --regularity 0.4 --mesh-size 0.002
    /usr/bin/python3 contrib/voronoi_mesh.py granite_staircase.msh \
        --lengths 0.02,0.04,0.02 --mean-grain-size 0.006 --seed 1 \
        --regularity 0.4 --structured 12,24,12

Run with `Geometry/Model = gmsh', `Grains/Grain model = mesh'. Grain k is
Gmsh physical volume k (0 to N - 1); the box's faces are physical surfaces
0 to 5 (x = 0, x = L_x, y = 0, y = L_y, z = 0, z = L_z), as for the `box'
geometry (tag 0, as in parameter_files/ucs_cylinder.geo: Gmsh writes it,
and deal.II reads it as material and boundary id 0). The seeds: N = V / (pi d^3 / 6) for the mean grain size d, drawn
uniformly with no two closer than --regularity times d (rejection), then
--lloyd steps of Lloyd's relaxation (each seed to its cell's centroid).
"""

import argparse
import itertools
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.spatial import ConvexHull, HalfspaceIntersection


def draw_seeds(lengths, mean_size, seed, regularity):
    volume = float(np.prod(lengths))
    count = max(2, int(round(volume / (math.pi * mean_size ** 3 / 6))))
    generator = np.random.default_rng(seed)
    spacing = regularity * mean_size
    seeds = []
    attempts = 0
    while len(seeds) < count:
        attempts += 1
        if attempts > 1000 * count:
            sys.exit("error: --regularity %g leaves no room for %d seeds"
                     % (regularity, count))
        point = generator.random(3) * lengths
        if all(np.linalg.norm(point - s) >= spacing for s in seeds):
            seeds.append(point)
    return np.array(seeds)


def box_halfspaces(lengths):
    """A x + b <= 0 for the box [0, L]: faces 0 to 5 as in the docstring."""
    rows = []
    for axis in range(3):
        normal = np.zeros(3)
        normal[axis] = -1
        rows.append(np.append(normal, 0.0))
        normal = np.zeros(3)
        normal[axis] = 1
        rows.append(np.append(normal, -lengths[axis]))
    return np.array(rows)


def cells(seeds, lengths):
    """For each seed: (vertices, their constraint keys, the constraint of
    each constraint index). Constraint keys: ('grain', j) for the bisector
    with seed j, ('box', f) for box face f."""
    box = box_halfspaces(lengths)
    scale = float(np.max(lengths))
    result = []
    for i, seed in enumerate(seeds):
        others = [j for j in range(len(seeds)) if j != i]
        rows = [row for row in box]
        names = [("box", f) for f in range(6)]
        for j in others:
            # (x - (s_i + s_j) / 2) . (s_j - s_i) <= 0
            direction = seeds[j] - seed
            rows.append(np.append(direction,
                                  -direction @ (seed + seeds[j]) / 2))
            names.append(("grain", j))
        halfspaces = np.array(rows)
        intersection = HalfspaceIntersection(halfspaces, seed)
        points = intersection.intersections
        norms = np.linalg.norm(halfspaces[:, :3], axis=1)
        unique, keys = [], []
        for p in points:
            if any(np.linalg.norm(p - q) < 1e-9 * scale for q in unique):
                continue
            distance = (halfspaces[:, :3] @ p + halfspaces[:, 3]) / norms
            active = frozenset(names[k] for k in
                               np.nonzero(np.abs(distance) < 1e-9 * scale)[0])
            unique.append(p)
            keys.append(active)
        result.append((np.array(unique), keys))
    return result


def lloyd(seeds, lengths, steps):
    for _ in range(steps):
        moved = []
        for vertices, _ in cells(seeds, lengths):
            hull = ConvexHull(vertices)
            centre = np.zeros(3)
            total = 0.0
            inside = vertices.mean(axis=0)
            for simplex in hull.simplices:
                a, b, c = vertices[simplex]
                volume = abs(np.dot(a - inside, np.cross(b - inside,
                                                         c - inside))) / 6
                centre += volume * (inside + a + b + c) / 4
                total += volume
            moved.append(centre / total)
        seeds = np.array(moved)
    return seeds


def tessellation(seeds, lengths):
    """The clipped tessellation with shared topology: (positions {vertex
    key: point}, faces {face name: vertex keys in order around it},
    grain_faces [face names of each grain]). A vertex's key is the set of
    grains and box faces it lies on, the same from every grain around it; a
    face is named by its two grains, or by its grain and box face."""
    positions, faces, grain_faces = {}, {}, []
    for i, (vertices, keys) in enumerate(cells(seeds, lengths)):
        own = [frozenset(k | {("grain", i)}) for k in keys]
        for key, p in zip(own, vertices):
            positions.setdefault(key, p)
        names = []
        # Sorted: a set of strings iterates in a per-process order, and
        # Gmsh's mesh depends on the order of the entities.
        for face in sorted(set(itertools.chain.from_iterable(keys)), key=repr):
            members = [k for k, raw in zip(own, keys) if face in raw]
            if len(members) < 3:
                continue
            name = (frozenset({("grain", i), face}) if face[0] == "grain"
                    else (("grain", i), face))
            if name not in faces:
                points = np.array([positions[k] for k in members])
                centre = points.mean(axis=0)
                normal = np.zeros(3)
                for a, b in itertools.combinations(range(len(points)), 2):
                    candidate = np.cross(points[a] - centre,
                                         points[b] - centre)
                    if np.linalg.norm(candidate) > np.linalg.norm(normal):
                        normal = candidate
                normal /= np.linalg.norm(normal)
                u = points[0] - centre
                u /= np.linalg.norm(u)
                w = np.cross(normal, u)
                angles = [math.atan2((p - centre) @ w, (p - centre) @ u)
                          for p in points]
                faces[name] = [members[k] for k in np.argsort(angles)]
            names.append(name)
        grain_faces.append(names)
    return positions, faces, grain_faces


def collapse_short_edges(positions, faces, shortest, lengths):
    """Merges the vertices of every edge shorter than `shortest' (m) into
    their mean, so that Gmsh need not resolve slivers of the tessellation
    (edges of a micrometre where four grains nearly meet). Returns the new
    positions and faces; a face left with fewer than three vertices is
    gone (it had almost no area). A merged vertex stays on every box face
    one of its vertices lay on."""
    parent = {key: key for key in positions}

    def root(key):
        while parent[key] != key:
            parent[key] = parent[parent[key]]
            key = parent[key]
        return key

    for loop in faces.values():
        for a, b in zip(loop, loop[1:] + loop[:1]):
            if np.linalg.norm(positions[a] - positions[b]) < shortest:
                parent[root(a)] = root(b)
    clusters = {}
    for key in positions:
        clusters.setdefault(root(key), []).append(key)
    merged = {}
    for r, keys in clusters.items():
        point = np.mean([positions[k] for k in keys], axis=0)
        for key in keys:
            for kind, f in key:
                if kind == "box":
                    point[f // 2] = 0.0 if f % 2 == 0 else lengths[f // 2]
        merged[r] = point
    new_faces = {}
    for name, loop in faces.items():
        mapped = []
        for key in loop:
            r = root(key)
            if not mapped or mapped[-1] != r:
                mapped.append(r)
        while len(mapped) > 1 and mapped[0] == mapped[-1]:
            mapped.pop()
        if len(set(mapped)) >= 3 and len(set(mapped)) == len(mapped):
            new_faces[name] = mapped
    return merged, new_faces


def write_geo(seeds, lengths, mesh_size, shortest, path):
    """The tessellation as a Gmsh .geo of shared points, lines and plane
    surfaces, one volume per grain. A face whose vertices moved off its
    plane when short edges collapsed is split into triangles about its
    centroid, each of them plane."""
    positions, faces, grain_faces = tessellation(seeds, lengths)
    positions, faces = collapse_short_edges(positions, faces, shortest,
                                           lengths)
    point_id, line_id = {}, {}
    text, header = [], []
    scale = float(np.max(lengths))

    def point(key, p):
        if key not in point_id:
            point_id[key] = len(point_id) + 1
            header.append("Point(%d) = {%.17g, %.17g, %.17g, %g};" % (
                point_id[key], p[0], p[1], p[2], mesh_size))
        return point_id[key]

    surface_count = [0]

    def surface(corners):
        curve = []
        for a, b in zip(corners, corners[1:] + corners[:1]):
            edge = (min(a, b), max(a, b))
            if edge not in line_id:
                line_id[edge] = len(line_id) + 1
                text.append("Line(%d) = {%d, %d};" % (line_id[edge], *edge))
            curve.append(line_id[edge] if a < b else -line_id[edge])
        surface_count[0] += 1
        text.append("Curve Loop(%d) = {%s};" % (
            surface_count[0], ", ".join(map(str, curve))))
        text.append("Plane Surface(%d) = {%d};" % ((surface_count[0],) * 2))
        return surface_count[0]

    face_surfaces = {}
    box_surfaces = {f: [] for f in range(6)}
    for name, loop in faces.items():
        points = np.array([positions[k] for k in loop])
        ids = [point(k, positions[k]) for k in loop]
        centre = points.mean(axis=0)
        _, _, axes = np.linalg.svd(points - centre)
        off_plane = np.abs((points - centre) @ axes[2]).max()
        if off_plane < 1e-9 * scale:
            face_surfaces[name] = [surface(ids)]
        else:
            middle = point(("centre", name), centre)
            face_surfaces[name] = [surface([middle, a, b]) for a, b in
                                   zip(ids, ids[1:] + ids[:1])]
        if not isinstance(name, frozenset):
            box_surfaces[name[1][1]] += face_surfaces[name]
    footer = []
    for i, names in enumerate(grain_faces):
        loops = [s for n in names if n in face_surfaces
                 for s in face_surfaces[n]]
        footer.append("Surface Loop(%d) = {%s};" % (
            i + 1, ", ".join(map(str, loops))))
        footer.append("Volume(%d) = {%d};" % (i + 1, i + 1))
        footer.append("Physical Volume(%d) = {%d};" % (i, i + 1))
    for f, surfaces in box_surfaces.items():
        footer.append("Physical Surface(%d) = {%s};" % (
            f, ", ".join(map(str, surfaces))))
    footer += ["Mesh.CharacteristicLengthMax = %g;" % mesh_size,
               "Mesh.SubdivisionAlgorithm = 2;", "Mesh.RandomSeed = 1;"]
    with open(path, "w") as stream:
        stream.write("\n".join(
            ["// Written by contrib/voronoi_mesh.py: %d Voronoi grains." %
             len(seeds)] + header + text + footer) + "\n")


def write_structured(seeds, lengths, divisions, path):
    """The grains of the seeds on a structured mesh, as a Gmsh format 2
    file: hexahedra tagged by the seed nearest their centre, and the
    box's faces as quadrilaterals tagged 0 to 5."""
    nx, ny, nz = divisions
    h = np.asarray(lengths) / divisions

    def node(i, j, k):
        return 1 + i + (nx + 1) * (j + (ny + 1) * k)

    lines = ["$MeshFormat", "2.2 0 8", "$EndMeshFormat", "$Nodes",
             str((nx + 1) * (ny + 1) * (nz + 1))]
    for k in range(nz + 1):
        for j in range(ny + 1):
            for i in range(nx + 1):
                lines.append("%d %.17g %.17g %.17g" % (
                    node(i, j, k), i * h[0], j * h[1], k * h[2]))
    lines.append("$EndNodes")
    elements = []
    def face_quads():
        for j in range(ny):
            for k in range(nz):
                yield 0, [node(0, j, k), node(0, j, k + 1),
                          node(0, j + 1, k + 1), node(0, j + 1, k)]
                yield 1, [node(nx, j, k), node(nx, j + 1, k),
                          node(nx, j + 1, k + 1), node(nx, j, k + 1)]
        for i in range(nx):
            for k in range(nz):
                yield 2, [node(i, 0, k), node(i + 1, 0, k),
                          node(i + 1, 0, k + 1), node(i, 0, k + 1)]
                yield 3, [node(i, ny, k), node(i, ny, k + 1),
                          node(i + 1, ny, k + 1), node(i + 1, ny, k)]
        for i in range(nx):
            for j in range(ny):
                yield 4, [node(i, j, 0), node(i, j + 1, 0),
                          node(i + 1, j + 1, 0), node(i + 1, j, 0)]
                yield 5, [node(i, j, nz), node(i + 1, j, nz),
                          node(i + 1, j + 1, nz), node(i, j + 1, nz)]

    for tag, corners in face_quads():
        elements.append("3 2 %d %d %s" % (tag, tag, " ".join(map(str,
                                                                 corners))))
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                centre = (np.array([i, j, k]) + 0.5) * h
                grain = int(np.argmin(np.linalg.norm(seeds - centre, axis=1)))
                corners = [node(i, j, k), node(i + 1, j, k),
                           node(i + 1, j + 1, k), node(i, j + 1, k),
                           node(i, j, k + 1), node(i + 1, j, k + 1),
                           node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)]
                elements.append("5 2 %d %d %s" % (grain, grain, " ".join(
                    map(str, corners))))
    lines += ["$Elements", str(len(elements))]
    lines += ["%d %s" % (n + 1, e) for n, e in enumerate(elements)]
    lines.append("$EndElements")
    with open(path, "w") as stream:
        stream.write("\n".join(lines) + "\n")


def main():
    parser = argparse.ArgumentParser(
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output", help="the .msh file to write")
    parser.add_argument("--lengths", default="0.02,0.04,0.02",
                        help="the box's lengths L_x, L_y, L_z (m)")
    parser.add_argument("--mean-grain-size", type=float, default=0.006,
                        help="d (m)")
    parser.add_argument("--seed", type=int, default=1,
                        help="the seeds' random generator's seed")
    parser.add_argument("--regularity", type=float, default=0.4,
                        help="the least distance between seeds over d "
                        "(dimensionless)")
    parser.add_argument("--lloyd", type=int, default=0,
                        help="steps of Lloyd's relaxation")
    parser.add_argument("--mesh-size", type=float, default=0.002,
                        help="Gmsh's largest tetrahedron edge (m)")
    parser.add_argument("--shortest-edge", type=float, default=0.001,
                        help="edges of the tessellation shorter than this "
                        "collapse (m)")
    parser.add_argument("--structured", default=None,
                        help="nx,ny,nz: a structured mesh instead")
    parser.add_argument("--gmsh", default="gmsh")
    arguments = parser.parse_args()
    lengths = np.array([float(v) for v in arguments.lengths.split(",")])
    seeds = draw_seeds(lengths, arguments.mean_grain_size, arguments.seed,
                       arguments.regularity)
    seeds = lloyd(seeds, lengths, arguments.lloyd)
    if arguments.structured:
        divisions = np.array([int(v) for v in
                              arguments.structured.split(",")])
        write_structured(seeds, lengths, divisions, arguments.output)
        print("%d grains on %d cells: %s" % (len(seeds),
                                             int(np.prod(divisions)),
                                             arguments.output))
        return
    with tempfile.TemporaryDirectory() as folder:
        geo = os.path.join(folder, "voronoi.geo")
        write_geo(seeds, lengths, arguments.mesh_size,
                  arguments.shortest_edge, geo)
        result = subprocess.run([arguments.gmsh, "-3", "-format", "msh2",
                                 geo, "-o", arguments.output],
                                capture_output=True, text=True)
        if result.returncode != 0 or not os.path.exists(arguments.output):
            sys.exit("error: gmsh failed:\n" + result.stdout[-3000:] +
                     result.stderr[-3000:])
    print("%d grains: %s" % (len(seeds), arguments.output))


if __name__ == "__main__":
    main()
