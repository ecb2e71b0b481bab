#ifndef grainfrac_loading_expression_value_h
#define grainfrac_loading_expression_value_h

#include <deal.II/base/function_parser.h>

#include <grainfrac/loading/boundary_load.h>
#include <grainfrac/loading/pulse_shape.h>

#include <memory>
#include <string>

namespace GrainFrac
{
  namespace BoundaryLoads
  {
    /**
     * The value g(t) f(x, y, z, t) of a load given as a muparser expression f
     * with three components and a pulse shape g: shared by the prescribed
     * velocity and the traction plugins.
     */
    class ExpressionValue
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm,
                         const std::string        &entry,
                         const std::string        &default_value,
                         const std::string        &documentation);

      void
      parse_parameters(dealii::ParameterHandler &prm,
                       const std::string        &entry,
                       const std::string        &context);

      /** f(x, t), without the pulse factor. */
      double
      spatial_value(const dealii::Point<3> &position,
                    unsigned int            component,
                    double                  time) const;

      double
      pulse(const double time) const
      {
        return pulse_shape.value(time);
      }

      bool
      uses_time() const
      {
        return expression_uses_time;
      }

    private:
      std::unique_ptr<dealii::FunctionParser<3>> function;
      PulseShape                                 pulse_shape;
      bool                                       expression_uses_time = false;
    };
  } // namespace BoundaryLoads
} // namespace GrainFrac

#endif
