#include <deal.II/base/geometry_info.h>

#include <deal.II/fe/fe.h>

#include <grainfrac/core/cell_key.h>
#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/error.h>

#include <algorithm>
#include <map>
#include <set>

namespace GrainFrac
{
  void
  DofLayout::reinit(const dealii::DoFHandler<3>     &dof_handler,
                    const std::vector<unsigned int> &category_of_cell,
                    const unsigned int               n_categories,
                    const SharesNodes               &shares_nodes)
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
    // Ghost cells that meet an owned cell at a vertex and share the node
    // there: the tied node's force needs theirs. Each owned cell remembers
    // the ranks that hold such a cell as a ghost, so that it is sent there.
    std::map<unsigned int, std::set<unsigned int>> vertex_ranks_of_slot;
    if (shares_nodes)
      {
        std::vector<CellIterator>                          local_cells;
        std::vector<std::pair<unsigned int, unsigned int>> vertex_and_cell;
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (cell->is_locally_owned() || cell->is_ghost())
            {
              for (const unsigned int v : cell->vertex_indices())
                vertex_and_cell.emplace_back(cell->vertex_index(v),
                                             local_cells.size());
              local_cells.push_back(cell);
            }
        std::sort(vertex_and_cell.begin(), vertex_and_cell.end());
        for (std::size_t first = 0; first < vertex_and_cell.size();)
          {
            std::size_t end = first + 1;
            while (end < vertex_and_cell.size() &&
                   vertex_and_cell[end].first == vertex_and_cell[first].first)
              ++end;
            for (std::size_t a = first; a < end; ++a)
              for (std::size_t b = first; b < end; ++b)
                {
                  const auto &owned = local_cells[vertex_and_cell[a].second];
                  const auto &ghost = local_cells[vertex_and_cell[b].second];
                  if (!owned->is_locally_owned() || !ghost->is_ghost() ||
                      !shares_nodes(owned, ghost))
                    continue;
                  if (slot_of_active_cell[ghost->active_cell_index()] ==
                      invalid_slot)
                    {
                      slot_of_active_cell[ghost->active_cell_index()] =
                        slot_cells.size();
                      slot_cells.push_back(ghost);
                    }
                  vertex_ranks_of_slot
                    [slot_of_active_cell[owned->active_cell_index()]]
                      .insert(ghost->subdomain_id());
                }
            first = end;
          }
      }
    pad_to_batch();

    // deal.II numbers the DoFs of a discontinuous element cell by cell, in
    // the element's order: a cell's DoFs are its first one plus the local
    // index, and one index per slot is enough (8 bytes instead of 192). A
    // DoF handler numbered otherwise gets the full table.
    for (unsigned int j = 0; j < dofs_per_cell; ++j)
      fe_dof_of_layout_index[layout_index_of_fe_dof[j]] = j;
    slot_first_dof.assign(slot_cells.size(),
                          dealii::numbers::invalid_dof_index);
    slot_dof_indices.clear();
    std::vector<dealii::types::global_dof_index> cell_dofs(dofs_per_cell);
    bool                                         contiguous = true;
    for (unsigned int s = 0; s < slot_cells.size() && contiguous; ++s)
      if (!is_padding(s))
        {
          slot_cells[s]->get_dof_indices(cell_dofs);
          slot_first_dof[s] = cell_dofs[0];
          for (unsigned int j = 0; j < dofs_per_cell; ++j)
            contiguous = contiguous && cell_dofs[j] == cell_dofs[0] + j;
        }
    if (!contiguous)
      {
        slot_dof_indices.assign(std::size_t(slot_cells.size()) * dofs_per_cell,
                                dealii::numbers::invalid_dof_index);
        for (unsigned int s = 0; s < slot_cells.size(); ++s)
          if (!is_padding(s))
            {
              slot_cells[s]->get_dof_indices(cell_dofs);
              for (unsigned int j = 0; j < dofs_per_cell; ++j)
                slot_dof_indices[std::size_t(s) * dofs_per_cell +
                                 layout_index_of_fe_dof[j]] = cell_dofs[j];
            }
      }

    slot_keys.assign(slot_cells.size(), 0);
    for (unsigned int s = 0; s < slot_cells.size(); ++s)
      if (!is_padding(s))
        slot_keys[s] = partition_independent_key(slot_cells[s]);

    owned_dofs   = dof_handler.locally_owned_dofs();
    communicator = dof_handler.get_triangulation().get_communicator();
    exchanges.clear();
    if (dealii::Utilities::MPI::n_mpi_processes(communicator) == 1)
      return;

