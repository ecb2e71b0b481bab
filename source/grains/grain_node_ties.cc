#include <deal.II/base/mpi.h>

#include <grainfrac/core/error.h>
#include <grainfrac/grains/grain_node_ties.h>

#include <algorithm>
#include <iterator>
#include <tuple>
#include <unordered_map>

namespace GrainFrac
{
  std::pair<unsigned int, unsigned int>
  GrainNodeTies::slot_and_node(const std::size_t offset)
  {
    const std::size_t batch     = offset / DofLayout::dofs_per_batch;
    const std::size_t remainder = offset % DofLayout::dofs_per_batch;
    return {unsigned(batch * simd_width + remainder % simd_width),
            unsigned((remainder / simd_width) % DofLayout::nodes_per_cell)};
  }

  void
  GrainNodeTies::reinit(const DofLayout &layout,
                        const GrainMap  &grains,
                        const Scope      scope)
  {
    this->layout = &layout;
    group_start.clear();
    member_offsets.clear();
    prescribed_components.clear();
    owned_end =
      std::size_t(layout.n_owned_batches()) * DofLayout::dofs_per_batch;
    bool           shares       = false;
    const MPI_Comm communicator = layout.get_communicator();
    require(dealii::Utilities::MPI::max(double(layout.vector_size()),
                                        communicator) < 4294967296.,
            "GrainNodeTies: more than 2^32 nodal values on one rank; run on "
            "more ranks.");
    if (grains.ties_nodes() || scope == Scope::specimen)
      {
        // (grain, vertex, cell key, node, offset) of every node copy.
        using Copy = std::tuple<std::uint64_t,
                                unsigned int,
                                std::uint64_t,
                                unsigned int,
                                std::uint32_t>;
        std::vector<Copy> copies;
        copies.reserve(std::size_t(layout.n_slots()) * 8);
        for (unsigned int s = 0; s < layout.n_slots(); ++s)
          if (!layout.is_padding(s))
            {
              const auto &cell = layout.cell(s);
              for (unsigned int n = 0; n < DofLayout::nodes_per_cell; ++n)
                copies.emplace_back(scope == Scope::specimen
                                      ? std::uint64_t(0)
                                      : grains.grain_id(cell),
                                    cell->vertex_index(n),
                                    layout.cell_key(s),
                                    n,
                                    layout.offset(s, 0, n));
            }
        std::sort(copies.begin(), copies.end());

        group_start.push_back(0);
        for (std::size_t first = 0; first < copies.size();)
          {
            std::size_t end   = first + 1;
            const auto  grain = std::get<0>(copies[first]);
            const auto  node  = std::get<1>(copies[first]);
            while (end < copies.size() && std::get<0>(copies[end]) == grain &&
                   std::get<1>(copies[end]) == node)
              ++end;
            bool any_owned = false, any_ghost = false;
            for (std::size_t i = first; i < end; ++i)
              (std::get<4>(copies[i]) < owned_end ? any_owned : any_ghost) =
                true;
            if (end - first > 1 && any_owned)
              {
                for (std::size_t i = first; i < end; ++i)
                  member_offsets.push_back(std::get<4>(copies[i]));
                group_start.push_back(member_offsets.size());
                shares = shares || any_ghost;
              }
            first = end;
          }
        // Groups in the order of their first copy in memory rather than of
        // their grains (scattered over the specimen): the sum pass then
        // walks the nodal arrays nearly in order. Each group is summed on
        // its own, so the order of the groups changes no result.
        std::vector<std::pair<std::uint32_t, unsigned int>> order;
        for (unsigned int g = 0; g + 1 < group_start.size(); ++g)
          order.emplace_back(
            *std::min_element(member_offsets.begin() + group_start[g],
                              member_offsets.begin() + group_start[g + 1]),
            g);
        std::sort(order.begin(), order.end());
        std::vector<std::uint32_t> sorted_start = {0}, sorted_members;
        sorted_members.reserve(member_offsets.size());
        for (const auto &entry : order)
          {
            sorted_members.insert(sorted_members.end(),
                                  member_offsets.begin() +
                                    group_start[entry.second],
                                  member_offsets.begin() +
                                    group_start[entry.second + 1]);
            sorted_start.push_back(sorted_members.size());
          }
        group_start.swap(sorted_start);
        member_offsets.swap(sorted_members);
        if (group_start.size() == 1)
          group_start.clear();
      }
    index_groups();
    any_rank_ties =
      dealii::Utilities::MPI::max(n_groups() > 0 ? 1 : 0, communicator) > 0;
    any_rank_shares =
      dealii::Utilities::MPI::max(shares ? 1 : 0, communicator) > 0;
  }

