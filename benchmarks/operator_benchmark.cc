// grainfrac-benchmark: the cost of one explicit step of elastic grains bonded
// on every interior face, against references measured in the same run on the
// same mesh. Two cases: "elastic" (the linear interface law) and "fracture"
// (the mixed-mode cohesive law, interfaces damaging and breaking during the
// run). References:
//
//  - "matrix_free": the strongest deal.II-native way, the same DG operator
//    written with MatrixFree, FEEvaluation on the cells and FEFaceEvaluation
//    on the faces, the interface springs as the face term (step-59, ExaDG);
//    elastic case, runs under MPI too;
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
// Under mpirun GrainFrac's step runs on every rank as in a simulation (ghost
// exchange overlapped with the grain forces and the inner faces), timed as
// wall time per step over all cells; the references are serial and are
// skipped there, and with --no-references.
//
// The elastic case also measures grains of many cells (a Voronoi structure
// of the same bar) and a curved mesh (the cylinder of ucs_cylinder.prm,
// refined), per cell against the structured bar.
//
// Usage: grainfrac-benchmark [--cells-along-bar N] [--steps S]
//                            [--no-references] [--cylinder-mesh FILE]
//                            [--cylinder-refinements R]
//                            [--case all|elastic-step|fracture]
//
// --case elastic-step prints the elastic line with GrainFrac's own step only
// (no peers, prototypes or other meshes); --case fracture adds the fracture
// line to it: a quick way to compare two builds, case by case.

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
#include <deal.II/grid/grid_in.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/key_hash.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/grains/grain_assembly.h>
#include <grainfrac/grains/grain_map.h>
#include <grainfrac/grains/grain_node_ties.h>
#include <grainfrac/interfaces/interface_set.h>
#include <grainfrac/interfaces/linear_elastic_law.h>
#include <grainfrac/interfaces/mixed_mode_cohesive_law.h>
#include <grainfrac/time_integration/blended_mass.h>
#include <grainfrac/time_integration/central_difference.h>
#include <grainfrac/time_integration/explicit_operator.h>
#include <grainfrac/time_integration/mass_matrix.h>
#include <grainfrac/time_integration/stable_time_step.h>

#include "benchmark_common.h"
#include "flop_counter.h"
#include "fused_elastic_step.h"
#include "matrix_free_operator.h"
#include "textbook_operator.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

using namespace GrainFrac;
using namespace GrainFrac::Benchmark;


namespace
{
  /** A force evaluation disagrees with a reference (the message is out). */
  struct Disagreement
  {
  };

  double
  ns(const double seconds)
  {
    return 1e9 * seconds;
  }

  /** The command line of grainfrac-benchmark. */
  struct Options
  {
    unsigned int cells_along_bar = 160;
    unsigned int steps           = 200;
    bool         references      = true;
    // The curved case: a Gmsh mesh of hexahedra, refined R times.
    std::string  cylinder_mesh        = GRAINFRAC_BENCHMARK_CYLINDER_MESH;
    unsigned int cylinder_refinements = 1;
    // Which cases: "all", or the elastic step alone ("elastic-step"), or
    // that and the fracture case ("fracture").
    std::string cases = "all";
  };

