#include <deal.II/base/data_out_base.h>

#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>

#include <grainfrac/core/simulator.h>
#include <grainfrac/core/voigt.h>
#include <grainfrac/postprocess/solution_output.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace GrainFrac::Postprocessors
{
  namespace
  {
    /** DataOut with the names and vector ranges of its fields public. */
    class GrainDataOut : public dealii::DataOut<3>
    {
    public:
      using dealii::DataOut<3>::get_dataset_names;
      using dealii::DataOut<3>::get_nonscalar_data_ranges;
    };
  } // namespace

  void
  SolutionOutput::initialize(const Simulator &simulator)
  {
    series = std::make_unique<OutputSeries>(simulator.output_directory(),
                                            "solution",
                                            simulator.communicator(),
                                            simulator.output_format());
  }

  void
  SolutionOutput::save_state(SavedState &state) const
  {
    series->save_state(state);
  }

  void
  SolutionOutput::load_state(const SavedState &state)
  {
    series->load_state(state);
  }

  void
  SolutionOutput::write_output(const Simulator &simulator)
  {
    const MPI_Comm communicator = simulator.communicator();
    const auto    &layout       = simulator.dof_layout();
    const auto    &dofs         = simulator.dof_handler();
    const auto    &mesh         = simulator.mesh();

    dealii::LinearAlgebra::distributed::Vector<double> displacement(
      layout.locally_owned_dofs(), communicator);
    dealii::LinearAlgebra::distributed::Vector<double> velocity(
      layout.locally_owned_dofs(), communicator);
    layout.copy_to_dealii(simulator.displacement(), displacement);
    layout.copy_to_dealii(simulator.velocity(), velocity);

    const auto stresses =
      simulator.grains().cell_stresses(simulator.displacement());
    std::vector<dealii::Vector<float>> stress(
      6, dealii::Vector<float>(mesh.n_active_cells()));
    dealii::Vector<float> von_mises(mesh.n_active_cells()),
      material(mesh.n_active_cells()), grain(mesh.n_active_cells()),
      rank(mesh.n_active_cells());
    const float this_rank =
      dealii::Utilities::MPI::this_mpi_process(communicator);
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        {
          const auto        &cell  = layout.cell(s);
          const unsigned int i     = cell->active_cell_index();
          const auto        &sigma = stresses[s];
          for (unsigned int c = 0; c < 6; ++c)
            stress[c][i] = sigma[voigt_pairs[c][0]][voigt_pairs[c][1]];
          von_mises[i] =
            std::sqrt(1.5 * dealii::scalar_product(dealii::deviator(sigma),
                                                   dealii::deviator(sigma)));
          material[i] = cell->material_id();
          grain[i]    = simulator.grain_map().grain_id(cell);
          rank[i]     = this_rank;
        }

    // The largest damage of each owned cell's faces (laws with damage).
    const auto &interfaces = simulator.interfaces();
    const auto &law        = simulator.interface_law();
    const auto  damage     = law.face_damage(interfaces);
    // A law with damage provides face_damage() (interface_law.h).
    const bool            show_damage = law.has_damage() && !damage.empty();
    dealii::Vector<float> cell_damage(mesh.n_active_cells());
    if (show_damage)
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          {
            const auto &face = interfaces.face(b, l);
            if (face.area == 0)
              continue;
            for (const unsigned int slot : {face.minus_slot, face.plus_slot})
              if (!layout.is_ghost(slot))
                {
                  float &value =
                    cell_damage[layout.cell(slot)->active_cell_index()];
                  value =
                    std::max<float>(value,
                                    damage[std::size_t(b) * simd_width + l]);
                }
          }

    GrainDataOut data_out;
    data_out.attach_dof_handler(dofs);
    const std::vector<
      dealii::DataComponentInterpretation::DataComponentInterpretation>
      vector_field(
        3, dealii::DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(displacement,
                             std::vector<std::string>(3, "displacement"),
                             dealii::DataOut<3>::type_dof_data,
                             vector_field);
    data_out.add_data_vector(velocity,
                             std::vector<std::string>(3, "velocity"),
                             dealii::DataOut<3>::type_dof_data,
                             vector_field);
    for (unsigned int c = 0; c < 6; ++c)
      data_out.add_data_vector(stress[c],
                               std::string("stress_") + voigt_names[c],
                               dealii::DataOut<3>::type_cell_data);
    data_out.add_data_vector(von_mises,
                             "von_mises_stress",
                             dealii::DataOut<3>::type_cell_data);
    if (show_damage)
      data_out.add_data_vector(cell_damage,
                               "max_interface_damage",
                               dealii::DataOut<3>::type_cell_data);
    data_out.add_data_vector(material,
                             "material_id",
                             dealii::DataOut<3>::type_cell_data);
    data_out.add_data_vector(grain,
                             "grain_id",
                             dealii::DataOut<3>::type_cell_data);
    data_out.add_data_vector(rank,
                             "mpi_rank",
                             dealii::DataOut<3>::type_cell_data);
    data_out.build_patches();
    // A .vtu piece per rank.
    series->write(data_out.get_patches(),
                  data_out.get_dataset_names(),
                  data_out.get_nonscalar_data_ranges(),
                  simulator.time(),
                  simulator.step(),
                  0);
  }
} // namespace GrainFrac::Postprocessors
