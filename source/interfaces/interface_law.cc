#include <grainfrac/interfaces/interface_law.h>

namespace GrainFrac
{
  namespace InterfaceLaws
  {
    void
    InterfaceLaw::parse_parameters(dealii::ParameterHandler &)
    {
    }

    void
    InterfaceLaw::initialize(const InterfaceSet &)
    {
    }
  } // namespace InterfaceLaws
} // namespace GrainFrac
