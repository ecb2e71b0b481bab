#ifndef grainfrac_loading_traction_boundary_h
#define grainfrac_loading_traction_boundary_h

#include <grainfrac/loading/expression_value.h>

namespace GrainFrac
{
  namespace BoundaryLoads
  {
    /**
     * A traction load g(t) t(x, y, z, t): a traction vector, or a pressure p
     * acting against the outward normal (t = -p n, compression positive), as
     * for the pulse that enters a spalling bar.
     */
    class TractionBoundary : public BoundaryLoad
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      void
      parse_parameters(dealii::ParameterHandler &prm) override;

      Kind
      kind() const override
      {
        return Kind::traction;
      }

      dealii::Tensor<1, 3>
      traction(const dealii::Point<3>     &position,
               const dealii::Tensor<1, 3> &outward_normal,
               double                      time) const override;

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
      ExpressionValue value;
      bool            is_pressure = false;
    };
  } // namespace BoundaryLoads
} // namespace GrainFrac

#endif
