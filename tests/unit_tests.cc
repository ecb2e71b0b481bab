// Unit tests of GrainFrac's library: each case asserts a numerical fact
// with a tolerance and returns non-zero when it fails.
//
//   grainfrac-unit-tests patch_test | pulse_shapes | parameter_defaults |
//                        face_orientation | cohesive_law | interface_types |
//                        batch_versus_point | weibull_field | exact_sum |
//                        mass_lumping | grain_ties | grain_boundary_planes |
//                        initial_crack_fraction | modulus_heterogeneity |
//                        voronoi_partition

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/utilities.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_dgq.h>
#include <deal.II/fe/fe_system.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <grainfrac/checkpoint/saved_state.h>
#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/error.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/core/key_hash.h>
#include <grainfrac/core/simulator.h>
#include <grainfrac/core/trilinear_geometry.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/grains/grain_map.h>
#include <grainfrac/grains/grain_node_ties.h>
#include <grainfrac/interfaces/interface_set.h>
#include <grainfrac/interfaces/mixed_mode_cohesive_law.h>
#include <grainfrac/loading/pulse_shape.h>
#include <grainfrac/time_integration/blended_mass.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>

using namespace GrainFrac;

namespace
{
  int failures = 0;

  void
  check(const bool condition, const std::string &what)
  {
    std::cout << (condition ? "ok: " : "FAILED: ") << what << std::endl;
    if (!condition)
      ++failures;
  }

  /** A p::d mesh of a box, optionally with randomly moved interior vertices. */
  struct Assembly
  {
    dealii::parallel::distributed::Triangulation<3> mesh;
    dealii::FESystem<3>                             fe;
    dealii::DoFHandler<3>                           dofs;
    GrainMaterials                                  materials;
    GrainMap                                        grain_map;
    DofLayout                                       layout;
    ElasticGrainOperator                            grains;
    GrainNodeTies                                   ties;

    explicit Assembly(const bool                       distorted,
                      const std::vector<unsigned int> &cells = {4, 3, 3},
                      const dealii::Point<3> &extent = {0.04, 0.03, 0.03})
        : mesh(MPI_COMM_WORLD)
        , fe(dealii::FE_DGQ<3>(1), 3)
    {
      dealii::Triangulation<3> coarse;
      dealii::GridGenerator::subdivided_hyper_rectangle(
        coarse, cells, dealii::Point<3>(0, 0, 0), extent);
      if (distorted)
        dealii::GridTools::distort_random(0.25, coarse, true, 42);
      build(coarse, true);
    }

    /**
     * The mesh @p coarse; the grain operator only with @p with_grains, so
     * that a test can watch its reinit() refuse a cell.
     */
    Assembly(const dealii::Triangulation<3> &coarse, const bool with_grains)
        : mesh(MPI_COMM_WORLD)
        , fe(dealii::FE_DGQ<3>(1), 3)
    {
      build(coarse, with_grains);
    }

    /** The interfaces between the grains, with @p stiffness. */
    InterfaceSet
    interfaces(const InterfaceSet::StiffnessParameters &stiffness) const
    {
      InterfaceSet set;
      set.reinit(layout, grains, materials, grain_map, stiffness);
      return set;
    }

    /** The mesh @p coarse with the grain structure of @p grain_parameters. */
    Assembly(const dealii::Triangulation<3> &coarse,
             const GrainMap::Parameters     &grain_parameters)
        : mesh(MPI_COMM_WORLD)
        , fe(dealii::FE_DGQ<3>(1), 3)
    {
      build(coarse, true, &grain_parameters);
    }

    void
    build(const dealii::Triangulation<3> &coarse,
          const bool                      with_grains,
          const GrainMap::Parameters     *grain_parameters = nullptr)
    {
      mesh.copy_triangulation(coarse);
      if (grain_parameters != nullptr)
        grain_map.reinit(*grain_parameters, mesh);
      dofs.reinit(mesh);
      dofs.distribute_dofs(fe);

      dealii::ParameterHandler prm;
      GrainMaterials::declare_parameters(prm);
      prm.enter_subsection("Grains");
      prm.set("Young's modulus", "50e9");
      prm.set("Poisson's ratio", "0.2");
      prm.leave_subsection();
      materials.parse_parameters(prm);

      DofLayout::SharesNodes shares_nodes;
      if (grain_map.ties_nodes())
        shares_nodes = [this](const DofLayout::CellIterator &a,
                              const DofLayout::CellIterator &b) {
          return grain_map.shares_nodes(a, b);
        };
      layout.reinit(dofs,
                    ElasticGrainOperator::classify_cells(dofs),
                    ElasticGrainOperator::n_categories,
                    shares_nodes);
      if (with_grains)
        grains.reinit(layout, materials, grain_map.modulus_factors());
      ties.reinit(layout, grain_map);
    }