  void
  GrainNodeTies::index_groups()
  {
    group_of_copy.assign(std::size_t(layout->n_slots()) *
                           DofLayout::nodes_per_cell,
                         no_group);
    for (unsigned int g = 0; g < n_groups(); ++g)
      for (std::uint32_t m = group_start[g]; m < group_start[g + 1]; ++m)
        {
          const auto [slot, node] = slot_and_node(member_offsets[m]);
          group_of_copy[std::size_t(slot) * DofLayout::nodes_per_cell + node] =
            g;
        }
  }

  namespace
  {
    /** Find of a union-find over indices, with path halving. */
    unsigned int
    root_of(std::vector<unsigned int> &parent, unsigned int i)
    {
      while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
      return i;
    }

    /**
     * The face of a hexahedron's reference cell in direction @p d that
     * holds its vertex @p n (lexicographic numbering: bit d of n is the
     * side).
     */
    unsigned int
    face_through_vertex(const unsigned int n, const unsigned int d)
    {
      return 2 * d + ((n >> d) & 1u);
    }
  } // namespace

  unsigned int
  GrainNodeTies::split(const std::vector<std::uint64_t> &inserted_faces)
  {
    Assert(std::is_sorted(inserted_faces.begin(), inserted_faces.end()),
           dealii::ExcMessage("inserted face keys must be sorted"));
    if (n_groups() == 0 || inserted_faces.empty())
      return 0;
    if (slot_of_cell_key.empty())
      for (unsigned int s = 0; s < layout->n_slots(); ++s)
        if (!layout->is_padding(s))
          slot_of_cell_key.emplace(layout->cell_key(s), s);

    const auto is_inserted = [&](const std::uint64_t key) {
      return std::binary_search(inserted_faces.begin(),
                                inserted_faces.end(),
                                key);
    };
    // The groups at the vertices of the faces inserted since the last
    // call: found from each face's minus cell, present on this rank
    // wherever a group at one of its vertices is (a group has an owned
    // member, and the layout holds every cell around an owned cell's
    // vertices).
    std::vector<std::uint64_t> new_faces;
    std::set_difference(inserted_faces.begin(),
                        inserted_faces.end(),
                        parted_faces.begin(),
                        parted_faces.end(),
                        std::back_inserter(new_faces));
    std::vector<bool> affected(n_groups(), false);
    bool              any_affected = false;
    for (auto key = new_faces.begin(); key != new_faces.end(); ++key)
      {
        const auto minus = slot_of_cell_key.find(*key / 8);
        if (minus == slot_of_cell_key.end())
          continue;
        const unsigned int face = *key % 8, direction = face / 2;
        for (unsigned int n = 0; n < DofLayout::nodes_per_cell; ++n)
          if (face_through_vertex(n, direction) == face)
            {
              const unsigned int g = group_of_copy[std::size_t(minus->second) *
                                                     DofLayout::nodes_per_cell +
                                                   n];
              if (g != no_group)
                affected[g] = any_affected = true;
            }
      }
    parted_faces = inserted_faces;
    parted_groups.clear();
    released_copies.clear();
    if (!any_affected)
      return 0;

    std::vector<std::uint32_t> new_start = {0}, new_members;
    new_members.reserve(member_offsets.size());
    std::vector<std::uint8_t> new_prescribed;
    unsigned int              n_parted = 0;
    for (unsigned int g = 0; g < n_groups(); ++g)
      {
        const std::uint32_t first = group_start[g], end = group_start[g + 1];
        if (!affected[g])
          {
            new_members.insert(new_members.end(),
                               member_offsets.begin() + first,
                               member_offsets.begin() + end);
            new_start.push_back(new_members.size());
            if (!prescribed_components.empty())
              new_prescribed.push_back(prescribed_components[g]);
            continue;
          }
        // Join the members whose cells meet in a face through the vertex
        // that is not inserted.
        const unsigned int        size = end - first;
        std::vector<unsigned int> parent(size);
        for (unsigned int i = 0; i < size; ++i)
          parent[i] = i;
        for (unsigned int i = 0; i < size; ++i)
          {
            const auto [slot, node] = slot_and_node(member_offsets[first + i]);
            const auto &cell        = layout->cell(slot);
            for (unsigned int d = 0; d < 3; ++d)
              {
                const unsigned int f = face_through_vertex(node, d);
                if (cell->at_boundary(f))
                  continue;
                const unsigned int other = layout->slot(cell->neighbor(f));
                if (other == DofLayout::invalid_slot)
                  continue;
                const bool this_is_minus =
                  layout->cell_key(slot) < layout->cell_key(other);
                if (!this_is_minus)
                  continue; // the face is looked at from its minus side
                if (is_inserted(layout->cell_key(slot) * 8 + f))
                  continue;
                for (unsigned int j = 0; j < size; ++j)
                  if (slot_and_node(member_offsets[first + j]).first == other)
                    parent[root_of(parent, i)] = root_of(parent, j);
              }
          }
        // The parts, each in the order of the group's members.
        std::vector<unsigned int> roots;
        for (unsigned int i = 0; i < size; ++i)
          roots.push_back(root_of(parent, i));
        std::vector<unsigned int> distinct = roots;
        std::sort(distinct.begin(), distinct.end());
        distinct.erase(std::unique(distinct.begin(), distinct.end()),
                       distinct.end());
        if (distinct.size() > 1)
          ++n_parted;
        // Parts in the order of their first member.
        std::vector<std::pair<unsigned int, unsigned int>> first_of_part;
        for (const unsigned int r : distinct)
          first_of_part.emplace_back(
            unsigned(std::find(roots.begin(), roots.end(), r) - roots.begin()),
            r);
        std::sort(first_of_part.begin(), first_of_part.end());
        for (const auto &part : first_of_part)
          {
            const std::size_t before = new_members.size();
            bool              owned  = false;
            for (unsigned int i = 0; i < size; ++i)
              if (roots[i] == part.second)
                {
                  new_members.push_back(member_offsets[first + i]);
                  owned = owned || member_offsets[first + i] < owned_end;
                }
            if (new_members.size() - before < 2 || !owned)
              {
                released_copies.insert(released_copies.end(),
                                       new_members.begin() + before,
                                       new_members.end());
                new_members.resize(before);
                continue;
              }
            parted_groups.push_back(new_start.size() - 1);
            new_start.push_back(new_members.size());
            if (!prescribed_components.empty())
              new_prescribed.push_back(prescribed_components[g]);
          }
      }
    group_start.swap(new_start);
    member_offsets.swap(new_members);
    prescribed_components.swap(new_prescribed);
    if (group_start.size() == 1)
      group_start.clear();
    index_groups();
    return n_parted;
  }

