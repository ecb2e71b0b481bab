#include <grainfrac/core/error.h>
#include <grainfrac/geometry/geometry_model.h>

namespace GrainFrac
{
  namespace Geometry
  {
    void
    GeometryModel::attach_manifolds(dealii::Triangulation<3> &) const
    {
    }

    void
    require_coarse_mesh_fits(const double       coarse_cells,
                             const std::string &entries)
    {
      require(coarse_cells <= 1e8,
              entries + " make " + to_text(coarse_cells) +
                " grains in the coarse mesh, more than the 1e8 that every "
                "rank can hold; use fewer, and Geometry/Global refinements.");
    }
  } // namespace Geometry
} // namespace GrainFrac
