// Unit tests of GrainFrac's library: each case asserts a numerical fact
// with a tolerance and returns non-zero when it fails.
//
//   grainfrac-unit-tests patch_test | pulse_shapes | parameter_defaults |
//                        face_orientation

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_dgq.h>
#include <deal.II/fe/fe_system.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/simulator.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/interfaces/interface_set.h>
#include <grainfrac/loading/pulse_shape.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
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
    DofLayout                                       layout;
    ElasticGrainOperator                            grains;

    explicit Assembly(const bool distorted)
        : mesh(MPI_COMM_WORLD)
        , fe(dealii::FE_DGQ<3>(1), 3)
    {
      dealii::Triangulation<3> coarse;
      dealii::GridGenerator::subdivided_hyper_rectangle(
        coarse,
        {4, 3, 3},
        dealii::Point<3>(0, 0, 0),
        dealii::Point<3>(0.04, 0.03, 0.03));
      if (distorted)
        dealii::GridTools::distort_random(0.25, coarse, true, 42);
      mesh.copy_triangulation(coarse);
      dofs.reinit(mesh);
      dofs.distribute_dofs(fe);

      dealii::ParameterHandler prm;
      GrainMaterials::declare_parameters(prm);
      prm.enter_subsection("Grains");
      prm.set("Young's modulus", "50e9");
      prm.set("Poisson's ratio", "0.2");
      prm.leave_subsection();
      materials.parse_parameters(prm);

      layout.reinit(dofs,
                    ElasticGrainOperator::classify_cells(dofs),
                    ElasticGrainOperator::n_categories);
      grains.reinit(layout, materials);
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
        const double energy   = assembly.grains.strain_energy(u);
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
    bool constructed = true;
    try
      {
        Simulator simulator(prm, MPI_COMM_WORLD);
      }
    catch (const std::exception &error)
      {
        std::cout << error.what() << std::endl;
        constructed = false;
      }
    check(constructed, "the declared defaults form a valid run");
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
          const auto &minus = assembly.layout.cell(face.minus_slot);
          const auto &plus  = assembly.layout.cell(face.plus_slot);
          outward = outward && std::abs(face.normal.norm() - 1) < 1e-12 &&
                    (face.normal * (plus->center() - minus->center()) > 0);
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
          worst_normal =
            std::max(worst_normal,
                     (face.normal - centres / centres.norm()).norm());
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
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize           mpi(argc, argv, 1);
  const std::map<std::string, std::function<void()>> cases = {
    {"patch_test", patch_test},
    {"pulse_shapes", pulse_shapes},
    {"parameter_defaults", parameter_defaults},
    {"face_orientation", face_orientation}};
  if (argc != 2 || cases.count(argv[1]) == 0)
    {
      std::cerr << "usage: grainfrac-unit-tests patch_test|pulse_shapes|"
                   "parameter_defaults|face_orientation"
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
