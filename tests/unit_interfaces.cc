// Unit tests of the interfaces: face orientation, Voronoi boundary planes and
// initial cracks, and the face loop's packed sides.

#include "unit_testing.h"

namespace
{
  using namespace GrainFrac;
  using namespace GrainFrac::UnitTesting;

  GRAINFRAC_UNIT_TEST(face_orientation)
  {
    Assembly     assembly(true);
    InterfaceSet interfaces;
    default_interfaces(assembly, interfaces);

    // 4 x 3 x 3 cells: (4-1)*3*3 + 4*(3-1)*3 + 4*3*(3-1) interior faces.
    check(interfaces.n_faces() == 27 + 24 + 24,
          "one interface per interior face");
    bool   outward = true;
    double area    = 0;
    for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        {
          const auto &face = interfaces.face(b, l);
          if (face.area == 0)
            continue;
          area += face.area;
          const auto &minus  = assembly.layout.cell(face.minus_slot);
          const auto &plus   = assembly.layout.cell(face.plus_slot);
          const auto  normal = interfaces.face_normal(b, l);
          outward            = outward && std::abs(normal.norm() - 1) < 1e-12 &&
                    (normal * (plus->center() - minus->center()) > 0);
        }
    check(outward, "distorted mesh: unit normals, from minus to plus");
    // Moving interior vertices keeps the total interior face area close to
    // the structured one; exactness is checked on the undistorted mesh.
    Assembly     structured(false);
    InterfaceSet straight;
    default_interfaces(structured, straight);
    // On the structured box the normal must be the unit vector between the
    // two cell centres, which the set does not use to compute it.
    double straight_area = 0, worst_normal = 0;
    for (unsigned int b = 0; b < straight.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        {
          const auto &face = straight.face(b, l);
          straight_area += face.area;
          if (face.area == 0)
            continue;
          dealii::Tensor<1, 3> centres =
            structured.layout.cell(face.plus_slot)->center() -
            structured.layout.cell(face.minus_slot)->center();
          worst_normal = std::max(
            worst_normal,
            (straight.face_normal(b, l) - centres / centres.norm()).norm());
          for (unsigned int q = 0; q < InterfaceSet::points_per_face; ++q)
            for (unsigned int c = 0; c < 3; ++c)
              worst_normal =
                std::max(worst_normal,
                         std::abs(straight.normal(b, q)[c * simd_width + l] -
                                  centres[c] / centres.norm()));
        }
    check(worst_normal < 1e-12,
          "structured box: the normal at every point is the direction between "
          "the cell centres");
    const double expected = 3 * 0.03 * 0.03 + 2 * 0.04 * 0.03 + 2 * 0.04 * 0.03;
    check(std::abs(straight_area - expected) < 1e-12 * expected,
          "interface area of the structured box is exact");
    check(std::abs(area - expected) < 0.1 * expected,
          "distorted interface area is plausible");
  }

  /**
   * The face loop reads and adds the values of a packed side (one cell
   * batch, lane for lane) as whole vectors: every flagged side must have
   * that layout, both kinds of side must occur on a box, and the loop's
   * forces must equal a face-by-face evaluation in double that reads each
   * value through its own offset.
   */
  /**
   * The face loop (in its passes, after the batches were ordered for the
   * explicit step's sweep) against a face-by-face evaluation of linear
   * springs on @p assembly; with @p deferred_sides the mesh must have faces
   * whose sides are added in different passes.
   */
  void
  check_face_loop(const std::string &label,
                  const Assembly    &assembly,
                  const bool         deferred_sides)
  {
    constexpr unsigned int W      = simd_width;
    constexpr auto         stride = DofLayout::component_stride;
    InterfaceSet           interfaces;
    default_interfaces(assembly, interfaces);

    bool         layout_holds = true;
    unsigned int packed = 0, gathered = 0;
    for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
      for (unsigned int side = 0; side < 2; ++side)
        {
          const std::uint32_t *nodes = side == 0 ? interfaces.minus_offsets(b)
                                                 : interfaces.plus_offsets(b);
          if (!interfaces.side_is_packed(b, side))
            {
              ++gathered;
              continue;
            }
          ++packed;
          for (unsigned int v = 0; v < 4; ++v)
            for (unsigned int l = 0; l < W; ++l)
              layout_holds = layout_holds && nodes[v * W] % W == 0 &&
                             nodes[v * W + l] == nodes[v * W] + l &&
                             interfaces.face(b, l).area > 0;
        }
    unsigned int deferred = 0;
    for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
      deferred +=
        interfaces.deferred_side(b) != InterfaceSet::DeferredSide::none;
    std::printf("%s: %u packed and %u gathered sides of %u batches, %u with "
                "a deferred side, %u blocks of the sweep\n",
                label.c_str(),
                packed,
                gathered,
                interfaces.n_batches(),
                deferred,
                interfaces.n_sweep_blocks());
    check(layout_holds,
          label +
            ": a packed side holds one cell batch's nodes, lane for lane");
    check(packed > 0 && gathered > 0,
          label +
            ": packed and gathered sides (both paths of the loop are tested)");
    check((deferred > 0) == deferred_sides,
          label + (deferred_sides ? ": faces with a deferred side"
                                  : ": no face with a deferred side"));

    // A displacement with different values in every slot.
    AlignedDoubles u = assembly.layout.make_vector();
    for (std::size_t i = 0; i < u.size(); ++i)
      u[i] = 1e-6 * std::sin(0.37 * double(i) + 0.11 * double(i % 7));
    AlignedDoubles force = assembly.layout.make_vector();
    interfaces.add_initial_stiffness_forces(u, force);

    constexpr auto &psi      = InterfaceKernel::FaceShape<false>::psi;
    AlignedDoubles  expected = assembly.layout.make_vector();
    for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
      for (unsigned int l = 0; l < W; ++l)
        {
          if (interfaces.face(b, l).area == 0)
            continue;
          const std::uint32_t *minus = interfaces.minus_offsets(b);
          const std::uint32_t *plus  = interfaces.plus_offsets(b);
          double               node_jump[4][3];
          for (unsigned int v = 0; v < 4; ++v)
            for (unsigned int c = 0; c < 3; ++c)
              node_jump[v][c] = u[plus[v * W + l] + c * stride] -
                                u[minus[v * W + l] + c * stride];
          const double k_t = interfaces.stiffness(b, 0)[l],
                       k_s = interfaces.stiffness(b, 1)[l],
                       k_n = std::max(k_t, interfaces.stiffness(b, 2)[l]);
          double node_force[4][3] = {};
          for (unsigned int q = 0; q < 4; ++q)
            {
              double jump[3], normal[3], normal_jump = 0;
              for (unsigned int c = 0; c < 3; ++c)
                {
                  jump[c] = 0;
                  for (unsigned int v = 0; v < 4; ++v)
                    jump[c] += psi[q][v] * node_jump[v][c];
                  normal[c] = interfaces.normal(b, q)[c * W + l];
                  normal_jump += jump[c] * normal[c];
                }
              for (unsigned int c = 0; c < 3; ++c)
                {
                  const double traction =
                    k_s * jump[c] + (k_n - k_s) * normal_jump * normal[c];
                  for (unsigned int v = 0; v < 4; ++v)
                    node_force[v][c] +=
                      psi[q][v] * interfaces.jxw(b, q)[l] * traction;
                }
            }
          for (unsigned int v = 0; v < 4; ++v)
            for (unsigned int c = 0; c < 3; ++c)
              {
                expected[minus[v * W + l] + c * stride] += node_force[v][c];
                expected[plus[v * W + l] + c * stride] -= node_force[v][c];
              }
        }
    double largest = 0, difference = 0;
    for (std::size_t i = 0; i < force.size(); ++i)
      {
        largest    = std::max(largest, std::abs(expected[i]));
        difference = std::max(difference, std::abs(force[i] - expected[i]));
      }
    std::printf("largest force %.3e N, largest difference %.3e N\n",
                largest,
                difference);
    check(largest > 0 && difference <= 1e-12 * largest,
          label + ": the face loop's forces equal a face-by-face evaluation to "
                  "1e-12");
  }

  GRAINFRAC_UNIT_TEST(packed_face_sides)
  {
    check_face_loop("box",
                    Assembly(true, {8, 4, 4}, {0.08, 0.04, 0.04}),
                    false);
    // More than one block of the sweep, and deferred sides: what the
    // order of the batches for the sweep rearranges.
    check_face_loop("flattened ball", Assembly(flattened_ball(), true), true);
  }

  /**
   * The area of the plane x . n = offset inside the box [0, L]^3 (m^2): the
   * polygon through the points where the plane cuts the box's edges.
   */
  double
  plane_area_in_cube(const dealii::Tensor<1, 3> &n,
                     const double                offset,
                     const double                L)
  {
    std::vector<dealii::Point<3>> corners;
    for (unsigned int i = 0; i < 8; ++i)
      corners.emplace_back(L * (i & 1), L * ((i >> 1) & 1), L * (i >> 2));
    std::vector<dealii::Point<3>> cuts;
    for (unsigned int i = 0; i < 8; ++i)
      for (unsigned int d = 0; d < 3; ++d)
        if (!(i & (1u << d)))
          {
            const auto  &a = corners[i], &b = corners[i | (1u << d)];
            const double da = a * n - offset, db = b * n - offset;
            if ((da < 0) != (db < 0))
              cuts.push_back(a + da / (da - db) * (b - a));
          }
    dealii::Point<3> centre;
    for (const auto &p : cuts)
      centre += p / double(cuts.size());
    // Order the cuts by angle about the centre, in the plane.
    dealii::Tensor<1, 3> e1 = cuts[0] - centre;
    e1 /= e1.norm();
    const dealii::Tensor<1, 3> e2 = dealii::cross_product_3d(n, e1);
    std::sort(cuts.begin(), cuts.end(), [&](const auto &p, const auto &q) {
      return std::atan2((p - centre) * e2, (p - centre) * e1) <
             std::atan2((q - centre) * e2, (q - centre) * e1);
    });
    double area = 0;
    for (std::size_t i = 0; i < cuts.size(); ++i)
      area += 0.5 *
              dealii::cross_product_3d(cuts[i] - centre,
                                       cuts[(i + 1) % cuts.size()] - centre) *
              n;
    return std::abs(area);
  }

  /**
   * Planar grain boundaries (Grains/Grain boundaries = planes): two Voronoi
   * grains of a cube, whose boundary is a staircase of cell faces. Grain 1
   * moved rigidly by delta against grain 0 must feel the force of a plane
   * interface: -(k_t delta_n n + k_s delta_t) A, whatever the direction of
   * delta, with A the staircase's area projected on the plane, which tends
   * to the area of the plane in the cube as the cells shrink. With each
   * face in its own frame (`cell faces'), a slip along the plane also
   * pushes the grains apart (the steps interlock): the control.
   */
  GRAINFRAC_UNIT_TEST(grain_boundary_planes)
  {
    const double L = 0.016, k_t = 4e14, k_s = 1e14, magnitude = 1e-9;
    dealii::ParameterHandler prm;
    InterfaceSet::StiffnessParameters::declare_parameters(prm);
    prm.set("Normal stiffness", std::to_string(k_t));
    prm.set("Shear stiffness", std::to_string(k_s));
    InterfaceSet::StiffnessParameters stiffness;
    stiffness.parse_parameters(prm);

    std::vector<double> area_errors;
    for (const unsigned int cells : {8u, 16u, 32u})
      for (const bool planes : {true, false})
        {
          if (!planes && cells != 16)
            continue;
          dealii::Triangulation<3> coarse;
          dealii::GridGenerator::subdivided_hyper_rectangle(
            coarse, {cells, cells, cells}, {0, 0, 0}, {L, L, L});
          GrainMap::Parameters voronoi;
          voronoi.model             = GrainMap::Model::voronoi;
          voronoi.number_of_grains  = 2;
          voronoi.voronoi_seed      = 5;
          voronoi.planar_boundaries = true;
          Assembly assembly(coarse, voronoi);
          // The plane of the two seeds, found while the map has them.
          const auto   n      = assembly.grain_map.boundary_plane_normal(0, 1);
          const auto  &seeds  = assembly.grain_map.boundary_plane_seeds();
          const double offset = 0.5 * (seeds[0] + seeds[1]) * n;
          if (!planes)
            {
              voronoi.planar_boundaries = false;
              assembly.grain_assembly.build_grain_structure(voronoi);
            }
          const auto        &layout       = assembly.layout;
          const InterfaceSet interfaces   = assembly.interfaces(stiffness);
          double             carried_area = 0;
          for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
            for (unsigned int l = 0; l < simd_width; ++l)
              carried_area += interfaces.face(b, l).carried_area;

          // A slip along the plane and an opening across it.
          dealii::Tensor<1, 3> slip =
            dealii::cross_product_3d(n, dealii::Point<3>(0.3, 1, 0.2));
          slip *= magnitude / slip.norm();
          for (const auto &delta : {slip, magnitude * n})
            {
              AlignedDoubles u = layout.make_vector();
              for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
                if (!layout.is_padding(s) &&
                    assembly.grain_map.grain_id(layout.cell(s)) == 1)
                  for (unsigned int node = 0; node < 8; ++node)
                    for (unsigned int c = 0; c < 3; ++c)
                      u[layout.offset(s, c, node)] = delta[c];
              AlignedDoubles force = layout.make_vector();
              interfaces.add_initial_stiffness_forces(u, force);
              dealii::Tensor<1, 3> on_grain_1;
              for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
                if (!layout.is_padding(s) &&
                    assembly.grain_map.grain_id(layout.cell(s)) == 1)
                  for (unsigned int node = 0; node < 8; ++node)
                    for (unsigned int c = 0; c < 3; ++c)
                      on_grain_1[c] += force[layout.offset(s, c, node)];
              const double opening = delta * n;
              const auto   expected =
                -carried_area *
                (k_t * opening * n + k_s * (delta - opening * n));
              const bool        is_slip = std::abs(opening) < 1e-3 * magnitude;
              const std::string what =
                std::string(is_slip ? "slip" : "opening") + " on " +
                std::to_string(cells) + "^3 cells";
              if (planes)
                check((on_grain_1 - expected).norm() < 1e-12 * expected.norm(),
                      "planes, " + what +
                        ": the force of a plane interface over the carried "
                        "area (difference " +
                        to_text((on_grain_1 - expected).norm() /
                                expected.norm()) +
                        ")");
              else if (is_slip)
                check(std::abs(on_grain_1 * n) > 0.05 * on_grain_1.norm(),
                      "cell faces, " + what +
                        ": the steps push the grains apart, normal force " +
                        to_text(std::abs(on_grain_1 * n) / on_grain_1.norm()) +
                        " of the total (the control)");
            }
          if (planes)
            area_errors.push_back(
              std::abs(carried_area / plane_area_in_cube(n, offset, L) - 1));
        }
    check(area_errors[2] < 0.02 && area_errors[2] < area_errors[1] &&
            area_errors[1] < area_errors[0],
          "the carried area tends to the plane's area in the cube: off by " +
            to_text(area_errors[0]) + ", " + to_text(area_errors[1]) + ", " +
            to_text(area_errors[2]) + " on 8^3, 16^3, 32^3 cells");
  }

  /**
   * The Voronoi grain structure does not depend on the partition: on all
   * ranks together, every owned cell has the grain and phase it has when
   * one rank builds the whole mesh alone (run under mpirun -np 2). The
   * grains have the requested mean size, and the phases their volume
   * fractions to within a grain.
   */

  /**
   * Interfaces/Initial crack fraction: on Voronoi grains of many cells,
   * every face of a grain boundary starts in the state its boundary drew,
   * the faces inside breakable grains never start cracked, and the fraction
   * of cracked boundaries is the one asked for within four standard
   * deviations of a binomial draw.
   */
  GRAINFRAC_UNIT_TEST(initial_crack_fraction)
  {
    dealii::ParameterHandler prm;
    InterfaceSet::StiffnessParameters::declare_parameters(prm);
    InterfaceSet::StiffnessParameters stiffness;
    stiffness.parse_parameters(prm);
    dealii::Triangulation<3> coarse;
    dealii::GridGenerator::subdivided_hyper_rectangle(coarse,
                                                      {16, 16, 16},
                                                      {0, 0, 0},
                                                      {0.016, 0.016, 0.016});
    GrainMap::Parameters voronoi;
    voronoi.model                = GrainMap::Model::voronoi;
    voronoi.number_of_grains     = 60;
    voronoi.voronoi_seed         = 3;
    voronoi.intragranular_cracks = true;
    Assembly assembly(coarse, voronoi);
    for (const double fraction : {0.3, 0.7})
      {
        InterfaceProperties::Parameters flaws;
        flaws.initial_crack_fraction = fraction;
        flaws.initial_crack_seed     = 11;
        InterfaceSet interfaces;
        interfaces.reinit(assembly.layout,
                          assembly.grains,
                          assembly.materials,
                          assembly.grain_map,
                          stiffness,
                          flaws);
        // Grouped by the two grains' ids, not by the key the draw uses, so
        // that a key that split a boundary would show.
        std::map<std::pair<std::uint64_t, std::uint64_t>, std::set<bool>>
          states_of_boundary;
        std::map<std::pair<std::uint64_t, std::uint64_t>,
                 std::set<std::uint64_t>>
                     keys_of_boundary;
        unsigned int cracked_inside = 0, faces_inside = 0;
        for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
          for (unsigned int l = 0; l < simd_width; ++l)
            {
              const auto &face = interfaces.face(b, l);
              if (face.area == 0)
                continue;
              const bool cracked =
                interfaces.properties().initially_cracked(b, l);
              if (face.intragranular)
                {
                  ++faces_inside;
                  cracked_inside += cracked ? 1 : 0;
                }
              else
                {
                  const std::uint64_t minus = assembly.grain_map.grain_id(
                                        assembly.layout.cell(face.minus_slot)),
                                      plus = assembly.grain_map.grain_id(
                                        assembly.layout.cell(face.plus_slot));
                  const auto pair = std::make_pair(std::min(minus, plus),
                                                   std::max(minus, plus));
                  states_of_boundary[pair].insert(cracked);
                  keys_of_boundary[pair].insert(face.boundary_key);
                }
            }
        unsigned int mixed = 0, cracked_boundaries = 0;
        for (const auto &[pair, states] : states_of_boundary)
          {
            mixed +=
              states.size() > 1 || keys_of_boundary[pair].size() > 1 ? 1 : 0;
            cracked_boundaries += states.count(true) > 0 ? 1 : 0;
          }
        const double n         = states_of_boundary.size();
        const double realised  = cracked_boundaries / n;
        const double deviation = std::sqrt(fraction * (1 - fraction) / n);
        check(mixed == 0 && cracked_inside == 0 && faces_inside > 0,
              "fraction " + to_text(fraction) + ": each of " +
                std::to_string(states_of_boundary.size()) +
                " boundaries one key and cracked or intact as a whole (" +
                std::to_string(mixed) + " not), none of " +
                std::to_string(faces_inside) + " faces inside grains " +
                "cracked (" + std::to_string(cracked_inside) + ")");
        check(std::abs(realised - fraction) < 4 * deviation,
              "fraction " + to_text(fraction) + ": " + to_text(realised) +
                " of the boundaries start cracked " +
                "(limit 4 binomial standard deviations, " +
                to_text(4 * deviation) + ")");
      }
  }
} // namespace
