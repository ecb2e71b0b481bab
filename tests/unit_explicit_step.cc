// Unit tests of the explicit step: the one sweep over the cells against the
// three passes over the whole arrays it replaced.

#include <grainfrac/time_integration/explicit_operator.h>
#include <grainfrac/time_integration/mass_matrix.h>

#include <deal.II/grid/grid_generator.h>

#include "unit_testing.h"

namespace
{
  using namespace GrainFrac;
  using namespace GrainFrac::UnitTesting;

  /** A box of 24 x 12 x 12 cells, affine or with distorted cells. */
  dealii::Triangulation<3>
  box(const bool distorted)
  {
    dealii::Triangulation<3> mesh;
    dealii::GridGenerator::subdivided_hyper_rectangle(mesh,
                                                      {24, 12, 12},
                                                      dealii::Point<3>(),
                                                      {0.024, 0.012, 0.012});
    if (distorted)
      dealii::GridTools::distort_random(0.2, mesh, true, 7);
    return mesh;
  }

  /** Counts over all ranks. */
  unsigned long long
  on_all_ranks(const unsigned long long count)
  {
    return dealii::Utilities::MPI::sum(count, MPI_COMM_WORLD);
  }

  /**
   * The forces of @p assembly's explicit step with the mixed-mode cohesive
   * law, through elastic steps, damage, breakage and compression: the sweep
   * and the three passes (ExplicitOperator::ForceOrder), each with its own
   * law, must give the same bits in every step, and so the same law state.
   */
  void
  compare_sweep_with_passes(const std::string &label,
                            Assembly          &assembly,
                            const bool         expect_deferred_sides)
  {
    using Law = InterfaceLaws::MixedModeCohesiveLaw;
    dealii::ParameterHandler prm;
    InterfaceSet::StiffnessParameters::declare_parameters(prm);
    InterfaceProperties::Parameters::declare_parameters(prm);
    Law::declare_parameters(prm);
    prm.set("Tensile strength", "10e6");
    prm.enter_subsection("Weibull");
    prm.set("Homogeneity index", "3");
    prm.leave_subsection();
    InterfaceSet::StiffnessParameters stiffness;
    stiffness.parse_parameters(prm);
    InterfaceProperties::Parameters properties;
    properties.parse_parameters(prm);
    InterfaceSet interfaces;
    interfaces.reinit(assembly.layout,
                      assembly.grains,
                      assembly.materials,
                      assembly.grain_map,
                      stiffness,
                      properties);

    // The sweep is more than the passes: several blocks of cells, faces
    // between ranks in the last one, deferred sides on the ball.
    unsigned long long deferred = 0, ghost_face_batches = 0;
    for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
      deferred +=
        interfaces.deferred_side(b) != InterfaceSet::DeferredSide::none;
    const unsigned int ghost_block = interfaces.n_sweep_blocks() - 1;
    for (unsigned int d = 0; d < 3; ++d)
      {
        const auto [first, end] = interfaces.sweep_batches(ghost_block, d);
        ghost_face_batches += end - first;
      }
    const unsigned int n_ranks =
      dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    const unsigned int fewest_blocks =
      dealii::Utilities::MPI::min(ghost_block, MPI_COMM_WORLD);
    check(fewest_blocks >= 2,
          label + ": every rank sweeps " + std::to_string(fewest_blocks) +
            " or more blocks of cells");
    check((on_all_ranks(deferred) > 0) == expect_deferred_sides,
          label + ": " + std::to_string(on_all_ranks(deferred)) +
            " batches with a deferred side");
    unsigned long long read_early = 0;
    for (const auto &[first, end] : interfaces.cell_batches_read_early())
      read_early += end - first;
    check((on_all_ranks(read_early) > 0) == expect_deferred_sides,
          label + ": " + std::to_string(on_all_ranks(read_early)) +
            " cell batches are read before their block (and so move "
            "before the sweep)");
    check((on_all_ranks(ghost_face_batches) > 0) == (n_ranks > 1),
          label + ": " + std::to_string(on_all_ranks(ghost_face_batches)) +
            " face batches wait for the ghost values");

    Law swept, passed;
    for (Law *law : {&swept, &passed})
      {
        law->parse_parameters(prm);
        law->initialize(interfaces);
      }
    ExplicitOperator sweep(
      assembly.grain_assembly, interfaces, swept, nullptr, nullptr);
    ExplicitOperator passes(
      assembly.grain_assembly, interfaces, passed, nullptr, nullptr);
    passes.set_force_order(ExplicitOperator::ForceOrder::three_passes);

    const double      k_t              = interfaces.stiffness(0, 0)[0];
    const double      onset            = 10e6 / k_t;
    const double      final_separation = 2 * 50 / 10e6;
    const auto       &layout           = assembly.layout;
    const std::size_t n_owned =
      std::size_t(layout.n_owned_batches()) * DofLayout::dofs_per_batch;
    unsigned long long differing = 0, compared = 0, record_differing = 0,
                       wrong_records    = 0;
    double         largest_normal_force = 0, largest_record_error = 0;
    bool           energies_equal = true;
    AlignedDoubles u_sweep, u_passes, f_sweep = layout.make_vector(),
                                      f_passes = layout.make_vector();
    for (unsigned int step = 0; step < 24; ++step)
      {
        // Elastic, then past the onset, then towards breakage; squeezed
        // every fifth step. Each grain moves rigidly by its own amount.
        const double amplitude =
          (step < 8 ? onset * 0.15 * step
                    : final_separation * 0.025 * (step - 7)) *
          (step % 5 == 4 ? -1 : 1);
        u_sweep = layout.make_vector();
        for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
          if (!layout.is_padding(s))
            {
              const auto centre = layout.cell(s)->center();
              const auto grain  = assembly.grain_map.grain_id(layout.cell(s));
              for (unsigned int n = 0; n < 8; ++n)
                for (unsigned int c = 0; c < 3; ++c)
                  u_sweep[layout.offset(s, c, n)] =
                    amplitude * std::sin(1.7 * double(grain % 97) * (c + 1) +
                                         3e2 * centre[0] + 0.3 * step);
            }
        u_passes = u_sweep;
        ExactSum energy_sweep, energy_passes;
        // Every other step records the faces' normal forces, as a step
        // that a history row follows does.
        const bool record = step % 2 == 0;
        if (record)
          for (Law *law : {&swept, &passed})
            law->record_normal_forces_of_next_step();
        sweep.internal_forces(u_sweep, f_sweep, &energy_sweep);
        passes.internal_forces(u_passes, f_passes, &energy_passes);
        for (std::size_t i = 0; i < n_owned; ++i)
          differing +=
            std::memcmp(&f_sweep[i], &f_passes[i], sizeof(double)) != 0;
        compared += n_owned;
        const auto &recorded = swept.recorded_normal_forces();
        wrong_records += (recorded.empty() == record) ||
                         (passed.recorded_normal_forces().empty() == record);
        if (record)
          {
            // The same in either order, and what the law's tractions from
            // its advanced state give (to round-off: the law evaluates the
            // point again).
            const auto &other = passed.recorded_normal_forces();
            record_differing +=
              std::memcmp(recorded.data(),
                          other.data(),
                          recorded.size() * sizeof(double)) != 0;
            const auto evaluated = swept.normal_forces(interfaces, u_sweep, {});
            for (std::size_t i = 0; i < recorded.size(); ++i)
              {
                largest_normal_force =
                  std::max(largest_normal_force, std::abs(evaluated[i]));
                largest_record_error =
                  std::max(largest_record_error,
                           std::abs(recorded[i] - evaluated[i]));
              }
          }
        energies_equal =
          energies_equal && energy_sweep.value() == energy_passes.value();
      }
    differing = on_all_ranks(differing);
    compared  = on_all_ranks(compared);
    check(differing == 0,
          label +
            ": the sweep's forces are the three passes', bit for bit, "
            "in all 24 steps (" +
            std::to_string(differing) + " of " + std::to_string(compared) +
            " values differ)");
    check(energies_equal,
          label + ": the same strain energy from the grain forces' pass");
    check(on_all_ranks(wrong_records) == 0,
          label + ": the steps asked to record the normal forces, and only "
                  "they, recorded them");
    check(on_all_ranks(record_differing) == 0,
          label + ": the recorded normal forces are the same bits in both "
                  "orders");
    largest_normal_force =
      dealii::Utilities::MPI::max(largest_normal_force, MPI_COMM_WORLD);
    largest_record_error =
      dealii::Utilities::MPI::max(largest_record_error, MPI_COMM_WORLD);
    check(largest_normal_force > 0 &&
            largest_record_error <= 1e-12 * largest_normal_force,
          label +
            ": the recorded normal forces are the law's tractions "
            "integrated (largest difference " +
            to_text(largest_record_error) + " N of " +
            to_text(largest_normal_force) + " N)");

    // Then the time loop's step from the last state: the update of each
    // block just before its forces against the update pass and the three
    // passes, with mass damping and, where the cells share no nodes, the
    // blended mass; the cells that other ranks read move first.
    for (const double blend : {0., 0.5})
      {
        if (blend > 0 && assembly.ties.active())
          continue;
        MassMatrix mass;
        mass.reinit(assembly.grain_assembly, nullptr, blend);
        const CentralDifference integrator(2e5);
        ExplicitOperator        stepped(assembly.grain_assembly,
                                 interfaces,
                                 swept,
                                 nullptr,
                                 &mass,
                                 integrator);
        ExplicitOperator        separate(assembly.grain_assembly,
                                  interfaces,
                                  passed,
                                  nullptr,
                                  &mass,
                                  integrator);
        stepped.set_update_placement(
          ExplicitOperator::UpdatePlacement::in_sweep);
        separate.set_force_order(ExplicitOperator::ForceOrder::three_passes);
        AlignedDoubles v_sweep = layout.make_vector(), v_passes;
        for (std::size_t i = 0; i < n_owned; ++i)
          v_sweep[i] = 1e-3 * std::cos(1e-2 * double(i));
        v_passes                 = v_sweep;
        unsigned long long moved = 0, state_differing = 0;
        double             dissipated_sweep = 0, dissipated_passes = 0;
        const double       dt = 1e-9;
        for (unsigned int step = 1; step < 9; ++step)
          {
            dissipated_sweep +=
              stepped
                .advance_and_compute_forces(
                  step, step * dt, dt, u_sweep, v_sweep, f_sweep)
                .value();
            dissipated_passes +=
              separate
                .advance_and_compute_forces(
                  step, step * dt, dt, u_passes, v_passes, f_passes)
                .value();
            for (std::size_t i = 0; i < n_owned; ++i)
              state_differing +=
                (std::memcmp(&f_sweep[i], &f_passes[i], sizeof(double)) != 0) +
                (std::memcmp(&v_sweep[i], &v_passes[i], sizeof(double)) != 0) +
                (std::memcmp(&u_sweep[i], &u_passes[i], sizeof(double)) != 0);
            moved += n_owned;
          }
        state_differing = on_all_ranks(state_differing);
        check(state_differing == 0 && dissipated_sweep == dissipated_passes &&
                dissipated_sweep > 0,
              label + (blend > 0 ? ", blended mass" : ", lumped mass") +
                ": 8 damped steps with the update in the sweep give the "
                "update pass's displacement, velocity and forces bit for "
                "bit (" +
                std::to_string(state_differing) + " of " +
                std::to_string(3 * on_all_ranks(moved)) +
                " values differ) and the same damping dissipation (" +
                to_text(dissipated_sweep) + " J on this rank)");
      }

    const auto a = swept.damage_statistics(interfaces),
               b = passed.damage_statistics(interfaces);
    const auto broken =
      dealii::Utilities::MPI::sum(a.tensile_cracks + a.shear_cracks,
                                  MPI_COMM_WORLD);
    const auto damaged =
      dealii::Utilities::MPI::sum(a.partly_damaged, MPI_COMM_WORLD);
    check(a.partly_damaged == b.partly_damaged &&
            a.tensile_cracks == b.tensile_cracks &&
            a.shear_cracks == b.shear_cracks && broken > 0 && damaged > 0,
          label + ": the same damage (" + to_text(damaged) + " damaged, " +
            to_text(broken) + " broken faces)");
    const auto energies_sweep  = swept.energies(interfaces, u_sweep),
               energies_passes = passed.energies(interfaces, u_passes);
    bool same = energies_sweep.size() == energies_passes.size();
    for (const auto &[name, sum] : energies_sweep)
      same = same && energies_passes.count(name) > 0 &&
             energies_passes.at(name).value() == sum.value();
    check(same, label + ": the same interface energies and dissipation");
  }

  /**
   * The explicit step's one sweep gives the forces of the three passes bit
   * for bit, on distorted and affine cells, cells of several orientations,
   * grains of many cells, on any number of ranks.
   */
  GRAINFRAC_UNIT_TEST(sweep_versus_passes)
  {
    {
      Assembly assembly(box(true), true);
      compare_sweep_with_passes("distorted box", assembly, false);
    }
    {
      Assembly assembly(flattened_ball(), true);
      compare_sweep_with_passes("flattened ball", assembly, true);
    }
    {
      GrainMap::Parameters grains;
      grains.model           = GrainMap::Model::voronoi;
      grains.mean_grain_size = 0.004;
      grains.voronoi_seed    = 3;
      Assembly assembly(box(false), grains);
      check(assembly.ties.active(), "Voronoi grains of many cells are tied");
      compare_sweep_with_passes("Voronoi grains, affine cells",
                                assembly,
                                false);
    }
  }
} // namespace