    /** Sets u(x) at every node of every owned cell. */
    AlignedDoubles
    nodal_field(
      const std::function<dealii::Tensor<1, 3>(const dealii::Point<3> &)>
        &field) const
    {
      AlignedDoubles u = layout.make_vector();
      for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
        if (!layout.is_padding(s))
          for (unsigned int n = 0; n < 8; ++n)
            {
              const auto value = field(layout.cell(s)->vertex(n));
              for (unsigned int c = 0; c < 3; ++c)
                u[layout.offset(s, c, n)] = value[c];
            }
      return u;
    }
  };

  void
  patch_test()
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

  void
  pulse_shapes()
  {
    const auto make = [](const std::map<std::string, std::string> &entries) {
      dealii::ParameterHandler prm;
      PulseShape::declare_parameters(prm);
      prm.enter_subsection("Pulse");
      for (const auto &[entry, value] : entries)
        prm.set(entry, value);
      prm.leave_subsection();
      PulseShape pulse;
      pulse.parse_parameters(prm, "test");
      return pulse;
    };
    const double pi    = dealii::numbers::PI;
    const auto   close = [](const double a, const double b) {
      return std::abs(a - b) < 1e-14;
    };

    const auto half_sine = make(
      {{"Shape", "half-sine"}, {"Duration", "2e-5"}, {"Start time", "1e-6"}});
    check(close(half_sine.value(0.5e-6), 0.) &&
            close(half_sine.value(1e-6 + 5e-6), std::sin(pi / 4)) &&
            close(half_sine.value(1e-6 + 1e-5), 1.) &&
            close(half_sine.value(3e-5), 0.),
          "half-sine: 0 before the start, sin(pi t / T) during, 0 after");

    const auto triangle =
      make({{"Shape", "triangular"}, {"Rise time", "0"}, {"Duration", "4e-5"}});
    check(close(triangle.value(0.), 1.) && close(triangle.value(1e-5), 0.75) &&
            close(triangle.value(4e-5), 0.) && close(triangle.value(5e-5), 0.),
          "triangular with a sudden rise: 1 at once, linear decay to 0 at the "
          "duration");

    const auto trapezoid = make({{"Shape", "trapezoid"},
                                 {"Rise time", "1"},
                                 {"Hold time", "2"},
                                 {"Duration", "5"}});
    check(close(trapezoid.value(0.5), 0.5) && close(trapezoid.value(2), 1.) &&
            close(trapezoid.value(4), 0.5) && close(trapezoid.value(6), 0.),
          "trapezoid: rise, hold, fall");

    {
      std::ofstream table("pulse_shapes_table.csv");
      table << "# time (s), value\ntime,value\n0, 0\n1e-6, 2\n3e-6, -1\n";
    }
    const auto tabulated =
      make({{"Shape", "tabulated"}, {"File", "pulse_shapes_table.csv"}});
    check(close(tabulated.value(0.5e-6), 1.) &&
            close(tabulated.value(2e-6), 0.5) &&
            close(tabulated.value(5e-6), -1.),
          "tabulated: linear interpolation between rows, last value after");

    const auto ramp = make({{"Shape", "ramp"}, {"Rise time", "2"}});
    check(close(ramp.value(1), 0.5) && close(ramp.value(3), 1.),
          "ramp: linear rise, then 1");
  }

  void
  parameter_defaults()
  {
    // Lethe's check: printing the declared defaults and reading them back
    // reproduces them, so that every default is a valid value of its pattern.
    dealii::ParameterHandler prm;
    Simulator::declare_parameters(prm);
    std::ostringstream first;
    prm.print_parameters(first, dealii::ParameterHandler::ShortPRM);
    dealii::ParameterHandler again;
    Simulator::declare_parameters(again);
    std::istringstream input(first.str());
    again.parse_input(input, "defaults");
    std::ostringstream second;
    again.print_parameters(second, dealii::ParameterHandler::ShortPRM);
    check(first.str() == second.str(), "declared defaults read back unchanged");
    // The defaults also form a run that sets up and steps: with no load and
    // no initial velocity the specimen stays at rest, so every row of the
    // history has exactly zero kinetic and strain energy.
    const std::string folder = "parameter_defaults_output";
    prm.set("Output directory", folder);
    prm.enter_subsection("Time stepping");
    prm.set("Maximum number of steps", "5");
    prm.leave_subsection();
    prm.enter_subsection("Output");
    prm.set("Write solution", "false");
    prm.set("History interval", "0");
    prm.leave_subsection();
    bool ran = true;
    try
      {
        std::ostringstream used;
        prm.print_parameters(used, dealii::ParameterHandler::ShortPRM);
        Simulator simulator(prm, MPI_COMM_WORLD);
        simulator.run(used.str());
      }
    catch (const std::exception &error)
      {
        std::cout << error.what() << std::endl;
        ran = false;
      }
    check(ran, "the declared defaults form a run that sets up and steps");
    std::ifstream history(folder + "/history.csv");
    std::string   header, line;
    std::getline(history, header);
    const auto columns = dealii::Utilities::split_string_list(header);
    const auto kinetic =
      std::find(columns.begin(), columns.end(), "kinetic_energy");
    const auto strain =
      std::find(columns.begin(), columns.end(), "grain_strain_energy");
    unsigned int rows           = 0;
    double       largest_energy = -1;
    while (std::getline(history, line) && kinetic != columns.end() &&
           strain != columns.end())
      {
        const auto values = dealii::Utilities::split_string_list(line);
        largest_energy =
          std::max({largest_energy,
                    std::abs(std::stod(values[kinetic - columns.begin()])),
                    std::abs(std::stod(values[strain - columns.begin()]))});
        ++rows;
      }
    check(rows == 6 && largest_energy == 0,
          "the default run stays at rest: " + std::to_string(rows) +
            " history rows (6 expected), largest energy " +
            std::to_string(largest_energy) + " J (0 expected)");
  }

