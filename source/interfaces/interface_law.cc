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

    std::map<std::string, double>
    InterfaceLaw::statistics(const InterfaceSet &) const
    {
      return {};
    }

    std::vector<double>
    InterfaceLaw::face_damage(const InterfaceSet &) const
    {
      return {};
    }

    std::vector<double>
    InterfaceLaw::point_tractions(const InterfaceSet &,
                                  const AlignedDoubles &) const
    {
      return {};
    }

    InterfaceLaw::PointState
    InterfaceLaw::point_state(const unsigned int,
                              const unsigned int,
                              const unsigned int) const
    {
      return {0., 0., 1.};
    }

    void
    InterfaceLaw::write_initial_output(const std::string &, MPI_Comm) const
    {
    }
  } // namespace InterfaceLaws
} // namespace GrainFrac
