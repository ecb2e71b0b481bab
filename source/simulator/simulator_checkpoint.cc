// The Simulator's checkpoint and restart: what "the state of a run" is.
//
// A checkpoint is taken in the middle of step n: its forces and loads are
// done, its history row and output are not (the resumed run writes them).
// It holds d_n, v_(n-1/2) and f_n of every cell, the history of every
// interface point and loaded node, the per-rank totals, and the saved states
// of the plugins and of the output series. The mesh is not stored: it is a
// function of the parameters, which must be unchanged, and every record is
// found by its partition-independent cell or face key, so that a restart may
// use another number of ranks. Simulator::serialize() names the state once,
// for writing and restoring alike (CheckpointArchive).

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <grainfrac/checkpoint/checkpoint_archive.h>
#include <grainfrac/checkpoint/saved_state.h>
#include <grainfrac/checkpoint/stop_signal.h>
#include <grainfrac/core/error.h>
#include <grainfrac/core/input_files.h>
#include <grainfrac/core/key_hash.h>
#include <grainfrac/simulator/parameter_text.h>
#include <grainfrac/simulator/simulator.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <regex>

namespace GrainFrac
{
  namespace
  {
    /** Per cell in a checkpoint: d, v and f, 24 values each. */
    constexpr unsigned int saved_values_per_cell = 3 * DofLayout::dofs_per_cell;

    /** The entries a resumed run may change. */
    const std::vector<std::string> entries_that_may_change = {
      "End time",
      "Output directory",
      "Time stepping/Maximum number of steps",
      "Output/Progress interval",
      "Checkpointing/"};

    /**
     * A fingerprint of the mesh and the grain structure, the same on every
     * partition: the cells' keys, vertices, grains and material ids, mixed
     * per cell and summed modulo 2^64 over the cells of all ranks.
     * Collective.
     */
    std::string
    grain_structure_fingerprint(const GrainAssembly &assembly)
    {
      const auto   &layout = assembly.layout();
      std::uint64_t local  = 0;
      for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
        if (!layout.is_padding(s))
          {
            const auto   &cell = layout.cell(s);
            std::uint64_t bits = mix_bits(layout.cell_key(s));
            bits = mix_bits(bits ^ assembly.grain_map().grain_id(cell));
            bits = mix_bits(bits ^ cell->material_id());
            for (unsigned int vertex = 0; vertex < 8; ++vertex)
              for (unsigned int c = 0; c < 3; ++c)
                {
                  std::uint64_t coordinate;
                  const double  x = cell->vertex(vertex)[c];
                  std::memcpy(&coordinate, &x, sizeof(coordinate));
                  bits = mix_bits(bits ^ coordinate);
                }
            local += bits;
          }
      std::uint64_t total = 0;
      MPI_Allreduce(
        &local, &total, 1, MPI_UINT64_T, MPI_SUM, assembly.communicator());
      return std::to_string(total);
    }

