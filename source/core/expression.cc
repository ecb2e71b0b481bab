#include <deal.II/base/numbers.h>

#include <grainfrac/core/error.h>
#include <grainfrac/core/expression.h>

#include <iostream>
#include <sstream>

namespace GrainFrac
{
  void
  initialize_expression(dealii::FunctionParser<3> &function,
                        const std::string         &variables,
                        const std::string         &expression,
                        const std::string         &entry)
  {
    // Restores std::cerr however this function is left.
    struct SilencedErrorStream
    {
      std::ostringstream sink;
      std::streambuf    *terminal = std::cerr.rdbuf(sink.rdbuf());
      ~SilencedErrorStream()
      {
        std::cerr.rdbuf(terminal);
      }
    } silenced;
    try
      {
        function.initialize(variables,
                            expression,
                            {{"pi", dealii::numbers::PI}},
                            variables.find('t') != std::string::npos);
        // deal.II hands the text to muparser only at the first evaluation;
        // evaluate once here so that a syntax error surfaces now.
        for (unsigned int c = 0; c < function.n_components; ++c)
          function.value(dealii::Point<3>(), c);
      }
    catch (const dealii::ExceptionBase &error)
      {
        throw InputError(entry + ": cannot parse `" + expression +
                         "' as three expressions in " + variables +
                         " separated by `;': " + exception_message(error));
      }
  }
} // namespace GrainFrac