    // One message per neighbouring rank each way: the owned cells that share
    // a face (or a tied node) with a cell of that rank, and the ghost cells
    // it owns, both in
    // the order of their keys, so that sender and receiver agree on it. The
    // buffers hold the partition boundary only.
    std::map<unsigned int, std::vector<std::pair<std::uint64_t, unsigned int>>>
      to_send, to_receive;
    for (unsigned int s = 0; s < owned_slot_count; ++s)
      if (!is_padding(s))
        {
          std::set<unsigned int> ranks;
          for (const unsigned int f : slot_cells[s]->face_indices())
            if (!slot_cells[s]->at_boundary(f) &&
                slot_cells[s]->neighbor(f)->is_ghost())
              ranks.insert(slot_cells[s]->neighbor(f)->subdomain_id());
          if (const auto found = vertex_ranks_of_slot.find(s);
              found != vertex_ranks_of_slot.end())
            ranks.insert(found->second.begin(), found->second.end());
          for (const unsigned int rank : ranks)
            to_send[rank].emplace_back(slot_keys[s], s);
        }
    for (unsigned int s = owned_slot_count; s < slot_cells.size(); ++s)
      if (!is_padding(s))
        to_receive[slot_cells[s]->subdomain_id()].emplace_back(slot_keys[s], s);
    std::set<unsigned int> neighbours;
    for (const auto &entry : to_send)
      neighbours.insert(entry.first);
    for (const auto &entry : to_receive)
      neighbours.insert(entry.first);
    for (const unsigned int rank : neighbours)
      {
        Exchange exchange;
        exchange.rank = rank;
        for (auto *list : {&to_send[rank], &to_receive[rank]})
          std::sort(list->begin(), list->end());
        for (const auto &[key, slot] : to_send[rank])
          exchange.send_slots.push_back(slot);
        for (const auto &[key, slot] : to_receive[rank])
          exchange.receive_slots.push_back(slot);
        exchange.send_values.resize(exchange.send_slots.size() * dofs_per_cell);
        exchange.receive_values.resize(exchange.receive_slots.size() *
                                       dofs_per_cell);
        exchanges.push_back(std::move(exchange));
      }
    requests.resize(2 * exchanges.size());

    // The batches of the cells sent, as ranges of consecutive batches.
    std::vector<unsigned int> batches_sent;
    for (const auto &exchange : exchanges)
      for (const unsigned int slot : exchange.send_slots)
        batches_sent.push_back(slot / simd_width);
    std::sort(batches_sent.begin(), batches_sent.end());
    sent_batches.clear();
    for (const unsigned int b : batches_sent)
      if (!sent_batches.empty() && b < sent_batches.back().second)
        continue;
      else if (!sent_batches.empty() && b == sent_batches.back().second)
        ++sent_batches.back().second;
      else
        sent_batches.emplace_back(b, b + 1);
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

  std::size_t
  DofLayout::n_values_sent() const
  {
    std::size_t n = 0;
    for (const auto &exchange : exchanges)
      n += exchange.send_values.size();
    return n;
  }

  void
  DofLayout::exchange_ghosts_start(const AlignedDoubles &values) const
  {
    // A fixed tag: a rank has one exchange in flight at a time.
    constexpr int tag = 1107;
    for (std::size_t e = 0; e < exchanges.size(); ++e)
      {
        auto &exchange = exchanges[e];
        MPI_Irecv(exchange.receive_values.data(),
                  exchange.receive_values.size(),
                  MPI_DOUBLE,
                  exchange.rank,
                  tag,
                  communicator,
                  &requests[2 * e]);
        double *packed = exchange.send_values.data();
        for (const unsigned int slot : exchange.send_slots)
          for (unsigned int c = 0; c < n_components; ++c)
            for (unsigned int n = 0; n < nodes_per_cell; ++n)
              *packed++ = values[offset(slot, c, n)];
        MPI_Isend(exchange.send_values.data(),
                  exchange.send_values.size(),
                  MPI_DOUBLE,
                  exchange.rank,
                  tag,
                  communicator,
                  &requests[2 * e + 1]);
      }
  }

  void
  DofLayout::exchange_ghosts_finish(AlignedDoubles &values) const
  {
    if (exchanges.empty())
      return;
    MPI_Waitall(requests.size(), requests.data(), MPI_STATUSES_IGNORE);
    for (const auto &exchange : exchanges)
      {
        const double *packed = exchange.receive_values.data();
        for (const unsigned int slot : exchange.receive_slots)
          for (unsigned int c = 0; c < n_components; ++c)
            for (unsigned int n = 0; n < nodes_per_cell; ++n)
              values[offset(slot, c, n)] = *packed++;
      }
  }
} // namespace GrainFrac
