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

    void
    InterfaceLaw::write_initial_output(const std::string &, MPI_Comm) const
    {
    }
  } // namespace InterfaceLaws
} // namespace GrainFrac
