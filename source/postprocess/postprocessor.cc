#include <deal.II/base/mpi.h>

#include <grainfrac/core/error.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/core/gauss_points.h>
#include <grainfrac/core/trilinear_geometry.h>
#include <grainfrac/postprocess/postprocessor.h>
#include <grainfrac/simulator/simulator_access.h>

#include <algorithm>
#include <limits>

namespace GrainFrac
{
  namespace Postprocessors
  {
    void
    Postprocessor::initialize(const SimulatorAccess &)
    {
    }

    void
    Postprocessor::interfaces_changed(const SimulatorAccess &)
    {
    }

    void
    require_interfaces_from_the_start(const SimulatorAccess &simulator,
                                      const std::string     &name)
    {
      require(!simulator.inserts_interfaces(),
              "Postprocess/" + name +
                " does not follow interfaces inserted during the run yet "
                "(Interfaces/Insertion = extrinsic); remove it from the List "
                "of postprocessors, or use Insertion = intrinsic.");
    }

    void
    Postprocessor::evaluate(const SimulatorAccess &, HistoryColumns &)
    {
    }

    void
    Postprocessor::write_output(const SimulatorAccess &)
    {
    }

    void
    Postprocessor::finish(const SimulatorAccess &)
    {
    }

    bool
    Postprocessor::writes_output() const
    {
      return false;
    }

    bool
    Postprocessor::needs_interface_normal_forces() const
    {
      return false;
    }

    std::pair<dealii::Point<3>, dealii::Point<3>>
    mesh_bounds(const SimulatorAccess &simulator)
    {
      // The largest coordinate and the largest negated one, in one
      // reduction.
      std::vector<double> local(6, -std::numeric_limits<double>::max()),
        global(6);
      for (const auto &cell : simulator.mesh().active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int v : cell->vertex_indices())
            for (unsigned int d = 0; d < 3; ++d)
              {
                local[d]     = std::max(local[d], cell->vertex(v)[d]);
                local[3 + d] = std::max(local[3 + d], -cell->vertex(v)[d]);
              }
      dealii::Utilities::MPI::max(local, simulator.communicator(), global);
      return {dealii::Point<3>(-global[3], -global[4], -global[5]),
              dealii::Point<3>(global[0], global[1], global[2])};
    }

    std::vector<double>
    broken_area_by_group(const SimulatorAccess  &simulator,
                         const std::vector<int> &face_group,
                         const unsigned int      n_groups,
                         const unsigned int      projection_axis)
    {
      const auto           &interfaces = simulator.interfaces();
      const auto           &law        = simulator.interface_law();
      std::vector<ExactSum> local(n_groups);
      if (law.has_damage())
        for (std::size_t i = 0; i < face_group.size(); ++i)
          if (face_group[i] >= 0)
            {
              const unsigned int b = i / simd_width, l = i % simd_width;
              for (unsigned int q = 0; q < InterfaceSet::points_per_face; ++q)
                {
                  const auto point = law.point_state(b, q, l);
                  // Failure mode 3 marks an initial crack.
                  if (point.damage < 1 || point.failure_mode == 3)
                    continue;
                  double area = interfaces.jxw(b, q)[l];
                  if (projection_axis < 3)
                    area *= std::abs(
                      interfaces.normal(b,
                                        q)[projection_axis * simd_width + l]);
                  local[face_group[i]] += area;
                }
            }
      return sums_over_ranks(local, simulator.communicator());
    }

    std::array<double, 3>
    mesh_extent(const SimulatorAccess &simulator)
    {
      const auto [lower, upper] = mesh_bounds(simulator);
      return {{upper[0] - lower[0], upper[1] - lower[1], upper[2] - lower[2]}};
    }

    double
    loaded_area(const SimulatorAccess &simulator,
                const unsigned int     load,
                const unsigned int     axis)
    {
      const auto &ids = simulator.boundary_conditions().boundary_ids(load);
      ExactSum    area;
      for (const auto &cell : simulator.mesh().active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                ids.count(cell->face(f)->boundary_id()) == 1)
              {
                TrilinearGeometry::FaceVertices x;
                for (unsigned int v = 0; v < 4; ++v)
                  x[v] = cell->face(f)->vertex(v);
                // The area vector's component along the axis, integrated
                // with 2x2 Gauss points over the bilinear face.
                double projected = 0;
                for (const double s : {GaussPoints::low, GaussPoints::high})
                  for (const double t : {GaussPoints::low, GaussPoints::high})
                    projected +=
                      0.25 * TrilinearGeometry::face_area_vector(x, s, t)[axis];
                area.add(std::abs(projected));
              }
      return sum_over_ranks(area, simulator.communicator());
    }

    CrackCounts
    crack_counts(const SimulatorAccess &simulator)
    {
      const auto counts =
        simulator.interface_law().damage_statistics(simulator.interfaces());
      const std::vector<double> local = {counts.tensile_cracks,
                                         counts.shear_cracks};
      std::vector<double>       global(2);
      dealii::Utilities::MPI::sum(local, simulator.communicator(), global);
      return {global[0], global[1]};
    }

    unsigned int
    active_load_index(const SimulatorAccess &simulator,
                      const std::string     &name,
                      const std::string     &entry)
    {
      const auto names = simulator.boundary_conditions().load_names();
      const auto found = std::find(names.begin(), names.end(), name);
      require(found != names.end(),
              entry + ": `" + name + "' is not one of the active loads.");
      return found - names.begin();
    }

    std::vector<std::string>
    Postprocessor::unreached_results(const SimulatorAccess &) const
    {
      return {};
    }

    SummaryKind
    Postprocessor::summary_kind(const std::string &) const
    {
      return SummaryKind::final;
    }
  } // namespace Postprocessors
} // namespace GrainFrac