  void
  face_orientation()
  {
    Assembly                 assembly(true);
    InterfaceSet             interfaces;
    dealii::ParameterHandler prm;
    InterfaceSet::StiffnessParameters::declare_parameters(prm);
    InterfaceSet::StiffnessParameters parameters;
    parameters.parse_parameters(prm);
    interfaces.reinit(assembly.layout,
                      assembly.grains,
                      assembly.materials,
                      GrainMap(),
                      parameters);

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
    straight.reinit(structured.layout,
                    structured.grains,
                    structured.materials,
                    GrainMap(),
                    parameters);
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
   * Sets up the interfaces of @p assembly with the stiffness and interface
   * property entries of @p prm.
   */
  void
  reinit_interfaces(const Assembly           &assembly,
                    dealii::ParameterHandler &prm,
                    InterfaceSet             &interfaces)
  {
    InterfaceSet::StiffnessParameters stiffness;
    stiffness.parse_parameters(prm);
    InterfaceProperties::Parameters properties;
    properties.parse_parameters(prm);
    interfaces.reinit(assembly.layout,
                      assembly.grains,
                      assembly.materials,
                      GrainMap(),
                      stiffness,
                      properties);
  }

  /**
   * Declares the interface, interface property and cohesive-law entries in
   * @p prm (defaults) and sets up the interfaces of @p assembly with them.
   */
  void
  cohesive_interfaces(const Assembly           &assembly,
                      dealii::ParameterHandler &prm,
                      InterfaceSet             &interfaces)
  {
    InterfaceSet::StiffnessParameters::declare_parameters(prm);
    InterfaceProperties::Parameters::declare_parameters(prm);
    InterfaceLaws::MixedModeCohesiveLaw::declare_parameters(prm);
    reinit_interfaces(assembly, prm, interfaces);
  }

  /**
   * Two grains, one interface, driven through the real face loop: the plus
   * grain is moved rigidly by a jump history, and the traction is read back
   * from the nodal forces, T = -sum F_plus / A. Checks the single-interface
   * facts of the mixed-mode law.
   */
  void
  cohesive_law()
  {
    const double E = 50e9, h = 0.01; // Assembly's grains: E = 50 GPa, nu = 0.2
    Assembly     assembly(false, {2, 1, 1}, dealii::Point<3>(2 * h, h, h));
    dealii::ParameterHandler prm;
    InterfaceSet             interfaces;
    cohesive_interfaces(assembly, prm, interfaces);
    check(interfaces.n_faces() == 1, "two grains share one interface");
    const auto &face   = interfaces.face(0, 0);
    const auto &layout = assembly.layout;

    const double t_c = 10e6, c_c = 30e6, G_I = 50, G_II = 250;
    const double tan_phi = std::tan(35 * dealii::numbers::PI / 180);
    const double k_t = 20 * E / h, k_s = 20 * (E / 2.4) / h, area = face.area;
    check(std::abs(interfaces.stiffness(0, 0)[0] - k_t) < 1e-6 * k_t &&
            std::abs(interfaces.stiffness(0, 1)[0] - k_s) < 1e-6 * k_s,
          "k_t = 20 E / h and k_s = 20 mu / h");

    // A fresh law, then the traction at each jump of a history.
    InterfaceLaws::MixedModeCohesiveLaw law;
    const auto                          restart = [&]() {
      law = InterfaceLaws::MixedModeCohesiveLaw();
      law.parse_parameters(prm);
      law.initialize(interfaces);
    };
    const auto traction_at = [&](const dealii::Tensor<1, 3> &jump) {
      AlignedDoubles u = layout.make_vector(), force = layout.make_vector();
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int n = 0; n < 8; ++n)
          u[layout.offset(face.plus_slot, c, n)] = jump[c];
      law.add_all_forces(interfaces, u, force);
      dealii::Tensor<1, 3> t;
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int n = 0; n < 8; ++n)
          t[c] -= force[layout.offset(face.plus_slot, c, n)] / area;
      return t;
    };
    const auto energy = [&](const std::string &name) {
      return law.energies(interfaces, layout.make_vector()).at(name).value();
    };
    const auto close =
      [](const double a, const double b, const double tolerance) {
        return std::abs(a - b) <= tolerance * std::max(std::abs(b), 1e-300);
      };
    const dealii::Tensor<1, 3> n = interfaces.face_normal(0, 0);
    dealii::Tensor<1, 3>       tangent({0., 1., 0.});
    tangent -= (tangent * n) * n;
    tangent /= tangent.norm();

