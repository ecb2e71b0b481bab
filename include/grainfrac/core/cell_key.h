#ifndef grainfrac_core_cell_key_h
#define grainfrac_core_cell_key_h

#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>

#include <grainfrac/core/error.h>

#include <cstdint>

namespace GrainFrac
{
  /**
   * A number that names a cell the same way on every partition: its coarse
   * cell id followed by the child index at each level, 3 bits a level. Face
   * orientation, random numbers and gauge ownership derive from it, so that
   * results do not depend on the number of MPI ranks. (deal.II's
   * global_active_cell_index() does: it counts the cells rank by rank.)
   */
  template <typename CellIterator>
  std::uint64_t
  partition_independent_key(const CellIterator &cell)
  {
    const unsigned int level = cell->level();
    require(level <= 16, "cell keys support at most 16 refinement levels");
    std::uint64_t path = 0;
    auto          current =
      dealii::TriaIterator<dealii::CellAccessor<3>>(&cell->get_triangulation(),
                                                    cell->level(),
                                                    cell->index());
    for (unsigned int l = 0; l < level; ++l)
      {
        const auto parent = current->parent();
        for (unsigned int child = 0; child < 8; ++child)
          if (parent->child_index(child) == current->index())
            path |= std::uint64_t(child) << (3 * l);
        current = parent;
      }
    const std::uint64_t coarse = cell->id().get_coarse_cell_id();
    require(coarse < (std::uint64_t(1) << (63 - 3 * level)),
            "too many coarse cells for a 64-bit cell key");
    // Root first: the coarse cell in the high bits, the child nearest the
    // root next, so that sorting by key sorts along the refinement tree.
    std::uint64_t from_root = 0;
    for (unsigned int l = 0; l < level; ++l)
      from_root |= ((path >> (3 * l)) & 7u) << (3 * (level - 1 - l));
    return (coarse << (3 * level)) | from_root;
  }
} // namespace GrainFrac

#endif
