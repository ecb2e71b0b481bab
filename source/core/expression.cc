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
    std::ostringstream muparser_diagnostic;
    std::streambuf    *terminal = std::cerr.rdbuf(muparser_diagnostic.rdbuf());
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
        std::cerr.rdbuf(terminal);
      }
    catch (const dealii::ExceptionBase &error)
      {
        std::cerr.rdbuf(terminal);
        std::ostringstream reason;
        error.print_info(reason);
        std::string text = reason.str();
        while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
          text.pop_back();
        while (!text.empty() && text.front() == ' ')
          text.erase(0, 1);
        throw InputError(entry + ": cannot parse `" + expression +
                         "' as three expressions in " + variables +
                         " separated by `;': " + text);
      }
  }
} // namespace GrainFrac
