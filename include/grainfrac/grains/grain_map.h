#ifndef grainfrac_grains_grain_map_h
#define grainfrac_grains_grain_map_h

#include <deal.II/dofs/dof_handler.h>

#include <grainfrac/core/cell_key.h>

#include <cstdint>

namespace GrainFrac
{
  /**
   * Which grain each cell belongs to. Interfaces exist only between cells of
   * different grains, so that a grain can later be a cluster of cells (a
   * Voronoi grain-based model) without changing the interface layer. Today
   * every cell is its own grain, identified by its partition-independent
   * cell key.
   */
  class GrainMap
  {
  public:
    using CellIterator = dealii::DoFHandler<3>::active_cell_iterator;

    std::uint64_t
    grain_id(const CellIterator &cell) const
    {
      return partition_independent_key(cell);
    }

    bool
    same_grain(const CellIterator &a, const CellIterator &b) const
    {
      return grain_id(a) == grain_id(b);
    }
  };
} // namespace GrainFrac

#endif
