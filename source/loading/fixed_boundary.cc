#include <grainfrac/loading/fixed_boundary.h>

namespace GrainFrac
{
  namespace BoundaryLoads
  {
    void
    FixedBoundary::declare_parameters(dealii::ParameterHandler &prm)
    {
      declare_boundary_ids(prm);
    }

    std::array<bool, 3>
    FixedBoundary::constrained_components(const dealii::Tensor<1, 3> &) const
    {
      return {{true, true, true}};
    }
  } // namespace BoundaryLoads
} // namespace GrainFrac

GRAINFRAC_REGISTER_BOUNDARY_LOAD(GrainFrac::BoundaryLoads::FixedBoundary,
                                 "fixed",
                                 "All displacement components held at zero.")