  /**
   * A displacement of about 1 um, random per degree of freedom but fixed by
   * the cells' keys (the same on any partition).
   */
  AlignedDoubles
  random_displacement(const DofLayout &layout)
  {
    AlignedDoubles displacement = layout.make_vector();
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int n = 0; n < 8; ++n)
            displacement[layout.offset(s, c, n)] =
              1e-6 * hashed_value(24 * layout.cell_key(s) + 8 * c + n);
    return displacement;
  }

  /**
   * The locality of a mesh's order, as the face loop sees it: over the
   * faces this rank counts, the mean and the median distance (in cells)
   * between the layout slots of the two cells of a face, and the share of
   * faces whose cells lie within 64 cells of each other (the nodal rows of
   * 64 cells, 12 KB, stay in the L1 cache while the loop passes); and the
   * share of face sides that the loop loads as whole vectors
   * (InterfaceSet::side_is_packed()).
   */
  std::string
  neighbour_distances(const InterfaceSet &faces, const std::string &prefix)
  {
    std::vector<double> distances;
    for (unsigned int b = 0; b < faces.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        if (faces.count_weight(b)[l] > 0)
          {
            const auto slot = [](const std::uint32_t offset) {
              return double(offset / DofLayout::dofs_per_batch * simd_width +
                            offset % simd_width);
            };
            distances.push_back(std::abs(slot(faces.plus_offsets(b)[l]) -
                                         slot(faces.minus_offsets(b)[l])));
          }
    if (distances.empty())
      return "";
    std::sort(distances.begin(), distances.end());
    double sum = 0, near = 0;
    for (const double d : distances)
      {
        sum += d;
        near += d <= 64 ? 1 : 0;
      }
    // The sides the face loop reads and adds as whole vectors.
    double packed_sides = 0;
    for (unsigned int b = 0; b < faces.n_batches(); ++b)
      packed_sides +=
        double(faces.side_is_packed(b, 0)) + double(faces.side_is_packed(b, 1));
    std::ostringstream figures;
    figures << ", \"" << prefix << "packed_side_share\": "
            << packed_sides / (2. * std::max(1u, faces.n_batches())) << ", \""
            << prefix
            << "neighbour_distance_mean_cells\": " << sum / distances.size()
            << ", \"" << prefix << "neighbour_distance_median_cells\": "
            << distances[distances.size() / 2] << ", \"" << prefix
            << "neighbours_within_64_cells\": " << near / distances.size();
    return figures.str();
  }

  /**
   * The benchmark on one structured bar of cubic 1 mm grains, 20 x 20 in
   * cross-section: GrainFrac's step and the references on the same mesh,
   * case by case, each case one JSON line.
   */
  class OperatorBenchmark
  {
  public:
    explicit OperatorBenchmark(const Options &options);

    /**
     * Checks that the three force evaluations agree at a random
     * displacement (throws Disagreement if not).
     */
    void
    compare_forces();

    /**
     * The linear interface law; with @p everything, also the deal.II peers,
     * the prototypes and the other meshes.
     */
    void
    run_elastic_case(bool everything);

    /**
     * The mixed-mode cohesive law (default parameters) on every interface,
     * advanced with a stable time step from a random displacement that
     * makes a process zone: in the middle tenth of the bar the jumps reach
     * four times the tensile onset separation (those faces damage and
     * break), elsewhere half of it (elastic, all modes mixed). The textbook
     * reference evaluates the same law point by point (the law's own scalar
     * evaluate_point(), state kept per point) inside the FEValues /
     * FEInterfaceValues loop. A second timing starts with the whole bar at
     * twice the onset, so that every face damages: the cost when no batch
     * can take the elastic path.
     */
    void
    run_fracture_case();

  private:
    /** Our step and its parts, seconds per cell-step. */
    struct Timings
    {
      double full, bulk, interfaces, update;
      // The same step with the forces in three passes over the whole arrays
      // (ExplicitOperator::ForceOrder::three_passes): the earlier step.
      double three_passes = 0;
      // The same step with each chunk of cells updated inside the sweep
      // (ExplicitOperator::UpdatePlacement::in_sweep).
      double update_in_sweep = 0;
      double bytes           = 0; // moved per cell-step (bytes_per_cell_step)
      double flops           = 0; // done per cell-step (flops_per_cell_step)
      double resident = 0; // memory of the process during the step (bytes)
    };

    /** The bar, refined twice from cells of four grains a side. */
    void
    build_bar(GrainAssembly &bar) const;

    /** Seconds per cell and step of @p step, run @p n times, best of three. */
    template <typename Step>
    double
    per_cell_step(const unsigned int n, const Step &step) const
    {
      return best_of_three([&]() {
               for (unsigned int i = 0; i < n; ++i)
                 step();
             }) /
             (n * n_cells);
    }

    /**
     * Our step (grain forces, interface forces with @p law, update) from the
     * displacement @p start, and its parts.
     */
    Timings
    time_our_step(InterfaceLaws::InterfaceLaw &law,
                  const AlignedDoubles        &start,
                  double                       dt);

    /**
     * A step on deal.II vectors with @p forces(ku, u) = internal force; 0
     * when the references are skipped.
     */
    template <typename Forces>
    double
    time_dealii_step(const unsigned int            n,
                     const dealii::Vector<double> &start,
                     const double                  dt,
                     const Forces                 &forces) const
    {
      if (!references)
        return 0.;
      const auto            &dofs = assembly.dof_handler();
      dealii::Vector<double> velocity(dofs.n_dofs()), displacement(start),
        ku(dofs.n_dofs());
      return per_cell_step(n, [&]() {
        forces(ku, displacement);
        update_dealii(ku, inverse_mass_dealii, dt, velocity, displacement);
      });
    }

    /**
     * Memory bandwidth in the same run: a triad over arrays as large as the
     * state, the limit that a step streaming its data can reach; on R ranks
     * all stream at once and the node's total counts. Measured after the
     * first case, so that its arrays are not in that case's memory figure.
     */
    void
    measure_triad();

    /**
     * The arithmetic peak in the same run: fused multiply-adds on
     * independent chains of VectorizedDouble, enough of them to hide the
     * latency of the FMA units, as flop/s (two per lane and FMA); on R ranks
     * the sum of theirs, each on its own core.
     */
    void
    measure_fma_peak();

    /**
     * The flops a step does per cell, counted on the kernels' own code
     * (flop_counter.h): the grain force, the interfaces of the linear law
     * (a lower bound for the cohesive one) and the undamped update, with
     * @p faces_per_cell interfaces a cell.
     */
    static double
    flops_per_cell_step(double faces_per_cell);

    /**
     * The bytes a step moves per cell, counted from the arrays its passes
     * stream (doc/benchmark.md): the grain pass reads u and writes f, the
     * update reads f and the inverse mass and reads and writes v and d; the
     * face loop reads per face its node offsets, normals, weights,
     * stiffnesses and count flag, and @p law_bytes of law data (state read
     * and written, strength factors). Gathers of u and scatters into f hit
     * cache (the neighbours' rows were just streamed) and are not counted.
     */
    static double
    bytes_per_cell_step(const GrainAssembly &bar,
                        const InterfaceSet  &bar_interfaces,
                        double               law_bytes);

    /** One case's JSON line (rank 0). */
    void
    print(const std::string &name,
          const Timings     &ours,
          double             reference,
          double             sparse,
          double             difference_reference,
          double             difference_sparse,
          const std::string &extra) const;

    /**
     * The deal.II-native peer on the same mesh, in deal.II's numbering:
     * forces compared at the random displacement (ours with the ghost
     * exchange, as in a step), then the same step timed.
     */
    std::string
    matrix_free_figures(const Timings &ours, double dt);

    /**
     * The cell-centric fused step (fused_elastic_step.h), a prototype of the
     * kernel doc/benchmark.md plans: checked against one step of GrainFrac's
     * (velocity and displacement after it), then timed with the same ghost
     * exchange before each sweep.
     */
    std::string
    fused_figures(const Timings &ours, double dt);

    /**
     * Extrinsic insertion (issue 30) on the same bar: the intact body (every
     * face tied, no interface in the step: grain forces, the ties' sums,
     * the update) against @p one_cell_step, the intrinsic elastic step of
     * the same run; the same body with 10 % of its faces inserted (the
     * cohesive law's extrinsic branch on them, their nodes untied); and the
     * stable step of the intact body against the intrinsic one.
     */
    std::string
    extrinsic_figures(double one_cell_step, double dt) const;

    /**
     * Grains of many cells: the same bar as a Voronoi structure of about 27
     * cells a grain. Its step is today's (grain forces, interfaces, update)
     * plus the tie of each grain's coincident nodes (GrainNodeTies, with the
     * force exchange when a grain is split between ranks), and it has fewer
     * interfaces. Its figures against @p one_cell_step, the step of
     * one-cell grains on the same mesh.
     */
    std::string
    voronoi_figures(double one_cell_step, double dt) const;

    /**
     * A curved mesh: the cylinder of ucs_cylinder.prm (an O-grid of
     * hexahedra, most of them not parallelepipeds, so that the grain force
     * takes the general kernel with its Jacobian at every point), refined,
     * one-cell grains and the linear law. Its step per cell against
     * @p structured_step, the structured bar's; its floors.
     */
    std::string
    curved_figures(double structured_step, double dt) const;

    /**
     * The update with the blended mass (Time stepping/Consistent mass
     * fraction = 0.5) in place of the lumped one: a dense 8 x 8 product per
     * cell whose block is read once for the three components.
     */
    std::string
    blended_figures(const Timings &ours, double dt);

    /** @p u after the ghost exchange, as a step sees it. */
    AlignedDoubles
    exchanged(const AlignedDoubles &u) const;

    const unsigned int cells_along_bar, steps;
    const std::string  cylinder_mesh;
    const unsigned int cylinder_refinements;
    const unsigned int ranks;
    const bool         is_root;
    const bool         references; // serial only (dealii::Vector of all DoFs)
    static constexpr unsigned int cross = 20;   // cells across the bar
    static constexpr double       h     = 1e-3; // cell size (m)

    GrainAssembly                     assembly;
    double                            resident_with_mesh = 0;
    GrainMaterials                    materials;
    InterfaceSet::StiffnessParameters stiffness;
    InterfaceSet                      interfaces;
    InterfaceLaws::LinearElasticLaw   law;
    const CentralDifference           integrator;
    MassMatrix                        lumped_mass;
    double                            n_cells = 0;
    /** Interfaces over all ranks, each counted once. */
    double n_counted_faces = 0;
    /** Largest ghost exchange of a rank per step (bytes). */
    double bytes_sent = 0;
    double bandwidth  = 0; // bytes/s, measure_triad()
    double fma_peak   = 0; // flop/s, measure_fma_peak()

    // The random displacement of the elastic case and the forces, ours and
    // the references' (these span every DoF; empty without references).
    unsigned int                      reference_dofs = 0;
    AlignedDoubles                    u, force;
    dealii::Vector<double>            u_dealii, inverse_mass_dealii;
    std::unique_ptr<TextbookOperator> textbook;
    dealii::SparsityPattern           pattern;
    dealii::SparseMatrix<double>      matrix;
    double                            assembly_time        = 0;
    double                            difference_reference = 0;
    double                            difference_sparse    = 0;
    double                            elastic_resident     = 0;
  };

  OperatorBenchmark::OperatorBenchmark(const Options &options)
      : cells_along_bar(options.cells_along_bar)
      , steps(options.steps)
      , cylinder_mesh(options.cylinder_mesh)
      , cylinder_refinements(options.cylinder_refinements)
      , ranks(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD))
      , is_root(dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      , references(options.references && ranks == 1)
      , assembly(MPI_COMM_WORLD)
  {
    build_bar(assembly);
    assembly.distribute_dofs();
    // What deal.II's mesh and DoF handler hold, before GrainFrac's data.
    resident_with_mesh = resident_bytes();

    dealii::ParameterHandler prm;
    GrainMaterials::declare_parameters(prm);
    InterfaceSet::StiffnessParameters::declare_parameters(prm);
    prm.enter_subsection("Grains");
    prm.set("Young's modulus", std::to_string(youngs_modulus));
    prm.set("Poisson's ratio", std::to_string(poissons_ratio));
    prm.set("Density", std::to_string(density));
    prm.leave_subsection();
    materials.parse_parameters(prm);
    stiffness.parse_parameters(prm);

    assembly.distribute(materials);
    const auto &layout = assembly.layout();
    interfaces.reinit(
      layout, assembly.grains(), materials, assembly.grain_map(), stiffness);
    law.initialize(interfaces);
    lumped_mass.reinit(assembly, nullptr, 0.);
    n_cells         = assembly.mesh().n_global_active_cells();
    n_counted_faces = [&]() {
      double counted = 0;
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          counted += interfaces.count_weight(b)[l];
      return dealii::Utilities::MPI::sum(counted, MPI_COMM_WORLD);
    }();
    // One ghost exchange per step: the displacement of the cells on the
    // partition boundary.
    bytes_sent = dealii::Utilities::MPI::max(double(layout.n_values_sent() *
                                                    sizeof(double)),
                                             MPI_COMM_WORLD);

    reference_dofs = references ? assembly.dof_handler().n_dofs() : 0;
    u              = layout.make_vector();
    force          = layout.make_vector();
    u_dealii.reinit(reference_dofs);
    inverse_mass_dealii.reinit(reference_dofs);
    textbook = std::make_unique<TextbookOperator>(assembly.dof_handler());
    const AlignedDoubles &inverse_mass = lumped_mass.inverse_lumped();
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int n = 0; n < 8; ++n)
            {
              const double value =
                1e-6 * hashed_value(layout.dof_index(s, c, n) + 17);
              u[layout.offset(s, c, n)] = value;
              if (references)
                {
                  u_dealii[layout.dof_index(s, c, n)] = value;
                  inverse_mass_dealii[layout.dof_index(s, c, n)] =
                    inverse_mass[layout.offset(s, c, n)];
                }
            }
  }

  void
  OperatorBenchmark::build_bar(GrainAssembly &bar) const
  {
    dealii::Triangulation<3> coarse;
    dealii::GridGenerator::subdivided_hyper_rectangle(
      coarse,
      {cells_along_bar / 4, cross / 4, cross / 4},
      dealii::Point<3>(),
      dealii::Point<3>(cells_along_bar * h, cross * h, cross * h));
    bar.mesh().copy_triangulation(coarse);
    bar.mesh().refine_global(2);
  }

  AlignedDoubles
  OperatorBenchmark::exchanged(const AlignedDoubles &values) const
  {
    AlignedDoubles result = values;
    assembly.layout().exchange_ghosts_start(result);
    assembly.layout().exchange_ghosts_finish(result);
    return result;
  }

  void
  OperatorBenchmark::compare_forces()
  {
    const auto            &layout = assembly.layout();
    const auto            &grains = assembly.grains();
    dealii::Vector<double> reference_ku(reference_dofs),
      sparse_ku(reference_dofs), our_force(reference_dofs);
    double scale = 0;
    if (references)
      {
        grains.apply(u, force);
        law.add_all_forces(interfaces, u, force);
        for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
          if (!layout.is_padding(s))
            for (unsigned int c = 0; c < 3; ++c)
              for (unsigned int n = 0; n < 8; ++n)
                our_force[layout.dof_index(s, c, n)] =
                  force[layout.offset(s, c, n)];
        textbook->vmult(reference_ku, u_dealii);
        const auto assembly_start = std::chrono::steady_clock::now();
        textbook->assemble(pattern, matrix);
        assembly_time = seconds_since(assembly_start);
        matrix.vmult(sparse_ku, u_dealii);
      }
    for (unsigned int i = 0; i < reference_dofs; ++i)
      {
        scale = std::max(scale, std::abs(reference_ku[i]));
        difference_reference =
          std::max(difference_reference,
                   std::abs(our_force[i] + reference_ku[i]));
        difference_sparse =
          std::max(difference_sparse, std::abs(our_force[i] + sparse_ku[i]));
      }
    if (references)
      {
        difference_reference /= scale;
        difference_sparse /= scale;
      }
    if (difference_reference > 1e-10 || difference_sparse > 1e-10)
      {
        std::cerr
          << "grainfrac-benchmark: the three force evaluations disagree "
             "(relative "
          << difference_reference << " and " << difference_sparse << ")"
          << std::endl;
        throw Disagreement();
      }
  }

  OperatorBenchmark::Timings
  OperatorBenchmark::time_our_step(InterfaceLaws::InterfaceLaw &law,
                                   const AlignedDoubles        &start,
                                   const double                 dt)
  {
    const auto      &layout   = assembly.layout();
    const auto      &grains   = assembly.grains();
    AlignedDoubles   velocity = layout.make_vector(), displacement = start;
    ExplicitOperator step(
      assembly, interfaces, law, nullptr, &lumped_mass, integrator);
    // Step 1 and later: the velocity step is dt.
    const auto update = [&]() {
      step.advance(1, dt, force, velocity, displacement);
    };
    const auto interface_forces = [&]() {
      law.add_all_forces(interfaces, displacement, force);
    };
    // The run's state (displacement, velocity, the law's history of every
    // face) as a checkpoint holds it: the three passes are timed from the
    // state the sweep started from (the fracture case damages as it runs),
    // and the parts after them go on from where the sweep ended.
    struct RunState
    {
      AlignedDoubles      displacement, velocity;
      std::vector<double> history;
    };
    const unsigned int face_width = law.n_saved_values_per_face();
    // f(batch, lane, the face's slot in a RunState's history).
    const auto for_each_face = [&](std::vector<double> &history,
                                   const auto          &f) {
      history.resize(std::size_t(interfaces.n_batches()) * simd_width *
                     face_width);
      for (unsigned int b = 0; face_width > 0 && b < interfaces.n_batches();
           ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          f(b,
            l,
            history.data() + (std::size_t(b) * simd_width + l) * face_width);
    };
    const auto save = [&]() {
      RunState state{displacement, velocity, {}};
      for_each_face(state.history,
                    [&](const unsigned int b, const unsigned int l, double *v) {
                      law.save_face_state(b, l, v);
                    });
      return state;
    };
    const auto restore = [&](RunState state) {
      displacement = state.displacement;
      velocity     = state.velocity;
      for_each_face(state.history,
                    [&](const unsigned int b, const unsigned int l, double *v) {
                      law.load_face_state(b, l, v);
                    });
    };
    const RunState at_start = save();
    Timings        timings;
    // The time loop's step: the update, then the forces in one sweep.
    timings.full               = per_cell_step(steps, [&]() {
      step.advance_and_compute_forces(1, 0, dt, displacement, velocity, force);
    });
    const RunState after_sweep = save();
    restore(at_start);
    ExplicitOperator passes(
      assembly, interfaces, law, nullptr, &lumped_mass, integrator);
    passes.set_force_order(ExplicitOperator::ForceOrder::three_passes);
    // The first versions' step: the update pass, then the three passes.
    timings.three_passes = per_cell_step(steps, [&]() {
      passes.advance_and_compute_forces(
        1, 0, dt, displacement, velocity, force);
    });
    restore(at_start);
    ExplicitOperator chunked(
      assembly, interfaces, law, nullptr, &lumped_mass, integrator);
    chunked.set_update_placement(ExplicitOperator::UpdatePlacement::in_sweep);
    timings.update_in_sweep = per_cell_step(steps, [&]() {
      chunked.advance_and_compute_forces(
        1, 0, dt, displacement, velocity, force);
    });
    restore(after_sweep);
    timings.resident =
      dealii::Utilities::MPI::max(resident_bytes(), MPI_COMM_WORLD);
    timings.bulk =
      per_cell_step(steps, [&]() { grains.apply(displacement, force); });
    timings.interfaces = per_cell_step(steps, interface_forces);
    timings.update     = per_cell_step(steps, update);
    return timings;
  }

  void
  OperatorBenchmark::measure_triad()
  {
    const auto    &layout = assembly.layout();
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
    bandwidth = 3. *
                dealii::Utilities::MPI::sum(double(a.size()), MPI_COMM_WORLD) *
                sizeof(double) / triad;
  }

  void
  OperatorBenchmark::measure_fma_peak()
  {
    using V = VectorizedDouble;
    // Twelve chains and their two operands fit the 16 vector registers of
    // AVX2; two FMA units of latency 4 need eight chains in flight.
    constexpr unsigned int chains = 12, iterations = 1u << 22;
    V                      accumulators[chains];
    for (unsigned int k = 0; k < chains; ++k)
      accumulators[k] = broadcast(1. + 1e-3 * k);
    const V      scale = broadcast(1. - 1e-9), shift = broadcast(1e-12);
    const double seconds = best_of_three([&]() {
      for (unsigned int i = 0; i < iterations; ++i)
        for (unsigned int k = 0; k < chains; ++k)
          accumulators[k] = accumulators[k] * scale + shift;
    });
    // The result is used, so that the loop is not removed.
    double sum = 0;
    for (unsigned int k = 0; k < chains; ++k)
      for (unsigned int l = 0; l < simd_width; ++l)
        sum += accumulators[k][l];
    Assert(std::isfinite(sum), dealii::ExcInternalError());
    volatile double keep = sum;
    (void)keep;
    fma_peak = dealii::Utilities::MPI::sum(2. * simd_width * chains *
                                             double(iterations) / seconds,
                                           MPI_COMM_WORLD);
  }

  double
  OperatorBenchmark::flops_per_cell_step(const double faces_per_cell)
  {
    return double(Benchmarks::grain_flops_per_cell()) +
           faces_per_cell *
             double(Benchmarks::linear_interface_flops_per_face()) +
           double(Benchmarks::update_flops_per_cell);
  }

  double
  OperatorBenchmark::bytes_per_cell_step(const GrainAssembly &bar,
                                         const InterfaceSet  &bar_interfaces,
                                         const double         law_bytes)
  {
    const auto  &layout = bar.layout();
    const auto  &grains = bar.grains();
    const double global_owned =
      dealii::Utilities::MPI::sum(double(layout.n_owned_slots()),
                                  MPI_COMM_WORLD);
    const double nodal_array = double(layout.n_owned_batches()) *
                               DofLayout::dofs_per_batch * sizeof(double);
    const double face_data =
      double(bar_interfaces.n_batches()) * simd_width *
      (2 * 4 * sizeof(std::uint32_t) + (4 * 3 + 4 + 3 + 1) * sizeof(double));
    const double local = 8 * nodal_array + double(grains.cell_data_bytes()) +
                         face_data + law_bytes;
    return dealii::Utilities::MPI::sum(local, MPI_COMM_WORLD) / global_owned;
  }

  void
  OperatorBenchmark::print(const std::string &name,
                           const Timings     &ours,
                           const double       reference,
                           const double       sparse,
                           const double       difference_reference,
                           const double       difference_sparse,
                           const std::string &extra) const
  {
    const auto &dofs = assembly.dof_handler();
    // Memory per grain: of the rank with the most, over its own grains.
    const double owned_per_rank = assembly.layout().n_owned_slots();
    // The sparse product exists only for the linear law: null otherwise.
    const bool has_sparse    = sparse > 0;
    const auto value_or_null = [](const bool has, const double value) {
      std::ostringstream text;
      text << value;
      return has ? text.str() : std::string("null");
    };
    const auto or_null = [&](const double value) {
      return value_or_null(has_sparse, value);
    };
    // A reference not timed (--case elastic-step) is null too.
    const auto reference_or_null = [&](const double value) {
      return value_or_null(references && reference > 0, value);
    };
    // The share of the face batches that wait for the ghost exchange (the
    // sweep's last block), on the rank with the most.
    unsigned int ghost_face_batches = 0;
    for (unsigned int d = 0; d < 3; ++d)
      {
        const auto [first, end] =
          interfaces.sweep_batches(interfaces.n_sweep_blocks() - 1, d);
        ghost_face_batches += end - first;
      }
    const double ghost_block_share =
      dealii::Utilities::MPI::max(double(ghost_face_batches) /
                                    std::max(1u, interfaces.n_batches()),
                                  MPI_COMM_WORLD);
    if (!is_root)
      return;
    std::cout
      << "{\"case\": \"" << name
      << "\", \"cells\": " << assembly.mesh().n_global_active_cells()
      << ", \"interfaces\": " << n_counted_faces
      << ", \"interface_batches\": " << interfaces.n_batches()
      << ", \"steps\": " << steps << ", \"ranks\": " << ranks
      << ", \"simd_width\": " << simd_width
      << ", \"ns_per_cell_step\": " << ns(ours.full)
      << ", \"bytes_per_cell_step\": " << ours.bytes
      << ", \"floor_ns_per_cell_step\": " << ns(ours.bytes / bandwidth)
      << ", \"step_over_floor\": " << ours.full * bandwidth / ours.bytes
      << ", \"flops_per_cell_step\": " << ours.flops
      << ", \"arithmetic_floor_ns_per_cell_step\": "
      << ns(ours.flops / fma_peak) << ", \"binding_floor\": \""
      << (ours.flops / fma_peak > ours.bytes / bandwidth ? "arithmetic"
                                                         : "bandwidth")
      << "\", \"step_over_larger_floor\": "
      << ours.full / std::max(ours.flops / fma_peak, ours.bytes / bandwidth)
      << ", \"fma_peak_GFlops\": " << fma_peak * 1e-9
      << ", \"grain_flops_per_cell\": " << Benchmarks::grain_flops_per_cell()
      << ", \"interface_flops_per_face\": "
      << Benchmarks::linear_interface_flops_per_face()
      << ", \"update_flops_per_cell\": " << Benchmarks::update_flops_per_cell
      << ", \"reference_ns_per_cell_step\": "
      << reference_or_null(ns(reference))
      << ", \"sparse_ns_per_cell_step\": " << or_null(ns(sparse))
      << ", \"speedup_over_reference\": "
      << reference_or_null(reference / ours.full)
      << ", \"speedup_over_sparse\": " << or_null(sparse / ours.full)
      << ", \"bulk_ns_per_cell_step\": " << ns(ours.bulk)
      << ", \"interface_ns_per_cell_step\": " << ns(ours.interfaces)
      << ", \"update_ns_per_cell_step\": " << ns(ours.update)
      << ", \"three_pass_ns_per_cell_step\": " << ns(ours.three_passes)
      << ", \"sweep_speedup_over_three_passes\": "
      << ours.three_passes / ours.full
      << ", \"update_in_sweep_ns_per_cell_step\": " << ns(ours.update_in_sweep)
      << ", \"update_in_sweep_speedup\": " << ours.full / ours.update_in_sweep
      << ", \"ghost_block_face_batch_share\": " << ghost_block_share
      << ", \"triad_bandwidth_GBps\": " << bandwidth * 1e-9
      << ", \"sparse_nonzeros_per_row\": "
      << or_null(has_sparse
                   ? double(matrix.n_nonzero_elements()) / dofs.n_dofs()
                   : 0.)
      << ", \"sparse_assembly_s\": " << or_null(assembly_time)
      << ", \"force_difference_reference\": "
      << reference_or_null(difference_reference)
      << ", \"force_difference_sparse\": " << or_null(difference_sparse)
      << ", \"bytes_sent_per_rank_step\": " << bytes_sent
      << ", \"memory_per_grain_bytes\": "
      << value_or_null(!references, ours.resident / owned_per_rank)
      << ", \"memory_beyond_mesh_per_grain_bytes\": "
      << value_or_null(!references,
                       (ours.resident - resident_with_mesh) / owned_per_rank)
      << extra << "}" << std::endl;
  }

  std::string
  OperatorBenchmark::matrix_free_figures(const Timings &ours, const double dt)
  {
    const auto           &layout       = assembly.layout();
    const auto           &dofs         = assembly.dof_handler();
    const AlignedDoubles &inverse_mass = lumped_mass.inverse_lumped();
    const auto [k_t, k_s] = face_stiffness(h * h * h, h * h * h, h * h);
    const MatrixFreeOperator       matrix_free(dofs, k_t, k_s);
    MatrixFreeOperator::VectorType mf_u, mf_force, mf_velocity, mf_inverse_mass;
    for (auto *vector : {&mf_u, &mf_force, &mf_velocity, &mf_inverse_mass})
      matrix_free.initialize_dof_vector(*vector);
    const AlignedDoubles u_exchanged = exchanged(u);
    assembly.grains().apply(u_exchanged, force);
    law.add_all_forces(interfaces, u_exchanged, force);
    MatrixFreeOperator::VectorType our_force;
    matrix_free.initialize_dof_vector(our_force);
    layout.copy_to_dealii(u, mf_u);
    layout.copy_to_dealii(inverse_mass, mf_inverse_mass);
    layout.copy_to_dealii(force, our_force);
    matrix_free.apply(mf_force, mf_u);
    double mf_scale = 0, mf_difference = 0;
    for (unsigned int i = 0; i < mf_force.locally_owned_size(); ++i)
      {
        const double theirs = mf_force.local_element(i);
        mf_scale            = std::max(mf_scale, std::abs(theirs));
        mf_difference       = std::max(mf_difference,
                                 std::abs(theirs - our_force.local_element(i)));
      }
    mf_difference = dealii::Utilities::MPI::max(mf_difference, MPI_COMM_WORLD) /
                    dealii::Utilities::MPI::max(mf_scale, MPI_COMM_WORLD);
    if (!(mf_difference <= 1e-10))
      {
        std::cerr << "grainfrac-benchmark: the MatrixFree forces disagree "
                     "with GrainFrac's (relative "
                  << mf_difference << ")" << std::endl;
        throw Disagreement();
      }
    const unsigned int n_local = mf_u.locally_owned_size();
    const double       mf_step = per_cell_step(steps, [&]() {
      matrix_free.apply(mf_force, mf_u);
      for (unsigned int i = 0; i < n_local; ++i)
        {
          mf_velocity.local_element(i) +=
            dt * mf_inverse_mass.local_element(i) * mf_force.local_element(i);
          mf_u.local_element(i) += dt * mf_velocity.local_element(i);
        }
    });
    std::ostringstream figures;
    figures << ", \"matrix_free_ns_per_cell_step\": " << ns(mf_step)
            << ", \"speedup_over_matrix_free\": " << mf_step / ours.full
            << ", \"force_difference_matrix_free\": " << mf_difference;
    return figures.str();
  }

  std::string
  OperatorBenchmark::fused_figures(const Timings &ours, const double dt)
  {
    const auto           &layout       = assembly.layout();
    const auto           &grains       = assembly.grains();
    const AlignedDoubles &inverse_mass = lumped_mass.inverse_lumped();
    const AlignedDoubles  u_exchanged  = exchanged(u);
    std::ostringstream    figures;
    // Every rank decides whether its part of the mesh suits the prototype;
    // all of them skip it if one cannot, so the collectives below match.
    std::unique_ptr<FusedElasticStep> fused_step;
    std::string                       refusal;
    try
      {
        fused_step = std::make_unique<FusedElasticStep>(
          layout,
          grains,
          interfaces,
          materials.material(0).lame_lambda(),
          materials.material(0).shear_modulus());
      }
    catch (const std::runtime_error &error)
      {
        refusal = error.what();
      }
    if (dealii::Utilities::MPI::logical_or(!refusal.empty(), MPI_COMM_WORLD))
      {
        if (!refusal.empty())
          std::cerr << "grainfrac-benchmark: " << refusal
                    << "; fused step not timed" << std::endl;
        figures << ", \"fused_ns_per_cell_step\": null";
      }
    else
      {
        const FusedElasticStep &fused = *fused_step;
        AlignedDoubles ours_v = layout.make_vector(), ours_d = u_exchanged;
        grains.apply(u_exchanged, force);
        law.add_all_forces(interfaces, u_exchanged, force);
        integrator.update(layout,
                          force,
                          inverse_mass,
                          grains.lumped_mass(),
                          dt,
                          dt,
                          ours_v,
                          ours_d);
        AlignedDoubles fused_v = layout.make_vector(),
                       fused_d = layout.make_vector();
        fused.step(u_exchanged, fused_d, fused_v, dt);
        const std::size_t n_owned =
          std::size_t(layout.n_owned_batches()) * DofLayout::dofs_per_batch;
        // A NaN anywhere (std::max would drop it) makes the difference
        // infinite, so that the check below fails.
        const auto worse = [](const double so_far, const double value) {
          return std::isnan(value) ? std::numeric_limits<double>::infinity()
                                   : std::max(so_far, value);
        };
        double v_scale = 0, v_difference = 0, d_scale = 0, d_difference = 0;
        for (std::size_t i = 0; i < n_owned; ++i)
          {
            v_scale = std::max(v_scale, std::abs(ours_v[i]));
            v_difference =
              worse(v_difference, std::abs(ours_v[i] - fused_v[i]));
            d_scale = std::max(d_scale, std::abs(ours_d[i]));
            d_difference =
              worse(d_difference, std::abs(ours_d[i] - fused_d[i]));
          }
        const double fused_difference =
          std::max(dealii::Utilities::MPI::max(v_difference, MPI_COMM_WORLD) /
                     dealii::Utilities::MPI::max(v_scale, MPI_COMM_WORLD),
                   dealii::Utilities::MPI::max(d_difference, MPI_COMM_WORLD) /
                     dealii::Utilities::MPI::max(d_scale, MPI_COMM_WORLD));
        if (!(fused_difference <= 1e-10))
          {
            std::cerr << "grainfrac-benchmark: the fused step disagrees with "
                         "GrainFrac's (relative "
                      << fused_difference << ")" << std::endl;
            throw Disagreement();
          }
        AlignedDoubles buffers[2]  = {u, layout.make_vector()};
        AlignedDoubles velocity    = layout.make_vector();
        unsigned int   current     = 0;
        const double   fused_time  = per_cell_step(steps, [&]() {
          layout.exchange_ghosts_start(buffers[current]);
          layout.exchange_ghosts_finish(buffers[current]);
          fused.step(buffers[current], buffers[1 - current], velocity, dt);
          current = 1 - current;
        });
        const double   fused_bytes = fused.bytes_per_cell();
        figures << ", \"fused_ns_per_cell_step\": " << ns(fused_time)
                << ", \"fused_bytes_per_cell_step\": " << fused_bytes
                << ", \"fused_step_over_floor\": "
                << fused_time * bandwidth / fused_bytes
                << ", \"fused_speedup\": " << ours.full / fused_time
                << ", \"fused_difference\": " << fused_difference;
      }
    return figures.str();
  }

  std::string
  OperatorBenchmark::extrinsic_figures(const double one_cell_step,
                                       const double dt) const
  {
    GrainAssembly body(MPI_COMM_WORLD);
    build_bar(body);
    body.distribute(materials, true, GrainNodeTies::Scope::specimen);
    const auto  &body_layout = body.layout();
    InterfaceSet none;
    none.reinit(body_layout,
                body.grains(),
                materials,
                body.grain_map(),
                stiffness,
                {},
                [](const std::uint64_t) { return false; });
    InterfaceLaws::LinearElasticLaw no_law;
    no_law.initialize(none);
    MassMatrix body_mass;
    body_mass.reinit(body, nullptr, 0.);
    AlignedDoubles displacement = random_displacement(body_layout),
                   velocity     = body_layout.make_vector(),
                   body_force   = body_layout.make_vector();
    const auto time_step_of     = [&](const InterfaceSet          &faces,
                                  InterfaceLaws::InterfaceLaw &faces_law,
                                  const MassMatrix            &mass) {
      ExplicitOperator step(body, faces, faces_law, nullptr, &mass, integrator);
      return per_cell_step(steps, [&]() {
        step.apply(0, displacement, body_force);
        step.advance(1, dt, body_force, velocity, displacement);
      });
    };
    const double intact = time_step_of(none, no_law, body_mass);

    constexpr unsigned int iterations   = 40;
    const double           intact_limit = estimate_stable_time_step(body_layout,
                                                          body.grains(),
                                                          none,
                                                          body.ties(),
                                                          body_mass.blended(),
                                                          MPI_COMM_WORLD,
                                                          iterations)
                                  .eigenvalue_step;
    const double intrinsic_limit =
      estimate_stable_time_step(assembly.layout(),
                                assembly.grains(),
                                interfaces,
                                assembly.ties(),
                                lumped_mass.blended(),
                                MPI_COMM_WORLD,
                                iterations)
        .eigenvalue_step;

    // A tenth of the faces inserted, chosen by key (the same on any
    // partition), their nodes untied, the cohesive law's extrinsic branch
    // on them from a zero traction.
    InterfaceSet candidates;
    candidates.reinit(
      body_layout, body.grains(), materials, body.grain_map(), stiffness);
    std::vector<std::uint64_t> chosen;
    for (unsigned int b = 0; b < candidates.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        if (candidates.face(b, l).area > 0 &&
            unit_interval(mix_bits(candidates.face(b, l).key + 7)) < 0.1)
          chosen.push_back(candidates.face(b, l).key);
    std::vector<std::uint64_t> inserted;
    for (const auto &part :
         dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, chosen))
      inserted.insert(inserted.end(), part.begin(), part.end());
    std::sort(inserted.begin(), inserted.end());
    inserted.erase(std::unique(inserted.begin(), inserted.end()),
                   inserted.end());
    body.ties().split(inserted);
    MassMatrix parted_mass;
    parted_mass.reinit(body, nullptr, 0.);
    InterfaceSet inserted_faces;
    inserted_faces.reinit(body_layout,
                          body.grains(),
                          materials,
                          body.grain_map(),
                          stiffness,
                          {},
                          [&](const std::uint64_t key) {
                            return std::binary_search(inserted.begin(),
                                                      inserted.end(),
                                                      key);
                          });
    dealii::ParameterHandler law_prm;
    InterfaceLaws::MixedModeCohesiveLaw::declare_parameters(law_prm);
    InterfaceLaws::MixedModeCohesiveLaw extrinsic_law;
    extrinsic_law.parse_parameters(law_prm);
    extrinsic_law.enable_extrinsic_insertion();
    extrinsic_law.initialize(inserted_faces);
    const double zero_traction[3] = {0., 0., 0.};
    for (unsigned int b = 0; b < inserted_faces.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        if (inserted_faces.face(b, l).area > 0)
          extrinsic_law.insert_face(b, l, zero_traction);
    displacement = random_displacement(body_layout);
    const double tenth =
      time_step_of(inserted_faces, extrinsic_law, parted_mass);

    std::ostringstream figures;
    figures << ", \"extrinsic_intact_ns_per_cell_step\": " << 1e9 * intact
            << ", \"extrinsic_intact_over_intrinsic\": "
            << intact / one_cell_step
            << ", \"extrinsic_tenth_inserted_ns_per_cell_step\": "
            << 1e9 * tenth << ", \"extrinsic_tenth_inserted_over_intrinsic\": "
            << tenth / one_cell_step
            << ", \"extrinsic_inserted_faces\": " << inserted.size()
            << ", \"extrinsic_stable_step_s\": " << intact_limit
            << ", \"intrinsic_stable_step_s\": " << intrinsic_limit
            << ", \"extrinsic_stable_step_ratio\": "
            << intact_limit / intrinsic_limit;
    return figures.str();
  }

  std::string
  OperatorBenchmark::voronoi_figures(const double one_cell_step,
                                     const double dt) const
  {
    GrainMap::Parameters voronoi;
    voronoi.model            = GrainMap::Model::voronoi;
    voronoi.number_of_grains = std::max(1., std::round(n_cells / 27.));
    GrainAssembly grain_assembly(MPI_COMM_WORLD);
    build_bar(grain_assembly);
    grain_assembly.build_grain_structure(voronoi);
    grain_assembly.distribute(materials);
    const auto  &grain_map    = grain_assembly.grain_map();
    const auto  &grain_layout = grain_assembly.layout();
    InterfaceSet grain_interfaces;
    grain_interfaces.reinit(
      grain_layout, grain_assembly.grains(), materials, grain_map, stiffness);
    InterfaceLaws::LinearElasticLaw grain_law;
    grain_law.initialize(grain_interfaces);
    MassMatrix tied_mass;
    tied_mass.reinit(grain_assembly, nullptr, 0.);
    ExplicitOperator grain_step(grain_assembly,
                                grain_interfaces,
                                grain_law,
                                nullptr,
                                &tied_mass,
                                integrator);
    const auto      &ties = grain_assembly.ties();

    AlignedDoubles displacement = random_displacement(grain_layout),
                   velocity     = grain_layout.make_vector(),
                   grain_force  = grain_layout.make_vector();
    const auto tie              = [&]() { ties.sum_over_groups(grain_force); };
    // The whole step: forces, the ties' sums, the update.
    const double step           = per_cell_step(steps, [&]() {
      grain_step.apply(0, displacement, grain_force);
      grain_step.advance(1, dt, grain_force, velocity, displacement);
    });
    const double tie_time       = per_cell_step(steps, tie);
    const double interface_time = per_cell_step(steps, [&]() {
      grain_law.add_all_forces(grain_interfaces, displacement, grain_force);
    });
    double       faces          = 0;
    for (unsigned int b = 0; b < grain_interfaces.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        faces += grain_interfaces.count_weight(b)[l];
    faces = dealii::Utilities::MPI::sum(faces, MPI_COMM_WORLD);
    std::ostringstream figures;
    figures << ", \"voronoi_grains\": " << grain_map.statistics().n_grains
            << ", \"voronoi_interfaces\": " << faces
            << ", \"voronoi_ns_per_cell_step\": " << 1e9 * step
            << ", \"voronoi_step_over_one_cell_grains\": "
            << step / one_cell_step
            << ", \"voronoi_interface_ns_per_cell_step\": "
            << 1e9 * interface_time;
    // Its floors, as the one-cell grains' (the ties' index arrays are not
    // counted: a lower bound).
    const double bytes =
      bytes_per_cell_step(grain_assembly, grain_interfaces, 0);
    const double flops  = flops_per_cell_step(faces / n_cells);
    const double larger = std::max(bytes / bandwidth, flops / fma_peak);
    figures << ", \"voronoi_bytes_per_cell_step\": " << bytes
            << ", \"voronoi_floor_ns_per_cell_step\": "
            << 1e9 * bytes / bandwidth
            << ", \"voronoi_flops_per_cell_step\": " << flops
            << ", \"voronoi_arithmetic_floor_ns_per_cell_step\": "
            << 1e9 * flops / fma_peak
            << ", \"voronoi_step_over_larger_floor\": " << step / larger
            << ", \"tie_ns_per_cell_step\": " << 1e9 * tie_time;
    return figures.str();
  }

  std::string
  OperatorBenchmark::curved_figures(const double structured_step,
                                    const double dt) const
  {
    std::ifstream input(cylinder_mesh);
    if (!input)
      {
        if (is_root)
          std::cerr << "grainfrac-benchmark: no curved case, cannot open `"
                    << cylinder_mesh << "' (--cylinder-mesh)" << std::endl;
        return ", \"curved_ns_per_cell_step\": null";
      }
    GrainAssembly cylinder(MPI_COMM_WORLD);
    {
      dealii::Triangulation<3> coarse;
      dealii::GridIn<3>        grid_in(coarse);
      grid_in.read_msh(input);
      cylinder.mesh().copy_triangulation(coarse);
      cylinder.mesh().refine_global(cylinder_refinements);
    }
    cylinder.build_grain_structure(GrainMap::Parameters());
    cylinder.distribute(materials);
    const auto  &layout = cylinder.layout();
    InterfaceSet faces;
    faces.reinit(
      layout, cylinder.grains(), materials, cylinder.grain_map(), stiffness);
    InterfaceLaws::LinearElasticLaw cylinder_law;
    cylinder_law.initialize(faces);
    MassMatrix mass;
    mass.reinit(cylinder, nullptr, 0.);
    ExplicitOperator step(
      cylinder, faces, cylinder_law, nullptr, &mass, integrator);

    AlignedDoubles displacement = random_displacement(layout),
                   velocity     = layout.make_vector(),
                   forces       = layout.make_vector();
    const double cells          = cylinder.mesh().n_global_active_cells();
    // Seconds per cell-step of this mesh (per_cell_step() divides by the
    // bar's cells).
    const double per_cell = n_cells / cells;
    const double full     = per_cell * per_cell_step(steps, [&]() {
                          step.apply(0, displacement, forces);
                          step.advance(1, dt, forces, velocity, displacement);
                        });
    const double bulk     = per_cell * per_cell_step(steps, [&]() {
                          cylinder.grains().apply(displacement, forces);
                        });
    const double interface_time =
      per_cell * per_cell_step(steps, [&]() {
        cylinder_law.add_all_forces(faces, displacement, forces);
      });
    const auto [general_begin, general_end] =
      layout.batch_range(ElasticGrainOperator::general_cells);
    const double general_share =
      dealii::Utilities::MPI::sum(double(general_end - general_begin),
                                  MPI_COMM_WORLD) /
      dealii::Utilities::MPI::sum(double(layout.n_owned_batches()),
                                  MPI_COMM_WORLD);
    double counted_faces = 0;
    for (unsigned int b = 0; b < faces.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        counted_faces += faces.count_weight(b)[l];
    counted_faces = dealii::Utilities::MPI::sum(counted_faces, MPI_COMM_WORLD);
    const double       bytes  = bytes_per_cell_step(cylinder, faces, 0);
    const double       flops  = flops_per_cell_step(counted_faces / cells);
    const double       larger = std::max(bytes / bandwidth, flops / fma_peak);
    std::ostringstream figures;
    figures << ", \"curved_cells\": " << cells
            << ", \"curved_interfaces\": " << counted_faces
            << ", \"curved_general_batch_share\": " << general_share
            << ", \"curved_ns_per_cell_step\": " << 1e9 * full
            << ", \"curved_step_over_structured_bar\": "
            << full / structured_step
            << ", \"curved_bulk_ns_per_cell_step\": " << 1e9 * bulk
            << ", \"curved_interface_ns_per_cell_step\": "
            << 1e9 * interface_time
            << ", \"curved_bytes_per_cell_step\": " << bytes
            << ", \"curved_floor_ns_per_cell_step\": "
            << 1e9 * bytes / bandwidth
            << ", \"curved_flops_per_cell_step\": " << flops
            << ", \"curved_arithmetic_floor_ns_per_cell_step\": "
            << 1e9 * flops / fma_peak
            << ", \"curved_step_over_larger_floor\": " << full / larger
            << neighbour_distances(faces, "curved_")
            << neighbour_distances(interfaces, "bar_");
    return figures.str();
  }

  std::string
  OperatorBenchmark::blended_figures(const Timings &ours, const double dt)
  {
    const auto        &layout = assembly.layout();
    std::ostringstream figures;
    MassMatrix         blended;
    blended.reinit(assembly, nullptr, 0.5);
    AlignedDoubles velocity = layout.make_vector(), displacement = u;
    const double   blended_update = per_cell_step(steps, [&]() {
      blended.update(integrator, force, dt, dt, velocity, displacement);
    });
    figures << ", \"blended_update_ns_per_cell_step\": " << ns(blended_update)
            << ", \"blended_update_over_lumped\": "
            << blended_update / ours.update;
    return figures.str();
  }

  void
  OperatorBenchmark::run_elastic_case(const bool everything)
  {
    // The time step does not change the cost here.
    const double dt   = 1e-9;
    auto         ours = time_our_step(law, u, dt);
    ours.bytes        = bytes_per_cell_step(assembly, interfaces, 0.);
    ours.flops        = flops_per_cell_step(n_counted_faces / n_cells);
    elastic_resident  = ours.resident;
    measure_triad();
    measure_fma_peak();
    if (!everything)
      {
        print("elastic",
              ours,
              0,
              0,
              difference_reference,
              difference_sparse,
              ", \"matrix_free_ns_per_cell_step\": null");
        return;
      }

    // In this order: each part has collective calls, and the last reads
    // the force the ones before it left.
    std::string figures = matrix_free_figures(ours, dt);
    figures += fused_figures(ours, dt);
    figures += voronoi_figures(ours.full, dt);
    figures += extrinsic_figures(ours.full, dt);
    figures += curved_figures(ours.full, dt);
    figures += blended_figures(ours, dt);
    const double reference = time_dealii_step(std::max(1u, steps / 50),
                                              u_dealii,
                                              dt,
                                              [&](auto &ku, const auto &x) {
                                                textbook->vmult(ku, x);
                                              });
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
          figures);
  }

  void
  OperatorBenchmark::run_fracture_case()
  {
    const auto  &layout = assembly.layout();
    const auto  &grains = assembly.grains();
    const double resident_before =
      dealii::Utilities::MPI::max(resident_bytes(), MPI_COMM_WORLD);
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
    dealii::Vector<double> u_fracture_dealii(reference_dofs),
      reference_force(reference_dofs);
    for (unsigned int s = 0; s < layout.n_owned_slots() && references; ++s)
      if (!layout.is_padding(s))
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int n = 0; n < 8; ++n)
            u_fracture_dealii[layout.dof_index(s, c, n)] =
              u_fracture[layout.offset(s, c, n)];

    constexpr unsigned int n_state =
      InterfaceLaws::MixedModeCohesiveLaw::n_state_variables;
    // The reference's state, point by point (only when it runs: else its
    // memory would count as the law's).
    std::vector<double> textbook_state(references
                                         ? std::size_t(interfaces.n_faces()) *
                                             InterfaceSet::points_per_face *
                                             n_state
                                         : 0,
                                       0.);
    const auto textbook_cohesive = [&](auto &ku, const auto &x) {
      textbook->vmult(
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

    // Shares of the interfaces over all ranks.
    const auto share =
      [&](const InterfaceLaws::InterfaceLaw::DamageStatistics &counts,
          const bool                                           broken_only) {
        const double local = (broken_only ? 0. : counts.partly_damaged) +
                             counts.tensile_cracks + counts.shear_cracks;
        return dealii::Utilities::MPI::sum(local, MPI_COMM_WORLD) /
               n_counted_faces;
      };

    // Both from a fresh state: the first step's forces agree.
    AlignedDoubles u_fresh = u_fracture;
    layout.exchange_ghosts_start(u_fresh);
    layout.exchange_ghosts_finish(u_fresh);
    grains.apply(u_fresh, force);
    cohesive.add_all_forces(interfaces, u_fresh, force);
    const double fresh_share =
      share(cohesive.damage_statistics(interfaces), false);
    if (references)
      textbook_cohesive(reference_force, u_fracture_dealii);
    double fracture_scale = 0, fracture_difference = 0;
    for (unsigned int s = 0; s < layout.n_owned_slots() && references; ++s)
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
    if (references)
      fracture_difference /= fracture_scale;
    if (fracture_difference > 1e-10)
      {
        std::cerr << "grainfrac-benchmark: the fracture-law forces disagree "
                     "with the textbook reference (relative "
                  << fracture_difference << ")" << std::endl;
        throw Disagreement();
      }

    cohesive.initialize(interfaces);
    std::fill(textbook_state.begin(), textbook_state.end(), 0.);
    const double dt =
      0.5 * dealii::Utilities::MPI::min(interfaces.local_time_step_limit(),
                                        MPI_COMM_WORLD);
    auto         ours       = time_our_step(cohesive, u_fracture, dt);
    const auto   statistics = cohesive.damage_statistics(interfaces);
    const double reference  = time_dealii_step(std::max(1u, steps / 50),
                                              u_fracture_dealii,
                                              dt,
                                              textbook_cohesive);
    // The cohesive law reads and writes its 13 state variables per point
    // and reads the points' strength factors.
    constexpr double state_bytes_per_batch =
      (2. * InterfaceLaws::MixedModeCohesiveLaw::n_state_variables + 1) *
      InterfaceSet::points_per_face * simd_width * sizeof(double);
    ours.bytes =
      bytes_per_cell_step(assembly,
                          interfaces,
                          interfaces.n_batches() * state_bytes_per_batch);
    ours.flops = flops_per_cell_step(n_counted_faces / n_cells);
    // The elastic case's memory and what this case adds (the law's state):
    // the references and the MatrixFree peer have come and gone since, and
    // the allocator need not return their memory.
    ours.resident = elastic_resident + ours.resident - resident_before;
    cohesive.initialize(interfaces);
    const auto   all_inelastic = time_our_step(cohesive, u_everywhere, dt);
    const double share_all =
      share(cohesive.damage_statistics(interfaces), false);
    std::ostringstream extra;
    extra << ", \"matrix_free_ns_per_cell_step\": null"
          << ", \"damaged_share_first_step\": " << fresh_share
          << ", \"damaged_share_end\": " << share(statistics, false)
          << ", \"broken_share_end\": " << share(statistics, true)
          << ", \"all_damaged_ns_per_cell_step\": " << ns(all_inelastic.full)
          << ", \"all_damaged_interface_ns_per_cell_step\": "
          << ns(all_inelastic.interfaces)
          << ", \"all_damaged_share_end\": " << share_all;
    print("fracture", ours, reference, 0, fracture_difference, -1, extra.str());
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  Options                                  options;
  for (int i = 1; i < argc; ++i)
    {
      const std::string option = argv[i];
      if (option == "--cells-along-bar" && i + 1 < argc)
        options.cells_along_bar = std::stoi(argv[++i]);
      else if (option == "--steps" && i + 1 < argc)
        options.steps = std::stoi(argv[++i]);
      else if (option == "--no-references")
        options.references = false;
      else if (option == "--cylinder-mesh" && i + 1 < argc)
        options.cylinder_mesh = argv[++i];
      else if (option == "--cylinder-refinements" && i + 1 < argc)
        options.cylinder_refinements = std::stoi(argv[++i]);
      else if (option == "--case" && i + 1 < argc &&
               (std::string(argv[i + 1]) == "all" ||
                std::string(argv[i + 1]) == "elastic-step" ||
                std::string(argv[i + 1]) == "fracture"))
        options.cases = argv[++i];
      else
        {
          std::cerr << "usage: grainfrac-benchmark [--cells-along-bar N] "
                       "[--steps S] [--no-references] [--cylinder-mesh FILE] "
                       "[--cylinder-refinements R] "
                       "[--case all|elastic-step|fracture]"
                    << std::endl;
          return 2;
        }
    }
  if (options.cells_along_bar < 4 || options.cells_along_bar % 4 != 0 ||
      options.steps == 0)
    {
      std::cerr << "grainfrac-benchmark: --cells-along-bar must be a positive "
                   "multiple of 4 and --steps positive."
                << std::endl;
      return 2;
    }
  try
    {
      OperatorBenchmark benchmark(options);
      benchmark.compare_forces();
      benchmark.run_elastic_case(options.cases == "all");
      if (options.cases != "elastic-step")
        benchmark.run_fracture_case();
    }
  catch (const Disagreement &)
    {
      return 1;
    }
  return 0;
}