  void
  GrainNodeTies::tie_inverse_mass(const AlignedDoubles &mass,
                                  AlignedDoubles       &inverse_mass) const
  {
    AlignedDoubles node_mass = mass;
    sum_over_groups(node_mass);
    for (const std::uint32_t member : member_offsets)
      for (unsigned int c = 0; c < DofLayout::n_components; ++c)
        {
          const std::size_t i = member + c * DofLayout::component_stride;
          inverse_mass[i]     = node_mass[i] > 0 ? 1. / node_mass[i] : 0.;
        }
  }

  void
  GrainNodeTies::mark_prescribed(const AlignedDoubles &inverse_mass)
  {
    prescribed_components.assign(n_groups(), 0);
    for (unsigned int g = 0; g < n_groups(); ++g)
      {
        const auto [first, end] = members(g);
        for (const std::uint32_t *m = first; m != end; ++m)
          if (*m < owned_end)
            for (unsigned int c = 0; c < DofLayout::n_components; ++c)
              if (inverse_mass[*m + c * DofLayout::component_stride] == 0.)
                prescribed_components[g] |= 1u << c;
      }
  }

  void
  GrainNodeTies::sum_over_groups(AlignedDoubles  &values,
                                 const Components which) const
  {
    if (needs_exchange())
      {
        layout->exchange_ghosts_start(values);
        layout->exchange_ghosts_finish(values);
      }
    double *const __restrict x         = values.data();
    const std::uint32_t *const offsets = member_offsets.data();
    const bool                 skip_prescribed =
      which == Components::free_only && !prescribed_components.empty();
    constexpr std::size_t stride = DofLayout::component_stride;
    for (unsigned int g = 0; g < n_groups(); ++g)
      {
        const std::uint32_t first = group_start[g], end = group_start[g + 1];
        const unsigned int  skip =
          skip_prescribed ? prescribed_components[g] : 0u;
        // The three components together: one pass over the members' cache
        // lines instead of three.
        double total[3] = {0., 0., 0.};
        for (std::uint32_t m = first; m < end; ++m)
          {
            const double *node = x + offsets[m];
            total[0] += node[0];
            total[1] += node[stride];
            total[2] += node[2 * stride];
          }
        for (std::uint32_t m = first; m < end; ++m)
          {
            double *node = x + offsets[m];
            for (unsigned int c = 0; c < 3; ++c)
              if (!(skip >> c & 1u))
                node[c * stride] = total[c];
          }
      }
  }
} // namespace GrainFrac
