#include <deal.II/base/geometry_info.h>

#include <deal.II/fe/fe.h>

#include <grainfrac/core/cell_key.h>
#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/error.h>

namespace GrainFrac
{
  void
  DofLayout::reinit(const dealii::DoFHandler<3>     &dof_handler,
                    const std::vector<unsigned int> &category_of_cell,
                    const unsigned int               n_categories)
  {
    const auto &fe = dof_handler.get_fe();
    require(fe.n_dofs_per_cell() == dofs_per_cell && fe.n_components() == 3,
            "DofLayout needs the vector FE_DGQ(1) element.");

    // Where each local DoF of deal.II's element sits in our (component,
    // vertex) order: match the base element's support points to the cell
    // vertices rather than relying on a numbering convention.
    std::array<unsigned int, dofs_per_cell> layout_index_of_fe_dof;
    for (unsigned int j = 0; j < dofs_per_cell; ++j)
      {
        const auto [component, base_index] = fe.system_to_component_index(j);
        const auto &base_points =
          fe.base_element(fe.system_to_base_index(j).first.first)
            .get_unit_support_points();
        unsigned int vertex = nodes_per_cell;
        for (unsigned int v = 0; v < nodes_per_cell; ++v)
          if (base_points[base_index].distance(
                dealii::GeometryInfo<3>::unit_cell_vertex(v)) < 1e-12)
            vertex = v;
        require(vertex < nodes_per_cell,
                "DofLayout: element support points are not the vertices.");
        layout_index_of_fe_dof[j] = component * nodes_per_cell + vertex;
      }

    end_iterator = dof_handler.end();
    slot_cells.clear();
    slot_of_active_cell.assign(dof_handler.get_triangulation().n_active_cells(),
                               invalid_slot);
    category_batches.assign(n_categories, {0, 0});

    const auto pad_to_batch = [this]() {
      while (slot_cells.size() % simd_width != 0)
        slot_cells.push_back(end_iterator);
    };

    for (unsigned int category = 0; category < n_categories; ++category)
      {
        category_batches[category].first = slot_cells.size() / simd_width;
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (cell->is_locally_owned() &&
              category_of_cell[cell->active_cell_index()] == category)
            {
              slot_of_active_cell[cell->active_cell_index()] =
                slot_cells.size();
              slot_cells.push_back(cell);
            }
        pad_to_batch();
        category_batches[category].second = slot_cells.size() / simd_width;
      }
    owned_slot_count = slot_cells.size();

    // Ghost cells that share a face with an owned cell: the interface layer
    // needs their displacement.
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int f : cell->face_indices())
          if (!cell->at_boundary(f))
            {
              require(!cell->neighbor_is_coarser(f) &&
                        !cell->neighbor(f)->has_children(),
                      "GrainFrac needs a conforming mesh (no hanging nodes).");
              const auto neighbor = cell->neighbor(f);
              if (neighbor->is_ghost() &&
                  slot_of_active_cell[neighbor->active_cell_index()] ==
                    invalid_slot)
                {
                  slot_of_active_cell[neighbor->active_cell_index()] =
                    slot_cells.size();
                  slot_cells.push_back(neighbor);
                }
            }
    pad_to_batch();

    slot_dof_indices.assign(std::size_t(slot_cells.size()) * dofs_per_cell,
                            dealii::numbers::invalid_dof_index);
    std::vector<dealii::types::global_dof_index> cell_dofs(dofs_per_cell);
    for (unsigned int s = 0; s < slot_cells.size(); ++s)
      if (!is_padding(s))
        {
          slot_cells[s]->get_dof_indices(cell_dofs);
          for (unsigned int j = 0; j < dofs_per_cell; ++j)
            slot_dof_indices[std::size_t(s) * dofs_per_cell +
                             layout_index_of_fe_dof[j]] = cell_dofs[j];
        }

    slot_keys.assign(slot_cells.size(), 0);
    for (unsigned int s = 0; s < slot_cells.size(); ++s)
      if (!is_padding(s))
        slot_keys[s] = partition_independent_key(slot_cells[s]);

