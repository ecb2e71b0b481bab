#include <deal.II/base/utilities.h>

#include <grainfrac/core/axis.h>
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
      prm.declare_entry("Components",
                        "x, y, z",
                        dealii::Patterns::MultipleSelection("x|y|z"),
                        "The displacement components that are prescribed; "
                        "the others stay free.");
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
      components = {{false, false, false}};
      for (const auto &c :
           dealii::Utilities::split_string_list(prm.get("Components")))
        components[axis_index(c)] = true;
      require(components[0] || components[1] || components[2],
              "Boundary conditions/" + name +
                "/Components is empty: name the displacement components to "
                "prescribe (x, y, z).");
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
