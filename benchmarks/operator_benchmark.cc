// grainfrac-benchmark: the cost of one explicit step of elastic grains bonded
// on every interior face, against references measured in the same run on the
// same mesh. Two cases: "elastic" (the linear interface law) and "fracture"
// (the mixed-mode cohesive law, interfaces damaging and breaking during the
// run). References:
//
//  - "reference": the textbook deal.II way, forces evaluated each step by a
//    loop over cells with FEValues and over interior faces with
//    FEInterfaceValues (as step-74 assembles), applied to a vector;
//  - "sparse": the assembled sparse stiffness (grains and interfaces) times
//    the vector (elastic case only; null in the fracture case).
//
// All compute the same forces; the benchmark checks it. Each case
// prints one JSON line. Times are the best of three repetitions; every
// figure is a full step: force evaluation plus the central-difference
// update of velocity and displacement.
//
// Usage: grainfrac-benchmark [--cells-along-bar N] [--steps S]

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_dgq.h>
#include <deal.II/fe/fe_interface_values.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>

#include <deal.II/grid/grid_generator.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/key_hash.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/interfaces/interface_set.h>
#include <grainfrac/interfaces/linear_elastic_law.h>
#include <grainfrac/interfaces/mixed_mode_cohesive_law.h>
#include <grainfrac/time_integration/central_difference.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <sstream>
#include <string>

using namespace GrainFrac;

namespace
{
  constexpr double youngs_modulus = 60e9, poissons_ratio = 0.25, density = 2700;
  constexpr double stiffness_factor = 20;

