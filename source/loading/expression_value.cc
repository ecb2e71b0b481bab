#include <grainfrac/core/error.h>
#include <grainfrac/core/expression.h>
#include <grainfrac/loading/expression_value.h>

#include <regex>

namespace GrainFrac
{
  namespace BoundaryLoads
  {
    void
    ExpressionValue::declare_parameters(dealii::ParameterHandler &prm,
                                        const std::string        &entry,
                                        const std::string        &default_value,
                                        const std::string        &documentation)
    {
      prm.declare_entry(entry,
                        default_value,
                        dealii::Patterns::Anything(),
                        documentation +
                          " Three muparser expressions separated by `;' "
                          "(x, y, z components) in the variables x, y, z (m) "
                          "and t (s); multiplied by the pulse g(t).");
      PulseShape::declare_parameters(prm);
    }

    void
    ExpressionValue::parse_parameters(dealii::ParameterHandler &prm,
                                      const std::string        &entry,
                                      const std::string        &context)
    {
      const std::string expression = prm.get(entry);
      function = std::make_unique<dealii::FunctionParser<3>>(3);
      initialize_expression(*function,
                            "x,y,z,t",
                            expression,
                            context + "/" + entry);
      expression_uses_time =
        std::regex_search(expression, std::regex("\\bt\\b"));
      pulse_shape.parse_parameters(prm, context);
    }

    double
    ExpressionValue::spatial_value(const dealii::Point<3> &position,
                                   const unsigned int      component,
                                   const double            time) const
    {
      function->set_time(time);
      return function->value(position, component);
    }
  } // namespace BoundaryLoads
} // namespace GrainFrac
