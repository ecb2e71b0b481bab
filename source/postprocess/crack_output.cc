#include <deal.II/base/data_out_base.h>
#include <deal.II/base/geometry_info.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/grid/reference_cell.h>

#include <grainfrac/interfaces/interface_kernel.h>
#include <grainfrac/postprocess/crack_output.h>
#include <grainfrac/simulator/simulator_access.h>

#include <cmath>
#include <fstream>
#include <tuple>

namespace GrainFrac::Postprocessors
{
  namespace
  {
    // Components of the patch data, in this order.
    enum CrackField : unsigned int
    {
      damage_field = 0,
      mode_field,
      normal_opening_field,
      shear_opening_field,
      strength_field,
      type_field,
      opening_x,
      displacement_x = opening_x + 3,
      n_crack_fields = displacement_x + 3
    };
  } // namespace

  void
  CrackOutput::initialize(const SimulatorAccess &simulator)
  {
    if (simulator.interface_law().has_damage())
      open_series(simulator.output_directory(),
                  "cracks",
                  simulator.communicator(),
                  simulator.output_format());
  }

  void
  CrackOutput::write_output(const SimulatorAccess &simulator)
  {
    if (!series)
      return;
    constexpr unsigned int W          = simd_width;
    constexpr unsigned int P          = InterfaceSet::points_per_face;
    const auto            &interfaces = simulator.interfaces();
    const auto            &law        = simulator.interface_law();
    const auto            &layout     = simulator.dof_layout();
    const auto            &u          = simulator.displacement();
    const auto             damage     = law.face_damage(interfaces);
    // Extrinsic insertion: when each face became an interface (s).
    const bool inserted = simulator.inserts_interfaces();

    // Openings at the integration points, from the same kinematics the
    // law sees.
    std::vector<float> normal_opening(std::size_t(interfaces.n_batches()) * P *
                                      W),
      shear_opening(normal_opening.size());
    InterfaceKernel::visit_points(
      interfaces,
      u,
      [&](const unsigned int                      batch,
          const unsigned int                      q,
          const InterfaceKernel::PointKinematics &point) {
        const VectorizedDouble normal =
          InterfaceKernel::normal_opening(point.jump, point.normal);
        VectorizedDouble shear[3];
        InterfaceKernel::shear_jump(point.jump, point.normal, normal, shear);
        const VectorizedDouble shear2 =
          shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2];
        for (unsigned int l = 0; l < W; ++l)
          {
            const std::size_t i = (std::size_t(batch) * P + q) * W + l;
            normal_opening[i]   = normal[l];
            shear_opening[i]    = std::sqrt(shear2[l]);
          }
      });

    std::vector<dealii::DataOutBase::Patch<2, 3>> patches;
    for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
      for (unsigned int l = 0; l < W; ++l)
        {
          if (interfaces.count_weight(b)[l] == 0 ||
              damage[std::size_t(b) * W + l] <= 0)
            continue;
          const auto                      &face = interfaces.face(b, l);
          const auto                      &cell = layout.cell(face.minus_slot);
          dealii::DataOutBase::Patch<2, 3> patch;
          patch.n_subdivisions = 1;
          patch.reference_cell = dealii::ReferenceCells::Quadrilateral;
          patch.patch_index    = patches.size();
          patch.data.reinit(n_crack_fields + (inserted ? 1 : 0), 4);
          for (unsigned int v = 0; v < 4; ++v)
            {
              // Vertex v of the face is next to integration point q = v.
              patch.vertices[v] =
                cell->vertex(dealii::GeometryInfo<3>::face_to_cell_vertices(
                  face.minus_face_no, v));
              const auto        point_state = law.point_state(b, v, l);
              const std::size_t i           = (std::size_t(b) * P + v) * W + l;
              patch.data(damage_field, v)   = point_state.damage;
              patch.data(mode_field, v)     = point_state.failure_mode;
              patch.data(normal_opening_field, v) = normal_opening[i];
              patch.data(shear_opening_field, v)  = shear_opening[i];
              patch.data(strength_field, v) =
                interfaces.properties().strength_factor(b, v, l);
              patch.data(type_field, v) = interfaces.properties().type(b, l);
              if (inserted)
                patch.data(n_crack_fields, v) =
                  simulator.insertion_time(face.key);
              const std::uint32_t minus =
                                    interfaces.minus_offsets(b)[v * W + l],
                                  plus = interfaces.plus_offsets(b)[v * W + l];
              for (unsigned int c = 0; c < 3; ++c)
                {
                  const double u_minus =
                                 u[minus + c * DofLayout::component_stride],
                               u_plus =
                                 u[plus + c * DofLayout::component_stride];
                  patch.data(opening_x + c, v)      = u_plus - u_minus;
                  patch.data(displacement_x + c, v) = 0.5 * (u_plus + u_minus);
                }
            }
          patches.push_back(std::move(patch));
        }

    std::vector<std::string> names = {"damage",
                                      "failure_mode",
                                      "normal_opening",
                                      "shear_opening",
                                      "strength_factor",
                                      "interface_type",
                                      "opening",
                                      "opening",
                                      "opening",
                                      "displacement",
                                      "displacement",
                                      "displacement"};
    if (inserted)
      names.emplace_back("insertion_time");
    const std::vector<std::tuple<
      unsigned int,
      unsigned int,
      std::string,
      dealii::DataComponentInterpretation::DataComponentInterpretation>>
      vectors = {
        {opening_x,
         opening_x + 2,
         "opening",
         dealii::DataComponentInterpretation::component_is_part_of_vector},
        {displacement_x,
         displacement_x + 2,
         "displacement",
         dealii::DataComponentInterpretation::component_is_part_of_vector}};

    // Times without a damaged interface anywhere have no record.
    if (dealii::Utilities::MPI::sum(patches.size(), simulator.communicator()) ==
        0)
      return;
    // One .vtu that all ranks write together (deal.II's MPI-IO writer,
    // which leaves out the pieces of ranks without cracks).
    series->write(std::move(patches),
                  names,
                  vectors,
                  simulator.time(),
                  simulator.step(),
                  1);
  }
} // namespace GrainFrac::Postprocessors