    owned_dofs = dof_handler.locally_owned_dofs();

    // The exchange buffer holds the owned DoFs and, as ghosts, the DoFs of
    // the ghost slots only (not the whole ghost layer deal.II keeps).
    dealii::IndexSet ghost_dofs(dof_handler.n_dofs());
    for (unsigned int s = owned_slot_count; s < slot_cells.size(); ++s)
      if (!is_padding(s))
        for (unsigned int i = 0; i < dofs_per_cell; ++i)
          ghost_dofs.add_index(
            slot_dof_indices[std::size_t(s) * dofs_per_cell + i]);
    ghost_dofs.compress();
    exchange_buffer.reinit(owned_dofs,
                           ghost_dofs,
                           dof_handler.get_triangulation().get_communicator());

    send_map.clear();
    receive_map.clear();
    const auto &partitioner = *exchange_buffer.get_partitioner();
    if (dealii::Utilities::MPI::n_mpi_processes(
          dof_handler.get_triangulation().get_communicator()) > 1)
      {
        // Owned cells with a ghost neighbour send their values; sending all
        // owned values would be correct too, but costs a full copy per step.
        for (unsigned int s = 0; s < owned_slot_count; ++s)
          if (!is_padding(s))
            {
              bool on_partition_boundary = false;
              for (const unsigned int f : slot_cells[s]->face_indices())
                if (!slot_cells[s]->at_boundary(f) &&
                    slot_cells[s]->neighbor(f)->is_ghost())
                  on_partition_boundary = true;
              if (on_partition_boundary)
                for (unsigned int c = 0; c < n_components; ++c)
                  for (unsigned int n = 0; n < nodes_per_cell; ++n)
                    send_map.emplace_back(offset(s, c, n),
                                          partitioner.global_to_local(
                                            dof_index(s, c, n)));
            }
        for (unsigned int s = owned_slot_count; s < slot_cells.size(); ++s)
          if (!is_padding(s))
            for (unsigned int c = 0; c < n_components; ++c)
              for (unsigned int n = 0; n < nodes_per_cell; ++n)
                receive_map.emplace_back(offset(s, c, n),
                                         partitioner.global_to_local(
                                           dof_index(s, c, n)));
      }
  }

  void
  DofLayout::copy_to_dealii(
    const AlignedDoubles                               &values,
    dealii::LinearAlgebra::distributed::Vector<double> &target) const
  {
    for (unsigned int s = 0; s < owned_slot_count; ++s)
      if (!is_padding(s))
        for (unsigned int c = 0; c < n_components; ++c)
          for (unsigned int n = 0; n < nodes_per_cell; ++n)
            target(dof_index(s, c, n)) = values[offset(s, c, n)];
  }

  void
  DofLayout::copy_from_dealii(
    const dealii::LinearAlgebra::distributed::Vector<double> &source,
    AlignedDoubles                                           &values) const
  {
    for (unsigned int s = 0; s < owned_slot_count; ++s)
      if (!is_padding(s))
        for (unsigned int c = 0; c < n_components; ++c)
          for (unsigned int n = 0; n < nodes_per_cell; ++n)
            values[offset(s, c, n)] = source(dof_index(s, c, n));
  }

  void
  DofLayout::exchange_ghosts_start(const AlignedDoubles &values) const
  {
    if (!has_ghosts())
      return;
    for (const auto &[layout_index, buffer_index] : send_map)
      exchange_buffer.local_element(buffer_index) = values[layout_index];
    exchange_buffer.update_ghost_values_start();
  }

  void
  DofLayout::exchange_ghosts_finish(AlignedDoubles &values) const
  {
    if (!has_ghosts())
      return;
    exchange_buffer.update_ghost_values_finish();
    for (const auto &[layout_index, buffer_index] : receive_map)
      values[layout_index] = exchange_buffer.local_element(buffer_index);
  }
} // namespace GrainFrac