  double
  seconds_since(const std::chrono::steady_clock::time_point &start)
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         start)
      .count();
  }

  /** Best of three runs of @p body, in seconds. */
  template <typename Body>
  double
  best_of_three(const Body &body)
  {
    double best = 1e300;
    for (unsigned int repetition = 0; repetition < 3; ++repetition)
      {
        const auto start = std::chrono::steady_clock::now();
        body();
        best = std::min(best, seconds_since(start));
      }
    return best;
  }

  double
  hashed_value(const std::uint64_t key)
  {
    return unit_interval(mix_bits(key)) - 0.5;
  }

  /** The linear interface law of GrainFrac in the textbook form. */
  dealii::Tensor<2, 3>
  interface_stiffness(const dealii::Tensor<1, 3> &normal,
                      const double                k_t,
                      const double                k_s)
  {
    return k_s * dealii::unit_symmetric_tensor<3>() +
           (k_t - k_s) * dealii::outer_product(normal, normal);
  }

  /** k_t and k_s of a face as InterfaceSet computes them (same material). */
  std::pair<double, double>
  face_stiffness(const double volume_minus,
                 const double volume_plus,
                 const double area)
  {
    const double h  = std::min(volume_minus, volume_plus) / area;
    const double mu = youngs_modulus / (2 * (1 + poissons_ratio));
    return {stiffness_factor * youngs_modulus / h, stiffness_factor * mu / h};
  }

  /**
   * The textbook evaluation of the internal force K u, as a matrix-free
   * deal.II program would write it with FEValues and FEInterfaceValues.
   */
  class TextbookOperator
  {
  public:
    TextbookOperator(const dealii::DoFHandler<3> &dof_handler)
        : dofs(dof_handler)
        , mapping(1)
        , cell_quadrature(2)
        , face_quadrature(2)
        , fe_values(mapping,
                    dof_handler.get_fe(),
                    cell_quadrature,
                    dealii::update_gradients | dealii::update_JxW_values)
        , fe_interface(mapping,
                       dof_handler.get_fe(),
                       face_quadrature,
                       dealii::update_values | dealii::update_JxW_values |
                         dealii::update_normal_vectors)
    {
    }

    /** result = K u with the linear interface law. */
    void
    vmult(dealii::Vector<double> &result, const dealii::Vector<double> &u)
    {
      vmult(result,
            u,
            [](const unsigned int,
               const unsigned int,
               const dealii::Tensor<1, 3> &normal,
               const dealii::Tensor<1, 3> &opening,
               const double                k_t,
               const double                k_s) {
              return interface_stiffness(normal, k_t, k_s) * opening;
            });
    }

    /**
     * result = internal force at u, with the interface traction given by
     * @p traction_at(face, q, normal, opening, k_t, k_s), where face counts
     * the interfaces in loop order and opening = u_neighbor - u_cell.
     */
    template <typename TractionFunction>
    void
    vmult(dealii::Vector<double>       &result,
          const dealii::Vector<double> &u,
          TractionFunction            &&traction_at)
    {
      result              = 0;
      const double lambda = youngs_modulus * poissons_ratio /
                            ((1 + poissons_ratio) * (1 - 2 * poissons_ratio));
      const double mu = youngs_modulus / (2 * (1 + poissons_ratio));
      const auto  &fe = dofs.get_fe();
      std::vector<dealii::types::global_dof_index> local_dofs(
        fe.n_dofs_per_cell());
      dealii::Vector<double> local_u(fe.n_dofs_per_cell()),
        local_f(fe.n_dofs_per_cell());
      const dealii::FEValuesExtractors::Vector displacement(0);

      unsigned int face_number = 0;
      for (const auto &cell : dofs.active_cell_iterators())
        {
          fe_values.reinit(cell);
          cell->get_dof_indices(local_dofs);
          for (unsigned int i = 0; i < local_dofs.size(); ++i)
            local_u[i] = u[local_dofs[i]];
          local_f = 0;
          for (const unsigned int q : fe_values.quadrature_point_indices())
            {
              dealii::SymmetricTensor<2, 3> strain;
              for (unsigned int j = 0; j < local_dofs.size(); ++j)
                strain +=
                  local_u[j] * fe_values[displacement].symmetric_gradient(j, q);
              const dealii::SymmetricTensor<2, 3> stress =
                lambda * dealii::trace(strain) *
                  dealii::unit_symmetric_tensor<3>() +
                2 * mu * strain;
              for (unsigned int i = 0; i < local_dofs.size(); ++i)
                local_f[i] +=
                  (stress * fe_values[displacement].symmetric_gradient(i, q)) *
                  fe_values.JxW(q);
            }
          for (unsigned int i = 0; i < local_dofs.size(); ++i)
            result[local_dofs[i]] += local_f[i];

          for (const unsigned int f : cell->face_indices())
            {
              if (cell->at_boundary(f) ||
                  cell->neighbor(f)->index() < cell->index())
                continue;
              const auto neighbor = cell->neighbor(f);
              fe_interface.reinit(cell,
                                  f,
                                  dealii::numbers::invalid_unsigned_int,
                                  neighbor,
                                  cell->neighbor_of_neighbor(f),
                                  dealii::numbers::invalid_unsigned_int);
              const auto &interface_dofs =
                fe_interface.get_interface_dof_indices();
              const auto [k_t, k_s] = face_stiffness(cell->measure(),
                                                     neighbor->measure(),
                                                     cell->face(f)->measure());
              std::vector<double> interface_force(interface_dofs.size(), 0.);
              for (const unsigned int q :
                   fe_interface.quadrature_point_indices())
                {
                  // deal.II's jump is cell minus neighbour; the opening is
                  // its negative.
                  dealii::Tensor<1, 3> opening;
                  for (unsigned int j = 0; j < interface_dofs.size(); ++j)
                    for (unsigned int c = 0; c < 3; ++c)
                      opening[c] -= fe_interface.jump_in_shape_values(j, q, c) *
                                    u[interface_dofs[j]];
                  const dealii::Tensor<1, 3> traction = traction_at(
                    face_number, q, fe_interface.normal(q), opening, k_t, k_s);
                  for (unsigned int i = 0; i < interface_dofs.size(); ++i)
                    for (unsigned int c = 0; c < 3; ++c)
                      interface_force[i] -=
                        fe_interface.jump_in_shape_values(i, q, c) *
                        traction[c] * fe_interface.JxW(q);
                }
              for (unsigned int i = 0; i < interface_dofs.size(); ++i)
                result[interface_dofs[i]] += interface_force[i];
              ++face_number;
            }
        }
    }

    /** Assembles the same operator into @p matrix. */
    void
    assemble(dealii::SparsityPattern      &pattern,
             dealii::SparseMatrix<double> &matrix)
    {
      const auto                              &fe = dofs.get_fe();
      const dealii::FEValuesExtractors::Vector displacement(0);
      const double lambda = youngs_modulus * poissons_ratio /
                            ((1 + poissons_ratio) * (1 - 2 * poissons_ratio));
      const double mu = youngs_modulus / (2 * (1 + poissons_ratio));
      std::vector<dealii::types::global_dof_index> local_dofs(
        fe.n_dofs_per_cell());

      // Only the DoFs of the face nodes couple across an interface; the full
      // flux pattern of DG would store every cell pair as 24 x 24.
      const auto face_couplings =
        [&](const auto                                   &cell,
            const unsigned int                            f,
            std::vector<dealii::types::global_dof_index> &coupled) {
          coupled.clear();
          const auto neighbor = cell->neighbor(f);
          fe_interface.reinit(cell,
                              f,
                              dealii::numbers::invalid_unsigned_int,
                              neighbor,
                              cell->neighbor_of_neighbor(f),
                              dealii::numbers::invalid_unsigned_int);
          const auto &interface_dofs = fe_interface.get_interface_dof_indices();
          std::vector<unsigned int> active;
          for (unsigned int i = 0; i < interface_dofs.size(); ++i)
            {
              double size = 0;
              for (const unsigned int q :
                   fe_interface.quadrature_point_indices())
                for (unsigned int c = 0; c < 3; ++c)
                  size += std::abs(fe_interface.jump_in_shape_values(i, q, c));
              if (size > 1e-12)
                active.push_back(i);
            }
          return active;
        };

      dealii::DynamicSparsityPattern               dsp(dofs.n_dofs());
      std::vector<dealii::types::global_dof_index> unused;
      for (const auto &cell : dofs.active_cell_iterators())
        {
          cell->get_dof_indices(local_dofs);
          for (const auto i : local_dofs)
            for (const auto j : local_dofs)
              dsp.add(i, j);
          for (const unsigned int f : cell->face_indices())
            if (!cell->at_boundary(f) &&
                cell->neighbor(f)->index() > cell->index())
              {
                const auto  active = face_couplings(cell, f, unused);
                const auto &interface_dofs =
                  fe_interface.get_interface_dof_indices();
                for (const unsigned int i : active)
                  for (const unsigned int j : active)
                    dsp.add(interface_dofs[i], interface_dofs[j]);
              }
        }
      pattern.copy_from(dsp);
      matrix.reinit(pattern);

      dealii::FullMatrix<double> cell_matrix(fe.n_dofs_per_cell(),
                                             fe.n_dofs_per_cell());
      for (const auto &cell : dofs.active_cell_iterators())
        {
          fe_values.reinit(cell);
          cell->get_dof_indices(local_dofs);
          cell_matrix = 0;
          for (const unsigned int q : fe_values.quadrature_point_indices())
            for (unsigned int i = 0; i < local_dofs.size(); ++i)
              {
                const auto eps_i =
                  fe_values[displacement].symmetric_gradient(i, q);
                for (unsigned int j = 0; j < local_dofs.size(); ++j)
                  {
                    const auto eps_j =
                      fe_values[displacement].symmetric_gradient(j, q);
                    cell_matrix(i, j) +=
                      (lambda * dealii::trace(eps_i) * dealii::trace(eps_j) +
                       2 * mu * (eps_i * eps_j)) *
                      fe_values.JxW(q);
                  }
              }
          for (unsigned int i = 0; i < local_dofs.size(); ++i)
            for (unsigned int j = 0; j < local_dofs.size(); ++j)
              matrix.add(local_dofs[i], local_dofs[j], cell_matrix(i, j));

          for (const unsigned int f : cell->face_indices())
            if (!cell->at_boundary(f) &&
                cell->neighbor(f)->index() > cell->index())
              {
                const auto  active = face_couplings(cell, f, unused);
                const auto &interface_dofs =
                  fe_interface.get_interface_dof_indices();
                const auto [k_t, k_s] =
                  face_stiffness(cell->measure(),
                                 cell->neighbor(f)->measure(),
                                 cell->face(f)->measure());
                for (const unsigned int i : active)
                  for (const unsigned int j : active)
                    {
                      double value = 0;
                      for (const unsigned int q :
                           fe_interface.quadrature_point_indices())
                        {
                          const auto D =
                            interface_stiffness(fe_interface.normal(q),
                                                k_t,
                                                k_s);
                          for (unsigned int a = 0; a < 3; ++a)
                            for (unsigned int b = 0; b < 3; ++b)
                              value +=
                                fe_interface.jump_in_shape_values(i, q, a) *
                                D[a][b] *
                                fe_interface.jump_in_shape_values(j, q, b) *
                                fe_interface.JxW(q);
                        }
                      matrix.add(interface_dofs[i], interface_dofs[j], value);
                    }
              }
        }
    }

  private:
    const dealii::DoFHandler<3> &dofs;
    dealii::MappingQ<3>          mapping;
    dealii::QGauss<3>            cell_quadrature;
    dealii::QGauss<2>            face_quadrature;
    dealii::FEValues<3>          fe_values;
    dealii::FEInterfaceValues<3> fe_interface;
  };

  /** The central-difference update on deal.II vectors (force = -K u). */
  void
  update_dealii(const dealii::Vector<double> &stiffness_times_u,
                const dealii::Vector<double> &inverse_mass,
                const double                  dt,
                dealii::Vector<double>       &velocity,
                dealii::Vector<double>       &displacement)
  {
    for (unsigned int i = 0; i < displacement.size(); ++i)
      {
        velocity[i] -= dt * inverse_mass[i] * stiffness_times_u[i];
        displacement[i] += dt * velocity[i];
      }
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  unsigned int                             cells_along_bar = 160, steps = 200;
  for (int i = 1; i + 1 < argc; i += 2)
    {
      const std::string option = argv[i];
      if (option == "--cells-along-bar")
        cells_along_bar = std::stoi(argv[i + 1]);
      else if (option == "--steps")
        steps = std::stoi(argv[i + 1]);
      else
        {
          std::cerr
            << "usage: grainfrac-benchmark [--cells-along-bar N] [--steps S]"
            << std::endl;
          return 2;
        }
    }

  // A structured bar of cubic 1 mm grains, 20 x 20 in cross-section.
  const unsigned int                              cross = 20;
  const double                                    h     = 1e-3;
  dealii::parallel::distributed::Triangulation<3> mesh(MPI_COMM_WORLD);
  {
    dealii::Triangulation<3> coarse;
    dealii::GridGenerator::subdivided_hyper_rectangle(
      coarse,
      {cells_along_bar / 4, cross / 4, cross / 4},
      dealii::Point<3>(),
      dealii::Point<3>(cells_along_bar * h, cross * h, cross * h));
    mesh.copy_triangulation(coarse);
    mesh.refine_global(2);
  }
  dealii::FESystem<3>   fe(dealii::FE_DGQ<3>(1), 3);
  dealii::DoFHandler<3> dofs(mesh);
  dofs.distribute_dofs(fe);

  dealii::ParameterHandler prm;
  GrainMaterials::declare_parameters(prm);
  InterfaceSet::StiffnessParameters::declare_parameters(prm);
  prm.enter_subsection("Grains");
  prm.set("Young's modulus", std::to_string(youngs_modulus));
  prm.set("Poisson's ratio", std::to_string(poissons_ratio));
  prm.set("Density", std::to_string(density));
  prm.leave_subsection();
  GrainMaterials materials;
  materials.parse_parameters(prm);
  InterfaceSet::StiffnessParameters stiffness;
  stiffness.parse_parameters(prm);

  DofLayout layout;
  layout.reinit(dofs,
                ElasticGrainOperator::classify_cells(dofs),
                ElasticGrainOperator::n_categories);
  ElasticGrainOperator grains;
  grains.reinit(layout, materials);
  InterfaceSet interfaces;
  interfaces.reinit(layout, grains, materials, GrainMap(), stiffness);
  InterfaceLaws::LinearElasticLaw law;
  law.initialize(interfaces);
  const CentralDifference integrator;

  const double n_cells = mesh.n_active_cells();

  // Forces of all three methods at one random displacement.
  AlignedDoubles         u = layout.make_vector(), force = layout.make_vector();
  dealii::Vector<double> u_dealii(dofs.n_dofs()), reference_ku(dofs.n_dofs()),
    sparse_ku(dofs.n_dofs()), our_force(dofs.n_dofs());
  for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
    if (!layout.is_padding(s))
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int n = 0; n < 8; ++n)
          {
            const double value =
              1e-6 * hashed_value(layout.dof_index(s, c, n) + 17);
            u[layout.offset(s, c, n)]           = value;
            u_dealii[layout.dof_index(s, c, n)] = value;
          }
  grains.apply(u, force);
  law.add_all_forces(interfaces, u, force);
  for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
    if (!layout.is_padding(s))
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int n = 0; n < 8; ++n)
          our_force[layout.dof_index(s, c, n)] = force[layout.offset(s, c, n)];

  TextbookOperator textbook(dofs);
  textbook.vmult(reference_ku, u_dealii);
  dealii::SparsityPattern      pattern;
  dealii::SparseMatrix<double> matrix;
  const auto assembly_start = std::chrono::steady_clock::now();
  textbook.assemble(pattern, matrix);
  const double assembly_time = seconds_since(assembly_start);
  matrix.vmult(sparse_ku, u_dealii);

  double scale = 0, difference_reference = 0, difference_sparse = 0;
  for (unsigned int i = 0; i < dofs.n_dofs(); ++i)
    {
      scale                = std::max(scale, std::abs(reference_ku[i]));
      difference_reference = std::max(difference_reference,
                                      std::abs(our_force[i] + reference_ku[i]));
      difference_sparse =
        std::max(difference_sparse, std::abs(our_force[i] + sparse_ku[i]));
    }
  difference_reference /= scale;
  difference_sparse /= scale;
  if (difference_reference > 1e-10 || difference_sparse > 1e-10)
    {
      std::cerr << "grainfrac-benchmark: the three force evaluations disagree "
                   "(relative "
                << difference_reference << " and " << difference_sparse << ")"
                << std::endl;
      return 1;
    }

  AlignedDoubles inverse_mass = layout.make_vector();
  for (std::size_t i = 0; i < inverse_mass.size(); ++i)
    inverse_mass[i] =
      grains.lumped_mass()[i] > 0 ? 1. / grains.lumped_mass()[i] : 0.;
  dealii::Vector<double> inverse_mass_dealii(dofs.n_dofs());
  for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
    if (!layout.is_padding(s))
      for (unsigned int comp = 0; comp < 3; ++comp)
        for (unsigned int n = 0; n < 8; ++n)
          inverse_mass_dealii[layout.dof_index(s, comp, n)] =
            inverse_mass[layout.offset(s, comp, n)];

  // Seconds per cell and step of @p step, run @p n times, best of three.
  const auto per_cell_step = [&](const unsigned int n, const auto &step) {
    return best_of_three([&]() {
             for (unsigned int i = 0; i < n; ++i)
               step();
           }) /
           (n * n_cells);
  };

  // Our step (grain forces, interface forces with @p law, update) from the
  // displacement @p start, and its parts.
  struct Timings
  {
    double full, bulk, interfaces, update;
  };
  const auto time_our_step = [&](InterfaceLaws::InterfaceLaw &law,
                                 const AlignedDoubles        &start,
                                 const double                 dt) {
    AlignedDoubles velocity = layout.make_vector(), displacement = start;
    const auto     update = [&]() {
      integrator.update(layout,
                        force,
                        inverse_mass,
                        grains.lumped_mass(),
                        dt,
                        dt,
                        velocity,
                        displacement);
    };
    const auto interface_forces = [&]() {
      law.add_all_forces(interfaces, displacement, force);
    };
    Timings timings;
    timings.full = per_cell_step(steps, [&]() {
      grains.apply(displacement, force);
      interface_forces();
      update();
    });
    timings.bulk =
      per_cell_step(steps, [&]() { grains.apply(displacement, force); });
    timings.interfaces = per_cell_step(steps, interface_forces);
    timings.update     = per_cell_step(steps, update);
    return timings;
  };

  // A step on deal.II vectors with @p forces(ku, u) = internal force.
  const auto time_dealii_step = [&](const unsigned int            n,
                                    const dealii::Vector<double> &start,
                                    const double                  dt,
                                    const auto                   &forces) {
    dealii::Vector<double> velocity(dofs.n_dofs()), displacement(start),
      ku(dofs.n_dofs());
    return per_cell_step(n, [&]() {
      forces(ku, displacement);
      update_dealii(ku, inverse_mass_dealii, dt, velocity, displacement);
    });
  };

  // Memory bandwidth in the same run: a triad over arrays as large as the
  // state, the limit that a step streaming its data can reach.
  AlignedDoubles a = layout.make_vector(), b = layout.make_vector(),
                 c = layout.make_vector();
  std::fill(b.begin(), b.end(), 1.);
  std::fill(c.begin(), c.end(), 2.);
  const double triad = best_of_three([&]() {
                         for (unsigned int repeat = 0; repeat < 20; ++repeat)
                           for (std::size_t i = 0; i < a.size(); ++i)
                             a[i] = b[i] + 0.5 * c[i];
                       }) /
                       20;
  const double bandwidth = 3 * a.size() * sizeof(double) / triad;

  const auto ns    = [](const double seconds) { return 1e9 * seconds; };
  const auto print = [&](const std::string &name,
                         const Timings     &ours,
                         const double       reference,
                         const double       sparse,
                         const double       difference_reference,
                         const double       difference_sparse,
                         const std::string &extra) {
    // The sparse product exists only for the linear law: null otherwise.
    const bool has_sparse = sparse > 0;
    const auto or_null    = [&](const double value) {
      std::ostringstream text;
      text << value;
      return has_sparse ? text.str() : std::string("null");
    };
    std::cout << "{\"case\": \"" << name
              << "\", \"cells\": " << mesh.n_active_cells()
              << ", \"interfaces\": " << interfaces.n_faces()
              << ", \"interface_batches\": " << interfaces.n_batches()
              << ", \"steps\": " << steps
              << ", \"ranks\": 1, \"simd_width\": " << simd_width
              << ", \"ns_per_cell_step\": " << ns(ours.full)
              << ", \"reference_ns_per_cell_step\": " << ns(reference)
              << ", \"sparse_ns_per_cell_step\": " << or_null(ns(sparse))
              << ", \"speedup_over_reference\": " << reference / ours.full
              << ", \"speedup_over_sparse\": " << or_null(sparse / ours.full)
              << ", \"bulk_ns_per_cell_step\": " << ns(ours.bulk)
              << ", \"interface_ns_per_cell_step\": " << ns(ours.interfaces)
              << ", \"update_ns_per_cell_step\": " << ns(ours.update)
              << ", \"triad_bandwidth_GBps\": " << bandwidth * 1e-9
              << ", \"sparse_nonzeros_per_row\": "
              << or_null(double(matrix.n_nonzero_elements()) / dofs.n_dofs())
              << ", \"sparse_assembly_s\": " << or_null(assembly_time)
              << ", \"force_difference_reference\": " << difference_reference
              << ", \"force_difference_sparse\": " << or_null(difference_sparse)
              << extra << "}" << std::endl;
  };

  // The elastic case. The time step does not change the cost here.
  {
    const double dt   = 1e-9;
    const auto   ours = time_our_step(law, u, dt);
    const double reference =
      time_dealii_step(std::max(1u, steps / 50),
                       u_dealii,
                       dt,
                       [&](auto &ku, const auto &x) { textbook.vmult(ku, x); });
    const double sparse =
      time_dealii_step(std::max(1u, steps / 5),
                       u_dealii,
                       dt,
                       [&](auto &ku, const auto &x) { matrix.vmult(ku, x); });
    print("elastic",
          ours,
          reference,
          sparse,
          difference_reference,
          difference_sparse,
          "");
  }

  // The fracture case: the mixed-mode cohesive law (default parameters) on
  // every interface, advanced with a stable time step from a random
  // displacement that makes a process zone: in the middle tenth of the bar
  // the jumps reach four times the tensile onset separation (those faces
  // damage and break), elsewhere half of it (elastic, all modes mixed). The
  // textbook reference evaluates the same law point by point (the law's own
  // scalar evaluate_point(), state kept per point) inside the FEValues /
  // FEInterfaceValues loop. A second timing starts with the whole bar at
  // twice the onset, so that every face damages: the cost when no batch can
  // take the elastic path.
  {
    dealii::ParameterHandler law_prm;
    InterfaceLaws::MixedModeCohesiveLaw::declare_parameters(law_prm);
    InterfaceLaws::MixedModeCohesiveLaw cohesive;
    cohesive.parse_parameters(law_prm);
    cohesive.initialize(interfaces);
    const double onset = law_prm.get_double("Tensile strength") /
                         (stiffness_factor * youngs_modulus / h);
    const double bar_length = cells_along_bar * h;

    const auto random_field = [&](const auto &amplitude_at) {
      AlignedDoubles field = layout.make_vector();
      for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
        if (!layout.is_padding(s))
          for (unsigned int c = 0; c < 3; ++c)
            for (unsigned int n = 0; n < 8; ++n)
              field[layout.offset(s, c, n)] =
                amplitude_at(layout.cell(s)->center()[0]) *
                hashed_value(layout.dof_index(s, c, n) + 91);
      return field;
    };
    const AlignedDoubles u_fracture = random_field([&](const double x) {
      return std::abs(x / bar_length - 0.5) < 0.05 ? 4 * onset : 0.5 * onset;
    });
    const AlignedDoubles u_everywhere =
      random_field([&](const double) { return 2 * onset; });
    dealii::Vector<double> u_fracture_dealii(dofs.n_dofs()),
      reference_force(dofs.n_dofs());
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int n = 0; n < 8; ++n)
            u_fracture_dealii[layout.dof_index(s, c, n)] =
              u_fracture[layout.offset(s, c, n)];

    constexpr unsigned int n_state =
      InterfaceLaws::MixedModeCohesiveLaw::n_state_variables;
    std::vector<double> textbook_state(std::size_t(interfaces.n_faces()) *
                                         InterfaceSet::points_per_face *
                                         n_state,
                                       0.);
    const auto          textbook_cohesive = [&](auto &ku, const auto &x) {
      textbook.vmult(
        ku,
        x,
        [&](const unsigned int          face,
            const unsigned int          q,
            const dealii::Tensor<1, 3> &normal,
            const dealii::Tensor<1, 3> &opening,
            const double                k_t,
            const double                k_s) {
          InterfaceLaws::MixedModeCohesiveLaw::PointInput input;
          for (unsigned int c = 0; c < 3; ++c)
            {
              input.jump[c]   = opening[c];
              input.normal[c] = normal[c];
            }
          input.k_t             = k_t;
          input.k_s             = k_s;
          input.k_penalty       = k_t;
          input.strength_factor = 1;
          input.type            = 0;
          double traction[3];
          cohesive.evaluate_point(
            input,
            textbook_state.data() +
              (std::size_t(face) * InterfaceSet::points_per_face + q) * n_state,
            1,
            traction);
          return dealii::Tensor<1, 3>({traction[0], traction[1], traction[2]});
        });
    };

    // Both from a fresh state: the first step's forces agree.
    grains.apply(u_fracture, force);
    cohesive.add_all_forces(interfaces, u_fracture, force);
    const auto fresh_statistics = cohesive.damage_statistics(interfaces);
    textbook_cohesive(reference_force, u_fracture_dealii);
    double fracture_scale = 0, fracture_difference = 0;
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int n = 0; n < 8; ++n)
            {
              const auto i = layout.dof_index(s, c, n);
              fracture_scale =
                std::max(fracture_scale, std::abs(reference_force[i]));
              fracture_difference =
                std::max(fracture_difference,
                         std::abs(force[layout.offset(s, c, n)] +
                                  reference_force[i]));
            }
    fracture_difference /= fracture_scale;
    if (fracture_difference > 1e-10)
      {
        std::cerr << "grainfrac-benchmark: the fracture-law forces disagree "
                     "with the textbook reference (relative "
                  << fracture_difference << ")" << std::endl;
        return 1;
      }

    cohesive.initialize(interfaces);
    std::fill(textbook_state.begin(), textbook_state.end(), 0.);
    const double dt         = 0.5 * interfaces.local_time_step_limit();
    const auto   ours       = time_our_step(cohesive, u_fracture, dt);
    const auto   statistics = cohesive.damage_statistics(interfaces);
    const double reference  = time_dealii_step(std::max(1u, steps / 50),
                                              u_fracture_dealii,
                                              dt,
                                              textbook_cohesive);
    const auto   share =
      [&](const InterfaceLaws::InterfaceLaw::DamageStatistics &counts) {
        return (counts.partly_damaged + counts.tensile_cracks +
                counts.shear_cracks) /
               interfaces.n_faces();
      };
    cohesive.initialize(interfaces);
    const auto   all_inelastic = time_our_step(cohesive, u_everywhere, dt);
    const double share_all     = share(cohesive.damage_statistics(interfaces));
    std::ostringstream extra;
    extra << ", \"damaged_share_first_step\": " << share(fresh_statistics)
          << ", \"damaged_share_end\": " << share(statistics)
          << ", \"broken_share_end\": "
          << (statistics.tensile_cracks + statistics.shear_cracks) /
               interfaces.n_faces()
          << ", \"all_damaged_ns_per_cell_step\": " << ns(all_inelastic.full)
          << ", \"all_damaged_interface_ns_per_cell_step\": "
          << ns(all_inelastic.interfaces)
          << ", \"all_damaged_share_end\": " << share_all;
    print("fracture", ours, reference, 0, fracture_difference, -1, extra.str());
  }
  return 0;
}
