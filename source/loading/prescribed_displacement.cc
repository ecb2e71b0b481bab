#include <deal.II/base/utilities.h>

#include <grainfrac/core/error.h>
#include <grainfrac/core/expression.h>
#include <grainfrac/loading/prescribed_displacement.h>

namespace GrainFrac
{
  namespace BoundaryLoads
  {
    void
    PrescribedDisplacement::declare_parameters(dealii::ParameterHandler &prm)
    {
      declare_boundary_ids(prm);
      declare_components(prm, "displacement");
      prm.declare_entry("Displacement",
                        "0; 0; 0",
                        dealii::Patterns::Anything(),
                        "Prescribed displacement (m): three muparser "
                        "expressions in x, y, z (m) separated by `;'.");
    }

    void
    PrescribedDisplacement::parse_parameters(dealii::ParameterHandler &prm)
    {
      BoundaryLoad::parse_parameters(prm);
      components   = parse_components(prm, "displacement");
      displacement = std::make_unique<dealii::FunctionParser<3>>(3);
      initialize_expression(*displacement,
                            "x,y,z",
                            prm.get("Displacement"),
                            "Boundary conditions/" + name + "/Displacement");
    }

    std::array<bool, 3>
    PrescribedDisplacement::constrained_components(
      const dealii::Tensor<1, 3> &) const
    {
      return components;
    }

    double
    PrescribedDisplacement::static_displacement(
      const dealii::Point<3> &position,
      const unsigned int      component) const
    {
      return displacement->value(position, component);
    }
  } // namespace BoundaryLoads
} // namespace GrainFrac

GRAINFRAC_REGISTER_BOUNDARY_LOAD(
  GrainFrac::BoundaryLoads::PrescribedDisplacement,
  "displacement",
  "Chosen displacement components u(x, y, z) (m), prescribed in the static "
  "problem of Pre-stress and held through the run; only in Pre-stress/Active "
  "loads.")