    // Jumps 0 < s_1 < ... up to @p last in @p steps equal increments, with
    // the kinks of the traction-separation curve added: the law books the
    // trapezoidal work of each increment, exact on the linear pieces.
    const auto path = [](const double               last,
                         const unsigned int         steps,
                         const std::vector<double> &kinks) {
      std::vector<double> jumps(kinks);
      for (unsigned int i = 1; i <= steps; ++i)
        jumps.push_back(last * i / steps);
      std::sort(jumps.begin(), jumps.end());
      return jumps;
    };

    // Pure opening.
    restart();
    const double       delta_ct = t_c / k_t, delta_ut = 2 * G_I / t_c;
    const double       peak = traction_at(delta_ct * n) * n;
    double             work = 0, previous_t = 0, previous_s = 0;
    bool               monotone_damage = true;
    double             previous_damage = 0;
    const unsigned int steps           = 4000;
    restart();
    for (const double s : path(1.2 * delta_ut, steps, {delta_ct, delta_ut}))
      {
        const double t = traction_at(s * n) * n;
        work += 0.5 * (t + previous_t) * (s - previous_s);
        previous_t = t;
        previous_s = s;
        const double D =
          law.state(0, 0, InterfaceLaws::MixedModeCohesiveLaw::damage, 0);
        monotone_damage = monotone_damage && D >= previous_damage;
        previous_damage = D;
      }
    check(close(peak, t_c, 1e-9),
          "pure opening: the traction peaks at t_c at delta_ct");
    check(close(energy("fracture_dissipation_tension"), G_I * area, 1e-6),
          "pure opening dissipates G_I (law's account)");
    check(close(work, G_I, 1e-3),
          "the work of the traction-separation curve is G_I");
    check(monotone_damage, "damage never decreases while opening");

    restart();
    const double near_end = 0.999 * delta_ut;
    check(close(traction_at(near_end * n) * n,
                t_c * (delta_ut - near_end) / (delta_ut - delta_ct),
                1e-6),
          "pure opening: linear softening to zero at delta_ut = 2 G_I / t_c");

    // Unloading is secant and does not change the damage.
    restart();
    const double s1 = 0.3 * delta_ut;
    traction_at(s1 * n);
    const double D1 =
      law.state(0, 0, InterfaceLaws::MixedModeCohesiveLaw::damage, 0);
    const double t_half = traction_at(0.5 * s1 * n) * n;
    check(D1 > 0 && D1 < 1 && close(t_half, (1 - D1) * k_t * 0.5 * s1, 1e-9) &&
            law.state(0, 0, InterfaceLaws::MixedModeCohesiveLaw::damage, 0) ==
              D1,
          "unloading follows the secant (1 - D) k_t and keeps D");

    // Compression never damages.
    restart();
    const dealii::Tensor<1, 3> squeezed = traction_at(-50 * delta_ct * n);
    check(law.state(0, 0, InterfaceLaws::MixedModeCohesiveLaw::damage, 0) ==
              0 &&
            close(squeezed * n, -k_t * 50 * delta_ct, 1e-12),
          "compression: penalty contact, no damage");

