#ifndef grainfrac_loading_pulse_shape_h
#define grainfrac_loading_pulse_shape_h

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace GrainFrac
{
  /**
   * A dimensionless time history g(t) that multiplies a load: constant, a
   * ramp, a half-sine, a triangular pulse with a sudden rise, a trapezoid, or
   * values tabulated in a CSV file (time in s, value), linearly interpolated.
   * Every shape is zero before its start time.
   */
  class PulseShape
  {
  public:
    /** Declares the entries of subsection "Pulse" in the current one. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** @p context names the load, for error messages. */
    void
    parse_parameters(dealii::ParameterHandler &prm, const std::string &context);

    double
    value(const double time) const;

    /** Whether g is constant 1 (so a load need not be re-evaluated in time). */
    bool
    is_constant() const
    {
      return shape == Shape::constant;
    }

  private:
    enum class Shape
    {
      constant,
      ramp,
      half_sine,
      triangular,
      trapezoid,
      tabulated
    };
    Shape               shape      = Shape::constant;
    double              start_time = 0;
    double              rise_time  = 0;
    double              hold_time  = 0;
    double              duration   = 0;
    std::vector<double> table_times;
    std::vector<double> table_values;
  };
} // namespace GrainFrac

#endif
