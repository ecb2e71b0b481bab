#include <grainfrac/geometry/geometry_model.h>

namespace GrainFrac
{
  namespace Geometry
  {
    void
    GeometryModel::attach_manifolds(dealii::Triangulation<3> &) const
    {
    }
  } // namespace Geometry
} // namespace GrainFrac
