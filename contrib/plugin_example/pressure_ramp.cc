// An example boundary load, loaded from a user library with
//
//   set Additional shared libraries = libgrainfrac-example-plugins.so
//   subsection Boundary conditions
//     set Active loads = fixed, pressure ramp
//     subsection pressure ramp
//       set Boundary ids = 1
//       set Rate         = 1e11
//     end
//   end
//
// A pressure that rises linearly in time, p(t) = rate t, against the outward
// normal: t = -p n. A load only says what it imposes at a point; GrainFrac
// finds the boundary nodes, integrates the traction over the faces, applies
// it each step and measures the load's force and work.

#include <grainfrac/core/error.h>
#include <grainfrac/loading/boundary_load.h>

namespace
{
  class PressureRamp : public GrainFrac::BoundaryLoads::BoundaryLoad
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      declare_boundary_ids(prm);
      prm.declare_entry("Rate",
                        "1e11",
                        dealii::Patterns::Double(0),
                        "dp/dt, the rate at which the pressure rises (Pa/s).");
    }

    void
    parse_parameters(dealii::ParameterHandler &prm) override
    {
      BoundaryLoad::parse_parameters(prm); // Boundary ids
      rate = prm.get_double("Rate");
    }

    Kind
    kind() const override
    {
      return Kind::traction;
    }

    // The spatial part: a unit pressure. Because the load has no other time
    // dependence, GrainFrac integrates it once and scales it by time_factor().
    dealii::Tensor<1, 3>
    traction(const dealii::Point<3> &,
             const dealii::Tensor<1, 3> &outward_normal,
             double) const override
    {
      return -outward_normal;
    }

    bool
    depends_on_time_pointwise() const override
    {
      return false;
    }

    double
    time_factor(const double time) const override
    {
      return rate * time;
    }

  private:
    double rate = 0;
  };
} // namespace

GRAINFRAC_REGISTER_BOUNDARY_LOAD(PressureRamp,
                                 "pressure ramp",
                                 "A pressure rate * t against the outward "
                                 "normal (Pa; example plugin).")