    /**
     * Refuses a resume whose input files differ from those the checkpoint
     * recorded (@p saved, input_fingerprints()' lines), naming the first.
     * Rank 0 reads the files; every rank gets its verdict.
     */
    void
    check_input_files(const std::string &saved,
                      const std::string &checkpoint,
                      MPI_Comm           communicator)
    {
      std::string message;
      if (dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
        {
          std::istringstream lines(saved);
          for (std::string line; std::getline(lines, line) && message.empty();)
            {
              const auto first  = line.find('\t');
              const auto second = line.find('\t', first + 1);
              if (first == std::string::npos || second == std::string::npos)
                continue;
              const std::string parameter = line.substr(0, first);
              const std::string path =
                line.substr(first + 1, second - first - 1);
              const std::string fingerprint = line.substr(second + 1);
              const std::string now = current_fingerprint({path, parameter});
              if (now != fingerprint)
                message = "--resume: " + parameter + " `" + path + "' " +
                          (now == "missing" ? "is gone" : "has changed") +
                          " since the checkpoint `" + checkpoint +
                          "' was written (then " + fingerprint + ", now " +
                          now +
                          "). The run would not continue the one that wrote "
                          "it: restore the file, or start the run afresh "
                          "without --resume.";
            }
        }
      message = dealii::Utilities::MPI::broadcast(communicator, message, 0);
      require(message.empty(), message);
    }

    /** Complete checkpoints of @p directory, newest first (rank 0 looks). */
    std::vector<std::string>
    complete_checkpoints(const std::string &directory, MPI_Comm communicator)
    {
      std::string listing;
      if (dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
        {
          std::vector<std::string> names;
          const std::regex         pattern("checkpoint-[0-9]{9}\\.h5");
          std::error_code          error;
          for (const auto &entry :
               std::filesystem::directory_iterator(directory, error))
            if (std::regex_match(entry.path().filename().string(), pattern))
              names.push_back(entry.path().string());
          std::sort(names.rbegin(), names.rend());
          for (const auto &name : names)
            listing += name + '\n';
        }
      listing = dealii::Utilities::MPI::broadcast(communicator, listing, 0);
      std::vector<std::string> names;
      std::istringstream       lines(listing);
      for (std::string line; std::getline(lines, line);)
        names.push_back(line);
      return names;
    }
  } // namespace

  std::string
  Simulator::checkpoint_directory() const
  {
    return parameters.output_directory + "/checkpoints";
  }

  void
  Simulator::checkpoint_if_due()
  {
    // By step count, and at the last step, so that a longer End time can
    // continue the run: the same on every rank.
    int wanted =
      (parameters.checkpointing.periodic() && is_last_step()) ||
          (parameters.checkpointing.step_interval > 0 && state.step > 0 &&
           state.step % parameters.checkpointing.step_interval == 0)
        ? 1
        : 0;
    // Signals and clocks differ between the ranks: one rank's decides for
    // all, compared at the stability-check steps only, so that the other
    // steps cost no collective call.
    if (state.step % parameters.time_stepping.stability_check_interval == 0)
      {
        const int local = received_stop_signal() != 0        ? 2
                          : schedules.checkpoint_clock.due() ? 1
                                                             : 0;
        wanted          = std::max(wanted,
                          dealii::Utilities::MPI::max(local, mpi_communicator));
      }
    if (wanted == 0)
      return;
    const std::string file = write_checkpoint();
    if (wanted == 2)
      throw StoppedBySignal{dealii::Utilities::MPI::max(received_stop_signal(),
                                                        mpi_communicator),
                            state.step,
                            state.time,
                            file};
  }

  Simulator::ContinuedOutput
  Simulator::serialize(CheckpointArchive &archive)
  {
    const auto &layout = grain_assembly.layout();

    // d_n, v_(n-1/2) and f_n of every owned cell.
    std::vector<std::uint64_t> keys;
    std::vector<unsigned int>  slots;
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        {
          keys.push_back(layout.cell_key(s));
          slots.push_back(s);
        }
    archive.records(
      "cells",
      keys,
      saved_values_per_cell,
      [&](std::size_t row, double *saved) {
        for (AlignedDoubles *field : {&state.d, &state.v, &state.f})
          for (unsigned int c = 0; c < 3; ++c)
            for (unsigned int node = 0; node < 8; ++node)
              archive.transfer(*saved++,
                               (*field)[layout.offset(slots[row], c, node)]);
      });
    // The step's postprocessors read the neighbours' displacement, as after
    // ExplicitOperator::apply().
    if (!archive.saving())
      {
        layout.exchange_ghosts_start(state.d);
        layout.exchange_ghosts_finish(state.d);
      }

    // The law's history of every interface point: a face's one record is
    // written by the rank that counts it, and read by every rank that
    // evaluates it (a neighbour's shared face included).
    std::vector<std::pair<unsigned int, unsigned int>> faces;
    keys.clear();
    for (unsigned int b = 0; b < interface_set.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        if (archive.saving() ? interface_set.count_weight(b)[l] > 0
                             : interface_set.face(b, l).area > 0)
          {
            keys.push_back(interface_set.face(b, l).key);
            faces.emplace_back(b, l);
          }
    if (const unsigned int face_width = law->n_saved_values_per_face();
        face_width > 0)
      {
        archive.records("interfaces",
                        keys,
                        face_width,
                        [&](std::size_t row, double *saved) {
                          const auto [b, l] = faces[row];
                          if (archive.saving())
                            law->save_face_state(b, l, saved);
                          else
                            law->load_face_state(b, l, saved);
                        });
      }
    // The normal forces the step recorded for the history row that follows
    // the checkpoint: the resumed run's row reads them, as the
    // uninterrupted run's does, since the law's state is already advanced.
    bool restored_normal_forces = false;
    if (postprocessors.needs_interface_normal_forces())
      {
        // The same on every rank (a rank without faces records nothing but
        // has recorded); the maximum makes sure, since the records below are
        // written by all ranks together.
        unsigned int recorded = dealii::Utilities::MPI::max(
          state.normal_force_step == state.step ? 1u : 0u, mpi_communicator);
        archive.value("interface_normal_forces_recorded", recorded);
        if (recorded == 1)
          {
            AlignedDoubles forces =
              archive.saving()
                ? law->recorded_normal_forces()
                : AlignedDoubles(std::size_t(interface_set.n_batches()) *
                                   simd_width,
                                 0.);
            archive.records("interface_normal_forces",
                            keys,
                            1,
                            [&](std::size_t row, double *saved) {
                              const auto [b, l] = faces[row];
                              archive.transfer(
                                *saved,
                                forces[std::size_t(b) * simd_width + l]);
                            });
            if (!archive.saving())
              {
                law->restore_recorded_normal_forces(std::move(forces));
                restored_normal_forces = true;
              }
          }
      }
    std::vector<double> law_totals = law->rank_totals();
    archive.rank_sums("interface_law_totals", law_totals);
    if (!archive.saving() && !law_totals.empty())
      law->set_rank_totals(law_totals);
    archive.rank_sums("mass_damping", state.local_damping);
    loads.serialize(archive, layout);

    archive.value("time", state.time);
    archive.value("step", state.step);
    if (restored_normal_forces)
      state.normal_force_step = state.step;
    archive.value("time_step", state.dt);
    archive.value("reference_energy", state.reference_energy);
    schedules.output.serialize(archive, "next_output");
    schedules.history.serialize(archive, "next_history");
    ContinuedOutput continued;
    unsigned int    history_rows =
      archive.saving() ? static_cast<unsigned int>(run_output.history->n_rows())
                          : 0;
    archive.value("history_rows", history_rows);
    continued.history_rows = history_rows;
    archive.saved_state(run_output.summary_values);
    archive.saved_state(*law, "law");
    archive.saved_state(postprocessors);
    return continued;
  }

  std::string
  Simulator::write_checkpoint()
  {
    const std::string directory = checkpoint_directory();
    run_collectively(mpi_communicator, [&]() {
      // (A stop signal's checkpoint; periodic ones are refused up front.)
      require(!inserting,
              "No checkpoint written: with Interfaces/Insertion = extrinsic a "
              "checkpoint does not hold the inserted faces yet.");
      // The rows the checkpoint counts are in the file before it is.
      run_output.history->flush();
      if (dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
        {
          std::error_code error;
          std::filesystem::create_directories(directory, error);
          require(!error,
                  "Checkpointing: cannot create `" + directory +
                    "': " + error.message() + ".");
        }
    });
    const std::string file_name =
      directory + "/checkpoint-" +
      dealii::Utilities::int_to_string(state.step, 9) + ".h5";
    const auto write_start = std::chrono::steady_clock::now();
    {
      CheckpointWriter  writer(file_name, mpi_communicator);
      CheckpointArchive archive(writer);
      // What the run depends on beyond its state, for restore_checkpoint()
      // to compare. Rank 0's text is the checkpoint's; it alone reads the
      // files.
      std::string input_files =
        dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0
          ? input_fingerprints()
          : std::string();
      std::string grain_structure = grain_structure_fingerprint(grain_assembly);
      archive.value("parameters", parameters_text);
      archive.value("input_files", input_files);
      archive.value("grain_structure", grain_structure);
      serialize(archive);
      archive.commit();
    }

    // Only now that the new one is complete may the old ones go.
    if (dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        const auto names = complete_checkpoints(directory, MPI_COMM_SELF);
        for (std::size_t i = parameters.checkpointing.to_keep; i < names.size();
             ++i)
          std::filesystem::remove(names[i]);
      }
    schedules.last_checkpoint_step = state.step;
    schedules.checkpoint_clock.done();
    const auto written_at = std::chrono::steady_clock::now();
    if (dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        std::error_code error;
        const auto      bytes = std::filesystem::file_size(file_name, error);
        pcout << "\n  checkpoint " << file_name << ": " << std::fixed
              << std::setprecision(1) << (error ? 0. : bytes / 1048576.)
              << " MiB in " << std::setprecision(2)
              << std::chrono::duration<double>(written_at - write_start).count()
              << " s" << std::endl;
        std::cout.unsetf(std::ios_base::floatfield);
      }
    return file_name;
  }

  Simulator::ContinuedOutput
  Simulator::restore_checkpoint(const std::string &used_parameters)
  {
    require(!inserting,
            "--resume with Interfaces/Insertion = extrinsic: checkpoints do "
            "not hold the inserted faces yet; run from the beginning.");
    const auto names =
      complete_checkpoints(checkpoint_directory(), mpi_communicator);
    require(!names.empty(),
            "--resume: there is no complete checkpoint in `" +
              checkpoint_directory() +
              "'; run without --resume to start the run from the beginning.");
    const CheckpointReader reader(names.front(), mpi_communicator);
    CheckpointArchive      archive(reader);
    const SavedState      &saved = archive.run_values();

    const std::string changed =
      first_changed_entry(saved_entry(saved, "parameters"),
                          used_parameters,
                          entries_that_may_change);
    require(changed.empty(),
            "--resume: " + changed + " since the checkpoint `" + names.front() +
              "' was written; only End time, Time stepping/Maximum number of "
              "steps, Output/Progress interval and the Checkpointing entries "
              "may change.");
    check_input_files(saved_entry(saved, "input_files"),
                      names.front(),
                      mpi_communicator);
    require(saved_entry(saved, "grain_structure") ==
              grain_structure_fingerprint(grain_assembly),
            "--resume: the mesh or the grain structure differs from that of "
            "the checkpoint `" +
              names.front() +
              "' although the parameters and input files are the same (a "
              "build that makes them differently?): start the run afresh "
              "without --resume.");

    const ContinuedOutput continued = serialize(archive);

    schedules.last_checkpoint_step = state.step;
    pcout << "  resumed from " << names.front() << " (written on "
          << reader.writer_ranks() << " rank(s)) at step " << state.step
          << ", t = " << std::scientific << std::setprecision(4) << state.time
          << " s" << std::endl;
    std::cout.unsetf(std::ios_base::floatfield);
    return continued;
  }
} // namespace GrainFrac
