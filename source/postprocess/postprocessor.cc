#include <grainfrac/postprocess/postprocessor.h>

namespace GrainFrac
{
  namespace Postprocessors
  {
    void
    Postprocessor::parse_parameters(dealii::ParameterHandler &)
    {
    }

    void
    Postprocessor::initialize(const Simulator &)
    {
    }
  } // namespace Postprocessors
} // namespace GrainFrac
