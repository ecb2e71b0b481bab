// Unit tests of the grains: the patch test, mass lumping, ties of grains of
// many cells, heterogeneous moduli and the Voronoi structure on two ranks.

#include "unit_testing.h"

namespace
{
  using namespace GrainFrac;
  using namespace GrainFrac::UnitTesting;

  GRAINFRAC_UNIT_TEST(patch_test)
  {
    dealii::SymmetricTensor<2, 3> strain;
    strain[0][0]    = 1e-4;
    strain[1][1]    = -3e-5;
    strain[2][2]    = 2e-5;
    strain[0][1]    = 4e-5;
    strain[1][2]    = -1e-5;
    strain[0][2]    = 2.5e-5;
    const double nu = 0.2, E = 50e9;
    const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)),
                 mu     = E / (2 * (1 + nu));
    const dealii::SymmetricTensor<2, 3> exact =
      lambda * dealii::trace(strain) * dealii::unit_symmetric_tensor<3>() +
      2 * mu * strain;

    for (const bool distorted : {false, true})
      {
        Assembly    assembly(distorted);
        const auto &layout = assembly.layout;
        const auto [gb, ge] =
          layout.batch_range(ElasticGrainOperator::general_cells);
        check(distorted == (ge > gb),
              std::string(distorted ? "distorted" : "structured") +
                " mesh uses the " + (distorted ? "general" : "affine") +
                " kernel");

        // A linear field d = eps x, plus a rigid rotation that must not
        // change the stress.
        const auto u = assembly.nodal_field([&](const dealii::Point<3> &x) {
          dealii::Tensor<1, 3> value = strain * x;
          value[0] += 1e-5 * x[1] - 2e-5 * x[2];
          value[1] += -1e-5 * x[0] + 3e-5 * x[2];
          value[2] += 2e-5 * x[0] - 3e-5 * x[1];
          return value;
        });
        const auto stresses = assembly.grains.cell_stresses(u);
        double     worst    = 0;
        for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
          if (!layout.is_padding(s))
            worst =
              std::max(worst, (stresses[s] - exact).norm() / exact.norm());
        check(worst < 1e-10,
              "uniform strain gives the exact stress in every cell "
              "(largest relative error " +
                std::to_string(worst) + ")");

        double volume = 0;
        for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
          if (!layout.is_padding(s))
            volume += assembly.grains.cell_volume(s);
        const double energy   = assembly.grains.strain_energy(u).value();
        const double expected = 0.5 * (exact * strain) * volume;
        check(std::abs(energy - expected) < 1e-10 * expected,
              "strain energy equals sigma:eps V / 2");

        // Each cell is in equilibrium with its own nodal forces.
        AlignedDoubles force = layout.make_vector();
        assembly.grains.apply(u, force);

        // The step's force pass with the strain energy (a step that a
        // history row follows) gives the same forces and strain_energy()'s
        // total, bit for bit: the run must not depend on its history rows.
        AlignedDoubles force_and_energy = layout.make_vector();
        ExactSum       energy_of_pass;
        assembly.grains.apply(u, force_and_energy, &energy_of_pass);
        check(force_and_energy == force,
              "the force pass with the strain energy gives the same forces");
        check(energy_of_pass.value() ==
                assembly.grains.strain_energy(u).value(),
              "the force pass gives strain_energy()'s total exactly");
        double worst_resultant = 0, force_scale = 0;
        for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
          if (!layout.is_padding(s))
            for (unsigned int c = 0; c < 3; ++c)
              {
                double sum = 0;
                for (unsigned int n = 0; n < 8; ++n)
                  {
                    sum += force[layout.offset(s, c, n)];
                    force_scale =
                      std::max(force_scale,
                               std::abs(force[layout.offset(s, c, n)]));
                  }
                worst_resultant = std::max(worst_resultant, std::abs(sum));
              }
        check(worst_resultant < 1e-10 * force_scale,
              "nodal forces of each cell sum to zero");

        const auto rigid = assembly.nodal_field([](const dealii::Point<3> &x) {
          return dealii::Tensor<1, 3>(
            {1e-3 + 1e-5 * x[1], -2e-3 - 1e-5 * x[0], 5e-4});
        });
        assembly.grains.apply(rigid, force);
        double largest = 0;
        for (std::size_t i = 0;
             i < layout.n_owned_batches() * DofLayout::dofs_per_batch;
             ++i)
          largest = std::max(largest, std::abs(force[i]));
        check(largest < 1e-10 * force_scale,
              "a rigid motion produces no force");
      }
  }

  /**
   * One hexahedron, the unit cube of edge 1 mm with vertex 7 moved to
   * (@p corner, @p corner, @p corner) mm; its grain operator not built yet.
   */
  std::unique_ptr<Assembly>
  one_folded_cell(const double corner)
  {
    std::vector<dealii::Point<3>> x(8);
    for (unsigned int v = 0; v < 8; ++v)
      x[v] = 1e-3 * dealii::Point<3>(v & 1, (v >> 1) & 1, (v >> 2) & 1);
    x[7] = 1e-3 * dealii::Point<3>(corner, corner, corner);
    dealii::Triangulation<3> coarse;
    dealii::GridGenerator::general_cell(coarse, x);
    return std::make_unique<Assembly>(coarse, false);
  }

  /**
   * Row-sum lumping on a hexahedron with a folded corner: every nodal mass
   * is positive although vertex quadrature would give that corner a
   * negative one, and the masses keep the cell's mass and first moment
   * (both integrated here with an independent 3x3x3 Gauss rule). A cell
   * folded until its Jacobian is negative at a Gauss point is refused with
   * its position and scaled Jacobian.
   */
  GRAINFRAC_UNIT_TEST(mass_lumping)
  {
    const auto folded  = one_folded_cell(0.6);
    const auto density = folded->materials.material(0).density;
    folded->grain_assembly.build_grain_operator();
    const auto                 &cell = folded->layout.cell(0);
    TrilinearGeometry::Vertices x;
    for (unsigned int v = 0; v < 8; ++v)
      x[v] = cell->vertex(v);
    // The trilinear map and its Jacobian determinant.
    const auto map = [&](const dealii::Point<3> &xi) {
      dealii::Point<3> point;
      for (unsigned int v = 0; v < 8; ++v)
        {
          double weight = 1;
          for (unsigned int k = 0; k < 3; ++k)
            weight *= ((v >> k) & 1) ? xi[k] : 1 - xi[k];
          point += weight * x[v];
        }
      return point;
    };
    const auto det_jacobian = [&](const dealii::Point<3> &xi) {
      return dealii::determinant(TrilinearGeometry::jacobian(x, xi));
    };
    check(folded->layout.batch_range(ElasticGrainOperator::general_cells)
              .second > 0,
          "the folded cell is not affine");
    const double       corner_det = det_jacobian(dealii::Point<3>(1, 1, 1));
    std::ostringstream corner_mass;
    corner_mass << std::setprecision(3) << density * corner_det / 8;
    check(corner_det < 0,
          "vertex quadrature would give its folded corner the mass rho det "
          "J / 8 = " +
            corner_mass.str() + " kg");

    const double     g[3] = {0.5 - std::sqrt(0.15), 0.5, 0.5 + std::sqrt(0.15)};
    const double     w[3] = {5. / 18, 8. / 18, 5. / 18};
    double           mass = 0;
    dealii::Point<3> moment;
    for (unsigned int i = 0; i < 27; ++i)
      {
        const dealii::Point<3> xi(g[i % 3], g[(i / 3) % 3], g[i / 9]);
        const double           weight =
          w[i % 3] * w[(i / 3) % 3] * w[i / 9] * density * det_jacobian(xi);
        mass += weight;
        moment += weight * map(xi);
      }
    double           smallest = 1e300, lumped = 0;
    dealii::Point<3> lumped_moment;
    for (unsigned int v = 0; v < 8; ++v)
      {
        const double m = folded->grains.node_mass(0, v);
        smallest       = std::min(smallest, m);
        lumped += m;
        lumped_moment += m * x[v];
      }
    std::ostringstream figures;
    figures << std::setprecision(3) << "every nodal mass is positive (smallest "
            << smallest << " kg, " << smallest / (mass / 8)
            << " of the mean m / 8)";
    check(smallest > 0, figures.str());
    check(std::abs(lumped - mass) < 1e-13 * mass,
          "the nodal masses sum to the cell's mass rho V");
    check((lumped_moment - moment).norm() < 1e-13 * moment.norm(),
          "and keep its first moment, the centre of mass");

    // The consistent mass of the same cell and the blended mass of
    // Time stepping/Consistent mass fraction, with node 7's x component
    // prescribed (its inverse lumped mass 0).
    const auto consistent = folded->grains.consistent_mass(0);
    double     row_error = 0, asymmetry = 0, total = 0;
    for (unsigned int i = 0; i < 8; ++i)
      {
        double row = 0;
        for (unsigned int j = 0; j < 8; ++j)
          {
            row += consistent[8 * i + j];
            asymmetry =
              std::max(asymmetry,
                       std::abs(consistent[8 * i + j] - consistent[8 * j + i]));
          }
        total += row;
        row_error =
          std::max(row_error, std::abs(row - folded->grains.node_mass(0, i)));
      }
    check(row_error < 1e-13 * mass && asymmetry < 1e-15 * mass &&
            std::abs(total - mass) < 1e-13 * mass,
          "the consistent mass rho int N_i N_j is symmetric, holds the "
          "cell's mass, and each row sums to the node's lumped mass");
    AlignedDoubles inverse_lumped = folded->layout.make_vector();
    for (unsigned int c = 0; c < 3; ++c)
      for (unsigned int v = 0; v < 8; ++v)
        inverse_lumped[folded->layout.offset(0, c, v)] =
          (c == 0 && v == 7) ? 0. : 1. / folded->grains.node_mass(0, v);
    BlendedMass blended;
    blended.reinit(folded->layout, folded->grains, inverse_lumped, 0.5);
    AlignedDoubles ones  = folded->layout.make_vector(),
                   probe = folded->layout.make_vector(),
                   mx    = folded->layout.make_vector(),
                   back  = folded->layout.make_vector();
    for (unsigned int c = 0; c < 3; ++c)
      for (unsigned int v = 0; v < 8; ++v)
        {
          ones[folded->layout.offset(0, c, v)] = 1.;
          probe[folded->layout.offset(0, c, v)] =
            std::sin(1. + 8 * c + v); // any vector
        }
    blended.apply(ones, mx);
    double blended_row_error = 0;
    for (unsigned int c = 0; c < 3; ++c)
      for (unsigned int v = 0; v < 8; ++v)
        blended_row_error =
          std::max(blended_row_error,
                   std::abs(mx[folded->layout.offset(0, c, v)] -
                            folded->grains.node_mass(0, v)));
    check(blended_row_error < 1e-13 * mass,
          "the blended mass, beta = 0.5, keeps every node's lumped mass as "
          "its row sum, the prescribed node's and its neighbours' too");
    blended.apply(probe, mx);
    blended.apply_inverse(mx, back);
    double inverse_error = 0;
    for (unsigned int c = 0; c < 3; ++c)
      for (unsigned int v = 0; v < 8; ++v)
        {
          const std::size_t i = folded->layout.offset(0, c, v);
          inverse_error =
            std::max(inverse_error,
                     std::abs(back[i] - ((c == 0 && v == 7) ? 0. : probe[i])));
        }
    check(inverse_error < 1e-12,
          "M^-1 M x = x on the free components and 0 on the prescribed one "
          "(largest difference " +
            std::to_string(inverse_error) + ")");

    const auto  inverted = one_folded_cell(0.4);
    std::string message;
    try
      {
        inverted->grain_assembly.build_grain_operator();
      }
    catch (const InputError &error)
      {
        message = error.what();
      }
    check(message.find("scaled Jacobian") != std::string::npos &&
            message.find("near 0.000") != std::string::npos &&
            message.find("at a Gauss point") != std::string::npos,
          "a cell folded beyond its Gauss points is refused with where and "
          "how bad: \"" +
            message.substr(0, 120) + "...\"");
  }

  /**
   * Continuity inside grains of many cells (GrainNodeTies).
   *
   * A bar of n_grains slabs along x, each slab a grain of 3 x 3 x 3 cells
   * (a `mesh' grain model: material id = slab), in uniaxial strain: inside
   * the grains u_x = eps x, and each of the n_grains - 1 interfaces opens
   * by delta = sigma / k_t, sigma = (lambda + 2 mu) eps. This is the exact
   * static solution of grains in series with n_grains - 1 interface layers:
   * with the copies of each grain node tied, every node off the end faces
   * carries zero force, and the end force gives the compliance
   * (L / M + (n_grains - 1) / k_t) / A. Without ties (each cell its own
   * grain, the same field) the inner nodes are not in equilibrium: the test
   * can tell.
   *
   * Breakable grains (Intragranular cracks = true) are the same slabs with
   * an interface on every face inside them, of the type their material
   * names: they take the field with every cell layer shifted by delta, so
   * the compliance is that of n_grains * cells_per_grain - 1 layers.
   *
   * Then the patch test on a Voronoi structure of a distorted mesh: a linear
   * field gives the exact stress in every cell and no force at any node
   * inside a grain, and the tied copies carry one mass.
   */
  GRAINFRAC_UNIT_TEST(grain_ties)
  {
    const unsigned int n_grains = 4, cells_per_grain = 3;
    const double       length = 0.04, width = 0.01, k_t = 4e14;
    const double       E = 50e9, nu = 0.2;
    const double       lambda = E * nu / ((1 + nu) * (1 - 2 * nu)),
                 mu = E / (2 * (1 + nu)), M = lambda + 2 * mu;
    const double eps = 1e-4, sigma = M * eps, delta = sigma / k_t;
    const double grain_length = length / n_grains;

    dealii::Triangulation<3> coarse;
    dealii::GridGenerator::subdivided_hyper_rectangle(
      coarse,
      {n_grains * cells_per_grain, cells_per_grain, cells_per_grain},
      dealii::Point<3>(0, 0, 0),
      dealii::Point<3>(length, width, width));
    for (const auto &cell : coarse.active_cell_iterators())
      cell->set_material_id(
        static_cast<unsigned int>(cell->center()[0] / grain_length));

    dealii::ParameterHandler prm;
    InterfaceSet::StiffnessParameters::declare_parameters(prm);
    prm.set("Normal stiffness", std::to_string(k_t));
    prm.set("Shear stiffness", std::to_string(k_t));
    InterfaceSet::StiffnessParameters stiffness;
    stiffness.parse_parameters(prm);

    // Boundaries type 1, the faces inside a grain of material m type 2.
    InterfaceProperties::Parameters types;
    for (unsigned int m = 0; m < n_grains; ++m)
      {
        types.type_inside_material[m] = 2;
        if (m + 1 < n_grains)
          types.type_of_material_pair[{m, m + 1}] = 1;
      }
    const double cell_length = grain_length / cells_per_grain;

    for (const bool slab_grains : {true, false})
      for (const bool breakable : {false, true})
        {
          if (!slab_grains && breakable)
            continue;
          GrainMap::Parameters grain_parameters;
          grain_parameters.model =
            slab_grains ? GrainMap::Model::mesh : GrainMap::Model::cells;
          grain_parameters.intragranular_cracks = breakable;
          Assembly     assembly(coarse, grain_parameters);
          const auto  &layout = assembly.layout;
          InterfaceSet interfaces;
          interfaces.reinit(layout,
                            assembly.grains,
                            assembly.materials,
                            assembly.grain_map,
                            stiffness,
                            types);
          // The field, copy by copy: a copy in grain g is shifted by g delta
          // (in cell layer i by i delta where grains break).
          const unsigned int n_layers =
            breakable ? n_grains * cells_per_grain : n_grains;
          const double   layer_length = breakable ? cell_length : grain_length;
          AlignedDoubles u            = layout.make_vector();
          for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
            if (!layout.is_padding(s))
              {
                const auto        &cell = layout.cell(s);
                const unsigned int layer =
                  static_cast<unsigned int>(cell->center()[0] / layer_length);
                for (unsigned int n = 0; n < 8; ++n)
                  u[layout.offset(s, 0, n)] =
                    eps * cell->vertex(n)[0] + layer * delta;
              }
          AlignedDoubles force = layout.make_vector();
          assembly.grains.apply(u, force);
          interfaces.add_initial_stiffness_forces(u, force);
          // The end force from the copies before they are tied (after, each
          // copy carries its node's total).
          double end_force = 0;
          for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
            if (!layout.is_padding(s))
              for (unsigned int n = 0; n < 8; ++n)
                if (layout.cell(s)->vertex(n)[0] > length - 1e-9)
                  end_force += force[layout.offset(s, 0, n)];
          assembly.ties.sum_over_groups(force);

          const double face_force =
            sigma * width * width / (cells_per_grain * cells_per_grain);
          double worst_inner = 0;
          for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
            if (!layout.is_padding(s))
              for (unsigned int n = 0; n < 8; ++n)
                {
                  const double x = layout.cell(s)->vertex(n)[0];
                  if (x > 1e-9 && x < length - 1e-9)
                    worst_inner =
                      std::max(worst_inner,
                               std::abs(force[layout.offset(s, 0, n)]));
                }
          const std::string name =
            breakable ? "breakable slab grains" : "tied slab grains";
          if (breakable)
            {
              // Every inner face: (12 - 1) x 3 x 3 normal to x and
              // 12 x 3 x 2 normal to each of y and z.
              const unsigned int n_x  = n_grains * cells_per_grain,
                                 n_yz = cells_per_grain;
              const unsigned int inner_faces =
                (n_x - 1) * n_yz * n_yz + 2 * n_x * n_yz * (n_yz - 1);
              unsigned int inside = 0, typed = 0;
              for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
                for (unsigned int l = 0; l < simd_width; ++l)
                  {
                    const auto &face = interfaces.face(b, l);
                    if (face.area == 0)
                      continue;
                    const bool same = face.minus_material == face.plus_material;
                    inside += face.intragranular ? 1 : 0;
                    typed +=
                      face.intragranular == same &&
                          interfaces.properties().type(b, l) == (same ? 2u : 1u)
                        ? 1
                        : 0;
                  }
              check(assembly.ties.n_groups() == 0 &&
                      interfaces.n_faces() == inner_faces &&
                      inside == inner_faces - (n_grains - 1) * n_yz * n_yz &&
                      typed == inner_faces,
                    name + ": no ties, an interface on each of the " +
                      std::to_string(inner_faces) + " inner faces (" +
                      std::to_string(interfaces.n_faces()) + "), " +
                      std::to_string(inside) +
                      " inside grains, each of its type (" +
                      std::to_string(typed) + ")");
            }
          if (slab_grains)
            {
              if (!breakable)
                check(assembly.ties.n_groups() > 0 &&
                        interfaces.n_faces() ==
                          (n_grains - 1) * cells_per_grain * cells_per_grain,
                      "slab grains: interfaces only between grains (" +
                        std::to_string(interfaces.n_faces()) + " faces)");
              check(worst_inner < 1e-9 * face_force,
                    name +
                      ": every node off the ends is in "
                      "equilibrium (largest force " +
                      to_text(worst_inner / face_force) +
                      " of a face node's share)");
              const double end_displacement =
                eps * length + (n_layers - 1) * delta;
              // The internal force at the pulled end is the restoring -F.
              const double compliance = -end_displacement / end_force;
              const double expected =
                (length / M + (n_layers - 1) / k_t) / (width * width);
              check(std::abs(compliance / expected - 1) < 1e-6,
                    name + ": compliance of the bar and " +
                      std::to_string(n_layers - 1) +
                      " interface layers: " + to_text(compliance) +
                      " m/N, expected " + to_text(expected) + " (difference " +
                      to_text(compliance / expected - 1) + ", limit 1e-6)");
            }
          else
            check(worst_inner > 1e-2 * face_force,
                  "one-cell grains: the same field is not in equilibrium "
                  "(largest inner force " +
                    to_text(worst_inner / face_force) +
                    " of a face node's share), so the check above can fail");
        }

    // Voronoi grains on a distorted mesh: the patch test.
    dealii::Triangulation<3> distorted;
    dealii::GridGenerator::subdivided_hyper_rectangle(distorted,
                                                      {8, 6, 6},
                                                      dealii::Point<3>(0, 0, 0),
                                                      {0.04, 0.03, 0.03});
    dealii::GridTools::distort_random(0.25, distorted, true, 7);
    GrainMap::Parameters voronoi;
    voronoi.model            = GrainMap::Model::voronoi;
    voronoi.number_of_grains = 6;
    Assembly                      assembly(distorted, voronoi);
    const auto                   &layout = assembly.layout;
    dealii::SymmetricTensor<2, 3> strain;
    strain[0][0] = 1e-4;
    strain[1][1] = -3e-5;
    strain[0][1] = 4e-5;
    strain[1][2] = -1e-5;
    const dealii::SymmetricTensor<2, 3> exact =
      lambda * dealii::trace(strain) * dealii::unit_symmetric_tensor<3>() +
      2 * mu * strain;
    const auto u = assembly.nodal_field(
      [&](const dealii::Point<3> &x) { return strain * x; });
    const auto stresses = assembly.grains.cell_stresses(u);
    double     worst    = 0;
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        worst = std::max(worst, (stresses[s] - exact).norm() / exact.norm());
    check(worst < 1e-10,
          "Voronoi grains: a linear field gives the exact stress in every "
          "cell");
    AlignedDoubles force = layout.make_vector();
    assembly.grains.apply(u, force);
    assembly.ties.sum_over_groups(force);
    // A node is inside its grain if all cells at its vertex are of that
    // grain and it is off the outer boundary.
    std::map<unsigned int, std::set<std::uint64_t>> grains_at_vertex;
    for (const auto &cell : assembly.dofs.active_cell_iterators())
      for (const unsigned int v : cell->vertex_indices())
        grains_at_vertex[cell->vertex_index(v)].insert(
          assembly.grain_map.grain_id(cell));
    std::set<unsigned int> on_boundary;
    for (const auto &cell : assembly.dofs.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (cell->at_boundary(f))
          for (unsigned int v = 0; v < 4; ++v)
            on_boundary.insert(cell->face(f)->vertex_index(v));
    double       worst_inside = 0, scale = 0;
    unsigned int inside_nodes = 0;
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int n = 0; n < 8; ++n)
          {
            const unsigned int vertex = layout.cell(s)->vertex_index(n);
            for (unsigned int c = 0; c < 3; ++c)
              {
                const double f = std::abs(force[layout.offset(s, c, n)]);
                scale          = std::max(scale, f);
                if (grains_at_vertex[vertex].size() == 1 &&
                    on_boundary.count(vertex) == 0)
                  {
                    worst_inside = std::max(worst_inside, f);
                    inside_nodes += c == 0;
                  }
              }
          }
    check(inside_nodes > 100 && worst_inside < 1e-10 * scale,
          "Voronoi grains: no force at the " + std::to_string(inside_nodes) +
            " node copies inside a grain (largest " +
            to_text(worst_inside / scale) + " of the largest nodal force)");

    AlignedDoubles inverse_mass = layout.make_vector();
    const auto    &mass         = assembly.grains.lumped_mass();
    for (std::size_t i = 0; i < mass.size(); ++i)
      inverse_mass[i] = mass[i] > 0 ? 1. / mass[i] : 0.;
    assembly.ties.tie_inverse_mass(mass, inverse_mass);
    std::size_t tied_nodes = 0;
    for (unsigned int g = 0; g < assembly.ties.n_groups(); ++g)
      {
        const auto [first, end] = assembly.ties.members(g);
        double total            = 0;
        for (const std::uint32_t *m = first; m != end; ++m)
          total += mass[*m];
        bool same = true;
        for (const std::uint32_t *m = first; m != end; ++m)
          same = same && inverse_mass[*m] == inverse_mass[*first];
        tied_nodes +=
          same && std::abs(total * inverse_mass[*first] - 1) < 1e-14;
      }
    check(tied_nodes == assembly.ties.n_groups(),
          "every tied node has one inverse mass, one over its copies' sum (" +
            std::to_string(tied_nodes) + " nodes)");
  }

  /**
   * Grains/Modulus homogeneity index: a column of one-cell grains along x
   * whose moduli carry Weibull factors f_i, in uniaxial strain. The exact
   * static field has the strain sigma / (f_i M) in cell i and the opening
   * sigma / k_i at each interface, with k_i = 20 E_i / h from the harmonic
   * mean E_i of its two grains' factored moduli: every node off the ends is
   * then in equilibrium along x, and the end force gives the series
   * compliance sum h / (f_i M) + sum 1 / k_i. The factors have mean 1 and
   * the spread of their shape.
   */
  GRAINFRAC_UNIT_TEST(modulus_heterogeneity)
  {
    const unsigned int n_cells = 40;
    const double       length = 0.04, width = 0.001, h = length / n_cells;
    const double       E = 50e9, nu = 0.2;
    const double       lambda = E * nu / ((1 + nu) * (1 - 2 * nu)),
                 mu = E / (2 * (1 + nu)), M = lambda + 2 * mu;
    const double             sigma = 5e6;
    dealii::Triangulation<3> coarse;
    dealii::GridGenerator::subdivided_hyper_rectangle(coarse,
                                                      {n_cells, 1, 1},
                                                      {0, 0, 0},
                                                      {length, width, width});
    GrainMap::Parameters parameters;
    parameters.modulus_homogeneity_index = 2;
    parameters.modulus_seed              = 7;
    Assembly                 assembly(coarse, parameters);
    const auto              &layout = assembly.layout;
    dealii::ParameterHandler prm;
    InterfaceSet::StiffnessParameters::declare_parameters(prm);
    InterfaceSet::StiffnessParameters stiffness;
    stiffness.parse_parameters(prm);
    const InterfaceSet interfaces = assembly.interfaces(stiffness);

    // The factor of the cell at each position along x.
    std::vector<double>       factor(n_cells, 0.);
    std::vector<unsigned int> slot_of_cell(n_cells, 0);
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        {
          const unsigned int i =
            static_cast<unsigned int>(layout.cell(s)->center()[0] / h);
          factor[i]       = assembly.grains.modulus_factor(s);
          slot_of_cell[i] = s;
        }
    // Node positions of the exact field along x: cell i stretches by
    // sigma h / (f_i M), interface i (between cells i and i + 1) opens by
    // sigma / k_i.
    std::vector<double> left(n_cells, 0.);
    double              u = 0, expected = 0;
    for (unsigned int i = 0; i < n_cells; ++i)
      {
        left[i] = u;
        u += sigma * h / (factor[i] * M);
        expected += h / (factor[i] * M);
        if (i + 1 < n_cells)
          {
            const double E_i = 2 * factor[i] * E * factor[i + 1] * E /
                               (factor[i] * E + factor[i + 1] * E);
            const double k_i = stiffness.normal_stiffness_factor * E_i / h;
            u += sigma / k_i;
            expected += 1 / k_i;
          }
      }
    AlignedDoubles field = layout.make_vector();
    for (unsigned int i = 0; i < n_cells; ++i)
      {
        const unsigned int s = slot_of_cell[i];
        for (unsigned int n = 0; n < 8; ++n)
          {
            const double x = layout.cell(s)->vertex(n)[0] - i * h;
            field[layout.offset(s, 0, n)] =
              left[i] + x / h * sigma * h / (factor[i] * M);
          }
      }
    AlignedDoubles force = layout.make_vector();
    assembly.grains.apply(field, force);
    interfaces.add_initial_stiffness_forces(field, force);
    double end_force = 0, worst_inner = 0;
    for (unsigned int i = 0; i < n_cells; ++i)
      for (unsigned int n = 0; n < 8; ++n)
        {
          const double x = layout.cell(slot_of_cell[i])->vertex(n)[0];
          const double f = force[layout.offset(slot_of_cell[i], 0, n)];
          if (x > length - 1e-9)
            end_force += f;
          else if (x > 1e-9)
            worst_inner = std::max(worst_inner, std::abs(f));
        }
    const double node_share = sigma * width * width / 4;
    check(worst_inner < 1e-9 * node_share,
          "Weibull moduli (factors " +
            to_text(*std::min_element(factor.begin(), factor.end())) + " to " +
            to_text(*std::max_element(factor.begin(), factor.end())) +
            "): every node off the ends is in equilibrium (largest force " +
            to_text(worst_inner / node_share) + " of a node's share)");
    const double compliance = -u / end_force;
    check(std::abs(compliance / (expected / (width * width)) - 1) < 1e-9,
          "series compliance of the grains and interfaces with their own "
          "moduli: " +
            to_text(compliance) + " m/N, expected " +
            to_text(expected / (width * width)) + " (limit 1e-9)");

    // The factors over many grains: mean 1, coefficient of variation of a
    // Weibull law of shape 2, sqrt(Gamma(2) / Gamma(1.5)^2 - 1) = 0.523.
    const unsigned int  n = 20000;
    std::vector<double> draws(n);
    for (unsigned int k = 0; k < n; ++k)
      draws[k] = assembly.grain_map.modulus_factor_of_grain(k);
    const double mean     = std::accumulate(draws.begin(), draws.end(), 0.) / n;
    double       variance = 0;
    for (const double d : draws)
      variance += (d - mean) * (d - mean) / (n - 1);
    const double cv = std::sqrt(variance) / mean;
    check(std::abs(mean - 1) < 4 * 0.523 / std::sqrt(double(n)) &&
            std::abs(cv - 0.523) < 0.02,
          "modulus factors of " + std::to_string(n) + " grains: mean " +
            to_text(mean) + " (limit 1 +- " +
            to_text(4 * 0.523 / std::sqrt(double(n))) +
            "), coefficient of variation " + to_text(cv) +
            " (Weibull shape 2: 0.523 +- 0.02)");
  }

  GRAINFRAC_UNIT_TEST(voronoi_partition)
  {
    const MPI_Comm           world = MPI_COMM_WORLD;
    dealii::Triangulation<3> coarse;
    dealii::GridGenerator::subdivided_hyper_rectangle(coarse,
                                                      {24, 12, 12},
                                                      dealii::Point<3>(0, 0, 0),
                                                      {0.04, 0.02, 0.02});
    dealii::GridTools::distort_random(0.2, coarse, true, 3);

    double poisson_variation = 0;
    for (const double regularity : {0., 0.5})
      {
        GrainMap::Parameters parameters;
        parameters.model           = GrainMap::Model::voronoi;
        parameters.mean_grain_size = 0.006;
        parameters.regularity      = regularity;
        parameters.voronoi_seed    = 11;
        parameters.phase_fractions = {0.6, 0.3, 0.1};
        parameters.phase_seed      = 5;

        dealii::parallel::distributed::Triangulation<3> shared(world),
          alone(MPI_COMM_SELF);
        shared.copy_triangulation(coarse);
        alone.copy_triangulation(coarse);
        GrainMap on_ranks, on_one_rank;
        on_ranks.reinit(parameters, shared);
        on_one_rank.reinit(parameters, alone);

        unsigned long long compared = 0, differing = 0;
        for (const auto &cell : shared.active_cell_iterators())
          if (!cell->is_artificial())
            {
              const auto same = alone.create_cell_iterator(cell->id());
              ++compared;
              differing +=
                on_ranks.grain_id(cell) != on_one_rank.grain_id(same) ||
                cell->material_id() != same->material_id();
            }
        compared      = dealii::Utilities::MPI::sum(compared, world);
        differing     = dealii::Utilities::MPI::sum(differing, world);
        const auto &a = on_ranks.statistics(), &b = on_one_rank.statistics();
        const std::string label =
          "regularity " + to_text(regularity) + ", " +
          std::to_string(dealii::Utilities::MPI::n_mpi_processes(world)) +
          " ranks: ";
        check(differing == 0 && compared >= coarse.n_active_cells(),
              label + "grain and phase of all " + std::to_string(compared) +
                " owned and ghost cells as on one rank (" +
                std::to_string(differing) + " differ)");
        check(a.n_grains == b.n_grains &&
                a.mean_equivalent_diameter == b.mean_equivalent_diameter &&
                a.volume_variation == b.volume_variation &&
                a.phase_volume_fractions == b.phase_volume_fractions,
              label + "the same statistics, bit for bit");
        const double expected_grains =
          std::round(0.04 * 0.02 * 0.02 / (M_PI / 6 * std::pow(0.006, 3)));
        check(a.n_grains == expected_grains,
              label + std::to_string(a.n_grains) + " grains hold cells, " +
                to_text(expected_grains) + " requested");
        check(std::abs(a.mean_equivalent_diameter / 0.006 - 1) < 0.05,
              label + "mean equivalent grain diameter " +
                to_text(a.mean_equivalent_diameter) +
                " m, requested 0.006 m (limit 5 %)");
        // A phase misses its fraction by at most about one grain's volume.
        const double grain_share = 3. / a.n_grains;
        bool         fractions   = a.phase_volume_fractions.size() == 3;
        for (unsigned int p = 0; p < 3 && fractions; ++p)
          fractions = std::abs(a.phase_volume_fractions[p] -
                               parameters.phase_fractions[p]) < grain_share;
        check(fractions,
              label + "phase volume fractions " +
                to_text(a.phase_volume_fractions[0]) + ", " +
                to_text(a.phase_volume_fractions[1]) + ", " +
                to_text(a.phase_volume_fractions[2]) +
                " for 0.6, 0.3, 0.1 (within three mean grains)");
        if (regularity == 0)
          poisson_variation = a.volume_variation;
        else
          check(a.volume_variation < 0.85 * poisson_variation,
                label + "grain volumes vary by " +
                  to_text(100 * a.volume_variation) + " %, less than the " +
                  to_text(100 * poisson_variation) +
                  " % of the Poisson-Voronoi structure");
      }
  }
  // A specimen tied as one body (extrinsic insertion's start) and parted at
  // inserted faces: each vertex's copies form the groups of the cells that
  // intact faces through the vertex join, the same groups on every number
  // of ranks, whether the faces come in one split or in two.
  namespace
  {
    /** A group as the sorted (cell key, node) of its members. */
    using CanonicalGroup = std::vector<std::pair<std::uint64_t, unsigned int>>;

    /**
     * @p assembly on @p coarse, one grain a cell, every coincident node tied
     * (extrinsic insertion's start), with the default materials.
     */
    void
    tie_specimen(GrainAssembly                  &assembly,
                 const dealii::Triangulation<3> &coarse)
    {
      assembly.mesh().copy_triangulation(coarse);
      GrainMaterials           materials;
      dealii::ParameterHandler prm;
      GrainMaterials::declare_parameters(prm);
      materials.parse_parameters(prm);
      assembly.distribute(materials, true, GrainNodeTies::Scope::specimen);
    }

    /** Whether the face of key @p key is inserted in this test. */
    bool
    chosen_for_insertion(const std::uint64_t key, const double share)
    {
      return unit_interval(mix_bits(key + golden_gamma)) < share;
    }

    /**
     * The groups of a specimen-wide tie of @p coarse after splitting it at
     * the faces chosen_for_insertion() picks, in @p rounds calls of split()
     * with the chosen faces of ever larger shares; the groups of all ranks,
     * gathered on rank 0, each once; @p consistent says whether no node
     * copy is in two different groups on two ranks.
     */
    std::vector<CanonicalGroup>
    parted_groups(const dealii::Triangulation<3> &coarse,
                  const MPI_Comm                  communicator,
                  const std::vector<double>      &shares,
                  unsigned int                   &n_parted,
                  bool                           &consistent)
    {
      GrainAssembly assembly(communicator);
      tie_specimen(assembly, coarse);
      const auto &layout = assembly.layout();
      n_parted           = 0;
      for (const double share : shares)
        {
          std::vector<std::uint64_t> inserted;
          for (unsigned int s = 0; s < layout.n_slots(); ++s)
            if (!layout.is_padding(s))
              {
                const auto &cell = layout.cell(s);
                for (const unsigned int f : cell->face_indices())
                  if (!cell->at_boundary(f))
                    {
                      const unsigned int other = layout.slot(cell->neighbor(f));
                      if (other == DofLayout::invalid_slot ||
                          layout.cell_key(other) < layout.cell_key(s))
                        continue;
                      const std::uint64_t key = layout.cell_key(s) * 8 + f;
                      if (chosen_for_insertion(key, share))
                        inserted.push_back(key);
                    }
              }
          // As in a run: every rank gets every rank's keys.
          std::vector<std::uint64_t> all;
          for (const auto &part :
               dealii::Utilities::MPI::all_gather(communicator, inserted))
            all.insert(all.end(), part.begin(), part.end());
          std::sort(all.begin(), all.end());
          all.erase(std::unique(all.begin(), all.end()), all.end());
          n_parted += assembly.ties().split(all);
        }
      const auto &ties = assembly.ties();
      // Per group: its size, then (cell key, node) pairs.
      std::vector<std::uint64_t> flat;
      for (unsigned int g = 0; g < ties.n_groups(); ++g)
        {
          CanonicalGroup group;
          const auto [first, end] = ties.members(g);
          for (const std::uint32_t *m = first; m != end; ++m)
            {
              const auto [slot, node] = GrainNodeTies::slot_and_node(*m);
              group.emplace_back(layout.cell_key(slot), node);
            }
          std::sort(group.begin(), group.end());
          flat.push_back(group.size());
          for (const auto &[key, n] : group)
            {
              flat.push_back(key);
              flat.push_back(n);
            }
        }
      const auto gathered = dealii::Utilities::MPI::gather(communicator, flat);
      std::vector<CanonicalGroup> groups;
      for (const auto &part : gathered)
        for (std::size_t i = 0; i < part.size();)
          {
            const std::size_t size = std::size_t(part[i++]);
            CanonicalGroup    group;
            for (std::size_t k = 0; k < size; ++k, i += 2)
              group.emplace_back(part[i], unsigned(part[i + 1]));
            groups.push_back(group);
          }
      // Every rank's copy of each group, from all ranks: a copy of a node
      // must be in the same group on every rank that holds it.
      std::sort(groups.begin(), groups.end());
      groups.erase(std::unique(groups.begin(), groups.end()), groups.end());
      std::map<std::pair<std::uint64_t, unsigned int>, std::size_t> group_of;
      consistent = true;
      for (std::size_t g = 0; g < groups.size(); ++g)
        for (const auto &member : groups[g])
          consistent = group_of.emplace(member, g).second && consistent;
      return groups;
    }
  } // namespace

  GRAINFRAC_UNIT_TEST(specimen_ties_split)
  {
    const unsigned int rank =
      dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
    // A bar of 6 x 3 x 3 cells parted at its middle cross-section: every
    // vertex off that plane is one group of all its copies; on the plane,
    // the copies of each side form one group where a side has two or more:
    // the 4 inner vertices of the 4 x 4 plane and its 8 edge vertices part
    // into two groups each, its 4 corners (one copy a side) leave the ties.
    {
      dealii::Triangulation<3> bar;
      dealii::GridGenerator::subdivided_hyper_rectangle(bar,
                                                        {6, 3, 3},
                                                        dealii::Point<3>(),
                                                        {0.06, 0.03, 0.03});
      GrainAssembly assembly(MPI_COMM_WORLD);
      tie_specimen(assembly, bar);
      const auto                &layout = assembly.layout();
      std::vector<std::uint64_t> middle;
      for (unsigned int s = 0; s < layout.n_slots(); ++s)
        if (!layout.is_padding(s) &&
            std::abs(layout.cell(s)->center()[0] - 0.025) < 1e-9)
          {
            // The key is the minus (smaller-key) cell's and its face's.
            const auto        &cell  = layout.cell(s);
            const unsigned int other = layout.slot(cell->neighbor(1));
            if (other == DofLayout::invalid_slot)
              continue; // a ghost whose neighbour this rank does not hold
            middle.push_back(layout.cell_key(other) < layout.cell_key(s)
                               ? layout.cell_key(other) * 8 +
                                   cell->neighbor_of_neighbor(1)
                               : layout.cell_key(s) * 8 + 1);
          }
      std::sort(middle.begin(), middle.end());
      const auto count_groups = [&]() {
        unsigned long long counted = 0, copies = 0;
        const auto        &ties = assembly.ties();
        for (unsigned int g = 0; g < ties.n_groups(); ++g)
          {
            const auto [first, end] = ties.members(g);
            // Once, on the rank that owns the first member (members are in
            // key order).
            if (layout.is_ghost(GrainNodeTies::slot_and_node(*first).first))
              continue;
            ++counted;
            copies += end - first;
          }
        return std::make_pair(
          dealii::Utilities::MPI::sum(counted, MPI_COMM_WORLD),
          dealii::Utilities::MPI::sum(copies, MPI_COMM_WORLD));
      };
      const auto [before, copies_before] = count_groups();
      // Vertices of a 7 x 4 x 4 grid with more than one copy: all but the
      // 8 corners.
      check(before == 7 * 4 * 4 - 8 && copies_before == 6 * 3 * 3 * 8 - 8,
            "the whole bar tied: " + std::to_string(before) + " groups of " +
              std::to_string(copies_before) + " copies (expected 104 and 424)");
      const unsigned int parted =
        dealii::Utilities::MPI::sum(assembly.ties().split(middle) > 0 ? 1u : 0u,
                                    MPI_COMM_WORLD);
      const auto [after, copies_after] = count_groups();
      check(parted > 0 && after == before + 12 - 4 &&
              copies_after == copies_before - 4 * 2,
            "parted at the middle cross-section: " + std::to_string(after) +
              " groups of " + std::to_string(copies_after) +
              " copies (expected 112 and 416)");
      // Every group's members are on one side.
      bool one_side = true;
      for (unsigned int g = 0; g < assembly.ties().n_groups(); ++g)
        {
          const auto [first, end] = assembly.ties().members(g);
          const auto side         = [&](const std::uint32_t m) {
            return layout.cell(GrainNodeTies::slot_and_node(m).first)
                     ->center()[0] < 0.03;
          };
          for (const std::uint32_t *m = first; m != end; ++m)
            one_side = one_side && side(*m) == side(*first);
        }
      check(one_side, "no group joins copies across the parted section");
    }

    // Random faces of a flattened ball (cells of several orientations),
    // inserted in one split or in two: the groups gathered from all ranks
    // equal those of the same mesh on one rank.
    const auto   ball        = flattened_ball();
    unsigned int parted_here = 0, parted_serial = 0, parted_twice = 0;
    bool         consistent = false, consistent_twice = false, unused = false;
    const auto   groups =
      parted_groups(ball, MPI_COMM_WORLD, {0.3}, parted_here, consistent);
    const auto in_two_rounds = parted_groups(
      ball, MPI_COMM_WORLD, {0.1, 0.3}, parted_twice, consistent_twice);
    if (rank == 0)
      {
        check(consistent && consistent_twice,
              "every rank that holds a node copy has it in the same group");
        const auto serial =
          parted_groups(ball, MPI_COMM_SELF, {0.3}, parted_serial, unused);
        std::size_t tied_copies = 0;
        for (const auto &group : serial)
          tied_copies += group.size();
        check(parted_serial > 1000 && groups == serial,
              "the groups of " +
                std::to_string(
                  dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)) +
                " rank(s) are those of one (" + std::to_string(groups.size()) +
                " against " + std::to_string(serial.size()) + " groups, " +
                std::to_string(tied_copies) + " tied copies, " +
                std::to_string(parted_serial) + " groups parted)");
        check(in_two_rounds == serial,
              "split in two rounds (10 % of the faces, then 30 %) gives the "
              "groups of one round");
      }
  }

} // namespace
