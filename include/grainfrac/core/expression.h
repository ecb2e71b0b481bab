#ifndef grainfrac_core_expression_h
#define grainfrac_core_expression_h

#include <deal.II/base/function_parser.h>

#include <string>

namespace GrainFrac
{
  /**
   * Initialises @p function (3 components) from a muparser @p expression in
   * @p variables ("x,y,z" or "x,y,z,t"), with the constant pi. A malformed
   * expression becomes an InputError that names @p entry; muparser's own
   * diagnostic, which deal.II prints to std::cerr, is kept off the terminal.
   */
  void
  initialize_expression(dealii::FunctionParser<3> &function,
                        const std::string         &variables,
                        const std::string         &expression,
                        const std::string         &entry);
} // namespace GrainFrac

#endif