    // Pure shear under a normal stress.
    restart();
    const double sigma_n = 20e6, closing = sigma_n / k_t;
    const double tau_max = c_c + sigma_n * tan_phi;
    const double delta_c = tau_max / k_s, delta_us = 2 * G_II / tau_max;
    double       shear_peak = 0, shear_work = 0;
    previous_t = previous_s = 0;
    for (unsigned int i = 1; i <= steps; ++i)
      {
        const double s = 1.5 * delta_us * i / steps;
        const double t = traction_at(-closing * n + s * tangent) * tangent;
        shear_peak     = std::max(shear_peak, t);
        if (s <= delta_us)
          shear_work += 0.5 * (t + previous_t) * (s - previous_s);
        previous_t = t;
        previous_s = s;
      }
    const double at_peak = [&]() {
      restart();
      return traction_at(-closing * n + delta_c * tangent) * tangent;
    }();
    check(close(at_peak, tau_max, 1e-9) && shear_peak <= tau_max * (1 + 1e-9),
          "shear under sigma_n peaks at c_c + sigma_n tan(phi_c)");
    check(close(shear_work, G_II, 1e-3),
          "the work of the shear traction-separation curve is G_II");
    restart();
    for (const double s : path(1.5 * delta_us, steps, {delta_c, delta_us}))
      traction_at(-closing * n + s * tangent);
    check(close(energy("fracture_dissipation_shear"), G_II * area, 1e-6),
          "pure shear dissipates G_II (law's account)");
    check(law.state(
            0, 0, InterfaceLaws::MixedModeCohesiveLaw::failure_mode, 0) == 2,
          "the failed point is classified as a shear crack");
    const double sliding =
      traction_at(-closing * n + 2 * delta_us * tangent) * tangent;
    check(close(sliding, tan_phi * sigma_n, 1e-9),
          "after failure the shear traction is tan(phi_r) sigma_n");
    check(energy("friction_dissipation") > 0, "sliding dissipates by friction");
  }

  /**
   * Interface types chosen by the materials of the two grains: three grains
   * in a row with materials 0, 0, 1 and a weaker type for the pair 0-1. An
   * opening of 1.5 times the critical separation of the weak type damages
   * the 0-1 interface and leaves the 0-0 one intact, and the 0-1 interface
   * peaks at its own tensile strength.
   */
  void
  interface_types()
  {
    const double h = 0.01;
    Assembly     assembly(false, {3, 1, 1}, dealii::Point<3>(3 * h, h, h));
    for (const auto &cell : assembly.mesh.active_cell_iterators())
      cell->set_material_id(cell->center()[0] > 2 * h ? 1 : 0);
    dealii::ParameterHandler prm;
    InterfaceSet             interfaces;
    cohesive_interfaces(assembly, prm, interfaces);
    prm.set("Tensile strength", "10e6, 4e6");
    prm.set("Interface types", "1-0: 1");
    reinit_interfaces(assembly, prm, interfaces);
    check(interfaces.n_faces() == 2, "three grains in a row share two faces");

    const auto  &layout      = assembly.layout;
    const double k_t         = interfaces.stiffness(0, 0)[0];
    const auto   open_beyond = [&](InterfaceLaws::MixedModeCohesiveLaw &law,
                                 const double                         x,
                                 const double                         jump) {
      AlignedDoubles u = layout.make_vector(), force = layout.make_vector();
      for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
        if (!layout.is_padding(s) && layout.cell(s)->center()[0] > x)
          for (unsigned int n = 0; n < 8; ++n)
            u[layout.offset(s, 0, n)] = jump;
      law.add_all_forces(interfaces, u, force);
      double pulled = 0; // force on the moved part, opposing the opening
      for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
        if (!layout.is_padding(s) && layout.cell(s)->center()[0] > x)
          for (unsigned int n = 0; n < 8; ++n)
            pulled -= force[layout.offset(s, 0, n)];
      return pulled / (h * h);
    };
    unsigned int weak_lane = 0, strong_lane = 0;
    for (unsigned int l = 0; l < 2; ++l)
      (interfaces.face(0, l).plus_material !=
           interfaces.face(0, l).minus_material
         ? weak_lane
         : strong_lane) = l;

    for (const double x : {h, 2 * h})
      {
        InterfaceLaws::MixedModeCohesiveLaw law;
        law.parse_parameters(prm);
        law.initialize(interfaces);
        const bool weak = x > 1.5 * h;
        check(interfaces.properties().type(0, weak ? weak_lane : strong_lane) ==
                (weak ? 1u : 0u),
              std::string("the ") + (weak ? "0-1" : "0-0") +
                " interface has type " + (weak ? "1" : "0"));
        // The largest traction on a path to 1.5 delta_c of the weak type,
        // through delta_c itself: 4 MPa for the weak type, 6 MPa (still
        // elastic) for the strong one.
        double peak = 0;
        for (unsigned int i = 1; i <= 30; ++i)
          peak = std::max(peak, open_beyond(law, x, 0.05 * i * 4e6 / k_t));
        const double expected = weak ? 4e6 : 1.5 * 4e6;
        check(std::abs(peak - expected) < 1e-9 * expected,
              std::string("the ") + (weak ? "0-1" : "0-0") +
                " interface peaks at " + std::to_string(peak) + " Pa (" +
                (weak ? "its own t_c = 4 MPa" : "elastic, t_c = 10 MPa") + ")");
        const double D = law.state(0,
                                   0,
                                   InterfaceLaws::MixedModeCohesiveLaw::damage,
                                   weak ? weak_lane : strong_lane);
        check(weak ? D > 0 : D == 0,
              std::string("1.5 delta_c of the weak type ") +
                (weak
                   ? "damages the 0-1 interface (D = " + std::to_string(D) + ")"
                   : "leaves the 0-0 interface intact"));
      }

    prm.set("Interface types", "0-1: 2");
    bool refused = false;
    try
      {
        reinit_interfaces(assembly, prm, interfaces);
        InterfaceLaws::MixedModeCohesiveLaw law;
        law.parse_parameters(prm);
        law.initialize(interfaces);
      }
    catch (const InputError &error)
      {
        refused =
          std::string(error.what()).find("names type 2") != std::string::npos;
      }
    check(refused, "a pair mapped to an undefined type is refused by name");
  }

  /**
   * The batched law (elastic fast path and the whole law on a batch) and
   * the scalar evaluate_point() are one law: over a random displacement
   * history that damages, breaks and closes interfaces, with Weibull
   * strengths and two interface types, the state of every point (kappa, D,
   * failure mode, slip) and the dissipated energies agree to 1e-12.
   */
  void
  batch_versus_point()
  {
    using Law = InterfaceLaws::MixedModeCohesiveLaw;
    Assembly assembly(true, {6, 4, 4}, dealii::Point<3>(0.006, 0.004, 0.004));
    for (const auto &cell : assembly.mesh.active_cell_iterators())
      cell->set_material_id(cell->center()[0] > 0.003 ? 1 : 0);
    dealii::ParameterHandler prm;
    InterfaceSet             interfaces;
    cohesive_interfaces(assembly, prm, interfaces);
    prm.set("Tensile strength", "10e6, 6e6");
    prm.set("Interface types", "0-1: 1");
    prm.enter_subsection("Weibull");
    prm.set("Homogeneity index", "2");
    prm.set("Draw per", "point");
    prm.leave_subsection();
    reinit_interfaces(assembly, prm, interfaces);
    Law law;
    law.parse_parameters(prm);
    law.initialize(interfaces);

    constexpr unsigned int W = simd_width, P = InterfaceSet::points_per_face;
    std::vector<double>    point_state(std::size_t(interfaces.n_batches()) * P *
                                      W * Law::n_state_variables,
                                    0.);
    double                 point_dissipation[3] = {0, 0, 0};
    const double           k_t                  = interfaces.stiffness(0, 0)[0];
    const double           onset                = 10e6 / k_t;
    const double           final_separation     = 2 * 50 / 10e6;
    double                 worst                = 0;
    unsigned int           damaged = 0, broken = 0, early_damaged = 0;
    AlignedDoubles         force = assembly.layout.make_vector();
    for (unsigned int step = 0; step < 40; ++step)
      {
        // Elastic and just beyond the onset for 20 steps (the elastic path
        // and the first inelastic steps after it), then growing to 0.08
        // times the final separation; squeezed every fifth step.
        const double amplitude =
          (step < 20 ? onset * 0.005 * step
                     : final_separation * 0.004 * (step - 19)) *
          (step % 5 == 4 ? -1 : 1);
        // Each grain moves by its own rigid translation, so the jumps vary
        // from face to face and point to point (through the distortion).
        AlignedDoubles u = assembly.layout.make_vector();
        for (unsigned int s = 0; s < assembly.layout.n_owned_slots(); ++s)
          if (!assembly.layout.is_padding(s))
            for (unsigned int n = 0; n < 8; ++n)
              {
                const auto x      = assembly.layout.cell(s)->vertex(n);
                const auto centre = assembly.layout.cell(s)->center();
                for (unsigned int c = 0; c < 3; ++c)
                  u[assembly.layout.offset(s, c, n)] =
                    amplitude *
                    std::sin(3e3 * (c + 1) * centre[0] + 5e3 * centre[1] +
                             2e3 * (c + 2) * centre[2] + 1e2 * x[0] + step);
              }
        law.add_all_forces(interfaces, u, force);
        InterfaceKernel::visit_points(
          interfaces,
          u,
          [&](const unsigned int                      b,
              const unsigned int                      q,
              const InterfaceKernel::PointKinematics &point) {
            for (unsigned int l = 0; l < W; ++l)
              {
                if (interfaces.count_weight(b)[l] == 0)
                  continue;
                const auto input = law.point_input(b, q, l, point);
                double    *state =
                  point_state.data() +
                  ((std::size_t(b) * P + q) * W + l) * Law::n_state_variables;
                double     traction[3];
                const auto dissipated =
                  law.evaluate_point(input, state, 1, traction);
                const double area = interfaces.jxw(b, q)[l];
                point_dissipation[0] += dissipated.tension * area;
                point_dissipation[1] += dissipated.shear * area;
                point_dissipation[2] += dissipated.friction * area;
                // kappa, D, mode, slip (3), and the last stored energy.
                const double energy_scale = 0.5 * k_t * onset * onset;
                const std::pair<unsigned int, double> compared[] = {
                  {Law::kappa, onset},
                  {Law::damage, 1},
                  {Law::failure_mode, 1},
                  {Law::slip_x, onset},
                  {Law::slip_y, onset},
                  {Law::slip_z, onset},
                  {Law::previous_stored_energy, energy_scale}};
                for (const auto &[variable, scale] : compared)
                  // The elastic path keeps only kappa and the jump of an
                  // intact point; its stored energy follows from the jump.
                  if (variable != Law::previous_stored_energy ||
                      state[Law::damage] > 0)
                    worst =
                      std::max(worst,
                               std::abs(law.state(b, q, variable, l) -
                                        state[variable]) /
                                 std::max(scale, std::abs(state[variable])));
                if (step == 19)
                  early_damaged += state[Law::damage] > 0;
                if (step == 39)
                  {
                    damaged += state[Law::damage] > 0;
                    broken += state[Law::damage] >= 1;
                  }
              }
          });
      }
    std::map<std::string, double> energies;
    for (const auto &[name, sum] : law.energies(interfaces, force))
      energies[name] = sum.value();
    const double dissipation_scale =
      std::abs(energies.at("fracture_dissipation_tension")) +
      std::abs(energies.at("fracture_dissipation_shear")) +
      std::abs(energies.at("friction_dissipation"));
    const double dissipation_difference =
      std::abs(energies.at("fracture_dissipation_tension") -
               point_dissipation[0]) +
      std::abs(energies.at("fracture_dissipation_shear") -
               point_dissipation[1]) +
      std::abs(energies.at("friction_dissipation") - point_dissipation[2]);
    check(early_damaged > 0 && early_damaged < damaged / 2 && broken > 20,
          "the history damages " + std::to_string(early_damaged) +
            " points in its first 20 steps, " + std::to_string(damaged) +
            " in all, and breaks " + std::to_string(broken));
    check(worst < 1e-12,
          "batched and point law have the same state (largest difference " +
            to_text(worst) + ")");
    check(dissipation_difference < 1e-12 * dissipation_scale,
          "and dissipate the same energy (" + to_text(dissipation_scale) +
            " J)");
  }

  /**
   * The Weibull strength field over 13,480 interfaces passes a
   * Kolmogorov-Smirnov test against the target distribution at the 1 %
   * level, in both conventions.
   */
  void
  weibull_field()
  {
    Assembly assembly(false, {24, 20, 10}, dealii::Point<3>(0.024, 0.02, 0.01));
    dealii::ParameterHandler prm;
    InterfaceSet             interfaces;
    cohesive_interfaces(assembly, prm, interfaces);
    check(interfaces.n_faces() >= 10000,
          "the field has " + std::to_string(interfaces.n_faces()) +
            " interfaces");

    const double lambda = 3;
    for (const std::string convention : {"scale", "mean"})
      {
        prm.enter_subsection("Weibull");
        prm.set("Homogeneity index", "3");
        prm.set("Seed", "7");
        prm.set("Convention", convention);
        prm.leave_subsection();
        reinit_interfaces(assembly, prm, interfaces);
        const auto         &properties = interfaces.properties();
        std::vector<double> factors;
        bool                same_on_all_points = true;
        for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
          for (unsigned int l = 0; l < simd_width; ++l)
            if (interfaces.face(b, l).area > 0)
              {
                factors.push_back(properties.strength_factor(b, 0, l));
                for (unsigned int q = 1; q < 4; ++q)
                  same_on_all_points =
                    same_on_all_points &&
                    properties.strength_factor(b, q, l) == factors.back();
              }
        std::sort(factors.begin(), factors.end());
        const double n = factors.size();
        const double scale =
          convention == "mean" ? std::tgamma(1 + 1 / lambda) : 1.;
        double ks = 0;
        for (std::size_t i = 0; i < factors.size(); ++i)
          {
            const double F =
              1 - std::exp(-std::pow(factors[i] * scale, lambda));
            ks = std::max({ks, std::abs(F - i / n), std::abs(F - (i + 1) / n)});
          }
        const double critical = 1.628 / std::sqrt(n);
        check(ks < critical,
              convention +
                " convention: Kolmogorov-Smirnov D = " + std::to_string(ks) +
                " below the 1 % value " + std::to_string(critical));
        double mean = 0;
        for (const double f : factors)
          mean += f / n;
        const double expected_mean =
          convention == "mean" ? 1. : std::tgamma(1 + 1 / lambda);
        check(std::abs(mean - expected_mean) < 0.01,
              convention + " convention: mean factor " + std::to_string(mean) +
                " (expected " + std::to_string(expected_mean) + ")");
        check(same_on_all_points, "one strength per interface by default");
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
  void
  mass_lumping()
  {
    const auto folded  = one_folded_cell(0.6);
    const auto density = folded->materials.material(0).density;
    folded->grains.reinit(folded->layout, folded->materials);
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
        inverted->grains.reinit(inverted->layout, inverted->materials);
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
   * ExactSum: the sum is exact, rounded once, and does not depend on the
   * order of the terms or on how they are split into partial sums.
   */
  void
  exact_sum()
  {
    const auto sum_of = [](const std::vector<double> &terms) {
      ExactSum sum;
      for (const double term : terms)
        sum += term;
      return sum.value();
    };
    check(sum_of({1e300, 1., -1e300}) == 1.,
          "1e300 + 1 - 1e300 = 1 exactly (a double sum gives 0)");
    check(sum_of({-1.5, 0.25}) == -1.25, "-1.5 + 0.25 = -1.25");
    check(sum_of({1., std::ldexp(1., -53), std::ldexp(1., -80)}) ==
            1. + std::ldexp(1., -52),
          "1 + 2^-53 + 2^-80 rounds once, up to 1 + 2^-52 (a double sum "
          "gives 1)");
    check(sum_of({5e-324, 5e-324}) == 1e-323 && sum_of({}) == 0.,
          "subnormal terms and the empty sum");
    check(std::isnan(sum_of({1., std::nan("")})) &&
            sum_of({1., HUGE_VAL}) == HUGE_VAL &&
            std::isnan(sum_of({HUGE_VAL, -HUGE_VAL})),
          "NaN and infinite terms make the sum NaN or infinite");

    // Terms of every magnitude and sign, in four orders and as three
    // partial sums (three ranks), added entry-wise through their states.
    std::vector<double> terms;
    std::uint64_t       bits = 12345;
    for (unsigned int i = 0; i < 100000; ++i)
      {
        bits                = mix_bits(bits + golden_gamma);
        const double digits = unit_interval(bits) - 0.5;
        terms.push_back(std::ldexp(digits, int(bits % 1200) - 600));
      }
    const double forward  = sum_of(terms);
    auto         reversed = terms;
    std::reverse(reversed.begin(), reversed.end());
    auto sorted = terms;
    std::sort(sorted.begin(), sorted.end());
    auto by_magnitude = terms;
    std::sort(by_magnitude.begin(),
              by_magnitude.end(),
              [](const double a, const double b) {
                return std::abs(a) < std::abs(b);
              });
    ExactSum parts[3];
    for (std::size_t i = 0; i < terms.size(); ++i)
      parts[mix_bits(i) % 3] += terms[i];
    std::vector<double> summed_states(ExactSum::n_state_values, 0.);
    for (const auto &part : parts)
      {
        const auto state = part.state();
        for (unsigned int k = 0; k < state.size(); ++k)
          summed_states[k] += state[k];
      }
    ExactSum from_states;
    from_states.set_state(summed_states);
    ExactSum combined = parts[0];
    combined += parts[1];
    combined += parts[2];
    check(sum_of(reversed) == forward && sum_of(sorted) == forward &&
            sum_of(by_magnitude) == forward && combined.value() == forward &&
            from_states.value() == forward,
          "10^5 terms from 1e-181 to 1e180: the same bits in four orders, "
          "as three partial sums and through the sum of their states");

    // Multiples of 2^-10 below 2^20: a double sum of them is exact too.
    double              plain = 0;
    std::vector<double> exact_terms;
    for (unsigned int i = 0; i < 100000; ++i)
      {
        bits = mix_bits(bits + golden_gamma);
        exact_terms.push_back(std::ldexp(double(bits % (1u << 30)), -10) *
                              (bits >> 63 ? -1 : 1));
        plain += exact_terms.back();
      }
    check(sum_of(exact_terms) == plain,
          "a sum that doubles hold exactly: ExactSum gives the same value");
  }


  /**
   * A checkpoint keeps every double exactly: exact_text writes 17
   * significant digits and exact_value reads them back to the same bits,
   * subnormals included (strtod flags their underflow with ERANGE; a
   * restart of a wave problem failed on one before the wave's front had
   * arrived), while text that is not a number, or overflows, is refused
   * with the entry's name.
   */
  void
  saved_state_values()
  {
    const std::vector<double> values = {
      1. / 3.,
      -0.,
      8.1362278265235061e-313,
      std::numeric_limits<double>::denorm_min(),
      -std::numeric_limits<double>::min(),
      std::numeric_limits<double>::max(),
      HUGE_VAL,
      6.02214076e23};
    const auto read = exact_values(exact_text(values), "values");
    bool       same = read.size() == values.size();
    for (std::size_t i = 0; same && i < values.size(); ++i)
      same = std::memcmp(&read[i], &values[i], sizeof(double)) == 0;
    check(same,
          "8 doubles (1/3, -0, two subnormals, -DBL_MIN, DBL_MAX, inf, "
          "N_A) back to the same bits");
    for (const std::string text : {"1e999", "-1e400", "0.5x", "", "abc"})
      {
        std::string message;
        try
          {
            exact_value(text, "summary_values");
          }
        catch (const InputError &error)
          {
            message = error.what();
          }
        check(message.find("`summary_values' holds `" + text + "'") !=
                std::string::npos,
              "`" + text + "' is refused, naming the entry");
      }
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
  void
  grain_ties()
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
  void
  grain_boundary_planes()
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
              assembly.grain_map.reinit(voronoi, assembly.mesh);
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
  void
  initial_crack_fraction()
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
  void
  modulus_heterogeneity()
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

  void
  voronoi_partition()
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
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize           mpi(argc, argv, 1);
  const std::map<std::string, std::function<void()>> cases = {
    {"patch_test", patch_test},
    {"pulse_shapes", pulse_shapes},
    {"parameter_defaults", parameter_defaults},
    {"face_orientation", face_orientation},
    {"cohesive_law", cohesive_law},
    {"interface_types", interface_types},
    {"batch_versus_point", batch_versus_point},
    {"weibull_field", weibull_field},
    {"exact_sum", exact_sum},
    {"saved_state_values", saved_state_values},
    {"mass_lumping", mass_lumping},
    {"grain_ties", grain_ties},
    {"grain_boundary_planes", grain_boundary_planes},
    {"initial_crack_fraction", initial_crack_fraction},
    {"modulus_heterogeneity", modulus_heterogeneity},
    {"voronoi_partition", voronoi_partition}};
  if (argc != 2 || cases.count(argv[1]) == 0)
    {
      std::cerr
        << "usage: grainfrac-unit-tests patch_test|pulse_shapes|"
           "parameter_defaults|face_orientation|cohesive_law|interface_types|"
           "batch_versus_point|"
           "weibull_field|exact_sum|mass_lumping|grain_ties|"
           "grain_boundary_planes|initial_crack_fraction|"
           "modulus_heterogeneity|voronoi_partition"
        << std::endl;
      return 2;
    }
  try
    {
      cases.at(argv[1])();
    }
  catch (const std::exception &error)
    {
      std::cout << "FAILED with an exception: " << error.what() << std::endl;
      return 1;
    }
  return failures == 0 ? 0 : 1;
}
