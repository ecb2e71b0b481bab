#ifndef grainfrac_core_dof_layout_h
#define grainfrac_core_dof_layout_h

#include <deal.II/base/index_set.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/lac/la_parallel_vector.h>

#include <grainfrac/core/exact_sum.h>
#include <grainfrac/core/simd.h>

#include <array>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace GrainFrac
{
  /**
   * The memory layout of every nodal field (displacement, velocity, force,
   * mass) in GrainFrac's kernels.
   *
   * Each cell carries 8 nodes x 3 components of the discontinuous FE_DGQ(1)
   * displacement. Cells are placed in "slots", and simd_width consecutive
   * slots form a batch stored as [batch][component][node][lane], so that one
   * SIMD load reads the same degree of freedom of simd_width cells. Locally
   * owned cells come first, grouped by a category the grain operator chooses
   * (affine or general geometry), each group padded to whole batches; after
   * them come the ghost cells that share a face with an owned cell, whose
   * values arrive by exchange_ghosts_start()/finish().
   *
   * The class also translates between this layout and deal.II's DoF
   * numbering, which output, the reference operators and tests use.
   */
  class DofLayout
  {
  public:
    static constexpr unsigned int nodes_per_cell = 8;
    static constexpr unsigned int n_components   = 3;
    static constexpr unsigned int dofs_per_cell = nodes_per_cell * n_components;
    static constexpr unsigned int dofs_per_batch = dofs_per_cell * simd_width;
    static constexpr unsigned int invalid_slot = static_cast<unsigned int>(-1);

    using CellIterator = dealii::DoFHandler<3>::active_cell_iterator;

    /** Whether two cells that meet at a vertex share their node there. */
    using SharesNodes =
      std::function<bool(const CellIterator &, const CellIterator &)>;

    /**
     * @p category_of_cell is indexed by active_cell_index() and read for the
     * locally owned cells; categories 0 .. @p n_categories-1 are laid out in
     * that order. The ghost slots hold the ghost cells that share a face
     * with an owned cell and, with @p shares_nodes, those that meet an owned
     * cell at a vertex where shares_nodes(owned, ghost) holds (the cells of
     * a grain of many cells, GrainNodeTies).
     */
    void
    reinit(const dealii::DoFHandler<3>     &dof_handler,
           const std::vector<unsigned int> &category_of_cell,
           const unsigned int               n_categories,
           const SharesNodes               &shares_nodes = {});

    /** Index of a component of a node of the cell in @p slot. */
    std::size_t
    offset(const unsigned int slot,
           const unsigned int component,
           const unsigned int node) const
    {
      return std::size_t(slot / simd_width) * dofs_per_batch +
             (component * nodes_per_cell + node) * simd_width +
             slot % simd_width;
    }

    /** Distance between the components of one node in the arrays. */
    static constexpr std::size_t component_stride = nodes_per_cell * simd_width;

    /** Length of every nodal array, ghost slots included. */
    std::size_t
    vector_size() const
    {
      return std::size_t(n_slots() / simd_width) * dofs_per_batch;
    }

    unsigned int
    n_slots() const
    {
      return slot_cells.size();
    }

    unsigned int
    n_owned_slots() const
    {
      return owned_slot_count;
    }

    unsigned int
    n_owned_batches() const
    {
      return owned_slot_count / simd_width;
    }


    /** The batches [first, second) of the cells of one category. */
    std::pair<unsigned int, unsigned int>
    batch_range(const unsigned int category) const
    {
      return category_batches[category];
    }

    /** Slot of a locally owned or ghost cell, invalid_slot otherwise. */
    unsigned int
    slot(const CellIterator &cell) const
    {
      return slot_of_active_cell[cell->active_cell_index()];
    }

    /** The cell in @p slot; an end iterator for padding slots. */
    const CellIterator &
    cell(const unsigned int slot) const
    {
      return slot_cells[slot];
    }

    /** The partition-independent key of the cell in @p slot (cell_key.h). */
    std::uint64_t
    cell_key(const unsigned int slot) const
    {
      return slot_keys[slot];
    }

    bool
    is_padding(const unsigned int slot) const
    {
      return slot_cells[slot] == end_iterator;
    }

    bool
    is_ghost(const unsigned int slot) const
    {
      return slot >= owned_slot_count;
    }

    /** A nodal array of this layout, set to zero. */
    AlignedDoubles
    make_vector() const
    {
      return AlignedDoubles(vector_size(), 0.);
    }

    /** The locally owned deal.II DoFs. */
    const dealii::IndexSet &
    locally_owned_dofs() const
    {
      return owned_dofs;
    }

    /** deal.II DoF index of (component, node) of the cell in @p slot. */
    dealii::types::global_dof_index
    dof_index(const unsigned int slot,
              const unsigned int component,
              const unsigned int node) const
    {
      const unsigned int index = component * nodes_per_cell + node;
      return slot_dof_indices.empty()
               ? slot_first_dof[slot] + fe_dof_of_layout_index[index]
               : slot_dof_indices[std::size_t(slot) * dofs_per_cell + index];
    }

    /** Copies the owned entries into a deal.II vector of locally owned DoFs. */
    void
    copy_to_dealii(
      const AlignedDoubles                               &values,
      dealii::LinearAlgebra::distributed::Vector<double> &target) const;

    /** Starts sending the owned values that neighbouring ranks need. */
    void
    exchange_ghosts_start(const AlignedDoubles &values) const;

    /** Completes the exchange: ghost slots hold the owners' values. */
    void
    exchange_ghosts_finish(AlignedDoubles &values) const;

    /**
     * The sum over the owned cells of @p term(i), a VectorizedDouble of the
     * simd_width cells of a batch at the offset i of one of their degrees of
     * freedom: summed in a fixed order inside each cell, and exactly
     * (ExactSum) over the cells, so that with sum_over_ranks() the total
     * does not depend on the partition. Padding lanes must give zero.
     */
    template <typename Term>
    ExactSum
    sum_over_owned_cells(const Term &term) const
    {
      ExactSum total;
      for (unsigned int b = 0; b < n_owned_batches(); ++b)
        {
          const std::size_t first     = std::size_t(b) * dofs_per_batch;
          VectorizedDouble  cell_sums = term(first);
          for (unsigned int j = 1; j < dofs_per_cell; ++j)
            cell_sums += term(first + j * simd_width);
          total.add_lanes(cell_sums);
        }
      return total;
    }

    /** The communicator of the mesh this layout was built for. */
    MPI_Comm
    get_communicator() const
    {
      return communicator;
    }

    /** Values this rank sends to its neighbours in one exchange. */
    std::size_t
    n_values_sent() const;

    /**
     * The owned batches with a cell that a neighbouring rank reads, as
     * sorted ranges [first, end) of consecutive batches: those a step
     * updates before it starts the exchange.
     */
    const std::vector<std::pair<unsigned int, unsigned int>> &
    sent_batch_ranges() const
    {
      return sent_batches;
    }

    /** Whether this rank has ghost cells (and so needs exchanges at all). */
    bool
    has_ghosts() const
    {
      return !exchanges.empty();
    }

  private:
    std::vector<CellIterator>                          slot_cells;
    CellIterator                                       end_iterator;
    std::vector<unsigned int>                          slot_of_active_cell;
    std::vector<std::pair<unsigned int, unsigned int>> category_batches;
    // deal.II DoF of each slot's first DoF, and of each (component, node)
    // relative to it; the full table only if the numbering is not cell by
    // cell (see reinit()).
    std::vector<dealii::types::global_dof_index> slot_first_dof;
    std::array<unsigned int, dofs_per_cell>      fe_dof_of_layout_index = {};
    std::vector<dealii::types::global_dof_index> slot_dof_indices;
    std::vector<std::uint64_t>                   slot_keys;
    unsigned int                                 owned_slot_count = 0;
    dealii::IndexSet                             owned_dofs;

    // The ghost exchange with one neighbouring rank: the slots sent and
    // received, in the order of their keys, and their packed values.
    struct Exchange
    {
      unsigned int              rank;
      std::vector<unsigned int> send_slots, receive_slots;
      std::vector<double>       send_values, receive_values;
    };
    MPI_Comm                      communicator = MPI_COMM_SELF;
    mutable std::vector<Exchange> exchanges;
    std::vector<std::pair<unsigned int, unsigned int>> sent_batches;
    mutable std::vector<MPI_Request>                   requests;
  };
} // namespace GrainFrac

#endif
