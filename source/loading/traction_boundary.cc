#include <grainfrac/loading/traction_boundary.h>

namespace GrainFrac
{
  namespace BoundaryLoads
  {
    void
    TractionBoundary::declare_parameters(dealii::ParameterHandler &prm)
    {
      declare_boundary_ids(prm);
      prm.declare_entry(
        "Type",
        "vector",
        dealii::Patterns::Selection("vector|pressure"),
        "`vector': the expression is the traction vector (Pa). "
        "`pressure': only its first component is used, as a "
        "pressure p acting against the outward normal, t = -p n "
        "(Pa, compression positive).");
      ExpressionValue::declare_parameters(prm,
                                          "Traction",
                                          "0; 0; 0",
                                          "Traction, or pressure (Pa).");
    }

    void
    TractionBoundary::parse_parameters(dealii::ParameterHandler &prm)
    {
      BoundaryLoad::parse_parameters(prm);
      is_pressure = prm.get("Type") == "pressure";
      value.parse_parameters(prm, "Traction", "Boundary conditions/" + name);
    }

    dealii::Tensor<1, 3>
    TractionBoundary::traction(const dealii::Point<3>     &position,
                               const dealii::Tensor<1, 3> &outward_normal,
                               const double                time) const
    {
      if (is_pressure)
        return -value.spatial_value(position, 0, time) * outward_normal;
      dealii::Tensor<1, 3> t;
      for (unsigned int c = 0; c < 3; ++c)
        t[c] = value.spatial_value(position, c, time);
      return t;
    }
  } // namespace BoundaryLoads
} // namespace GrainFrac

GRAINFRAC_REGISTER_BOUNDARY_LOAD(
  GrainFrac::BoundaryLoads::TractionBoundary,
  "traction",
  "A traction g(t) t(x, y, z, t), or a pressure against the outward normal "
  "(Pa): pulses on bar ends, distributed loads.")
