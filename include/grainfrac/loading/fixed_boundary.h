#ifndef grainfrac_loading_fixed_boundary_h
#define grainfrac_loading_fixed_boundary_h

#include <grainfrac/loading/boundary_load.h>

namespace GrainFrac
{
  namespace BoundaryLoads
  {
    /** A kinematic load: all velocity components held at zero. */
    class FixedBoundary : public BoundaryLoad
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      Kind
      kind() const override
      {
        return Kind::kinematic;
      }

      std::array<bool, 3>
      constrained_components(const dealii::Tensor<1, 3> &normal) const override;
    };
  } // namespace BoundaryLoads
} // namespace GrainFrac

#endif
