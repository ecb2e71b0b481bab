#ifndef grainfrac_loading_prescribed_velocity_h
#define grainfrac_loading_prescribed_velocity_h

#include <grainfrac/loading/expression_value.h>

namespace GrainFrac
{
  namespace BoundaryLoads
  {
    /**
     * A kinematic load: chosen velocity components prescribed as
     * g(t) v(x, y, z, t), for loading platens and arcs driven at a rate.
     */
    class PrescribedVelocity : public BoundaryLoad
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      void
      parse_parameters(dealii::ParameterHandler &prm) override;

      Kind
      kind() const override
      {
        return Kind::kinematic;
      }

      std::array<bool, 3>
      constrained_components(const dealii::Tensor<1, 3> &normal) const override;

      double
      velocity(const dealii::Point<3> &position,
               unsigned int            component,
               double                  time) const override;

      bool
      depends_on_time_pointwise() const override
      {
        return value.uses_time();
      }

      double
      time_factor(const double time) const override
      {
        return value.pulse(time);
      }

    private:
      ExpressionValue     value;
      std::array<bool, 3> components;
    };
  } // namespace BoundaryLoads
} // namespace GrainFrac

#endif
