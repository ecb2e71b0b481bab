#ifndef grainfrac_time_integration_central_difference_h
#define grainfrac_time_integration_central_difference_h

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/core/simd.h>
#include <grainfrac/time_integration/blended_mass.h>

namespace GrainFrac
{
  /**
   * The explicit central difference scheme (Newmark beta = 0, gamma = 1/2)
   * in its leapfrog form, which is velocity Verlet with the two half kicks
   * merged:
   *
   *   v_{n+1/2} = v_{n-1/2} + dt M^{-1} f_n,    d_{n+1} = d_n + dt v_{n+1/2},
   *
   * with v_{-1/2} replaced by v_0 and dt by dt/2 in the first kick. Mass-
   * proportional damping -alpha M v is taken at the midpoint, which keeps
   * the scheme explicit and second order:
   *
   *   v_{n+1/2} = ((1 - alpha dt/2) v_{n-1/2} + dt M^{-1} f_n) / (1 + alpha
   * dt/2).
   *
   * The paper's Eq. (3) writes beta = 1/4, the implicit average-acceleration
   * rule, while calling the scheme explicit; doc/method.md explains why we
   * use beta = 0.
   */
  class CentralDifference
  {
  public:
    /** Result of one update pass. */
    struct UpdateResult
    {
      ExactSum damping_dissipation; // J, this rank, this step
    };

    explicit CentralDifference(const double mass_damping_coefficient = 0)
        : alpha(mass_damping_coefficient)
    {
    }

    /** Every owned batch, as the batch range of update(). */
    static constexpr unsigned int all_batches = static_cast<unsigned int>(-1);

    /**
     * Advances @p velocity by @p velocity_step (dt, or dt/2 in the first
     * step) and @p displacement by @p displacement_step, for the owned
     * batches [first_batch, end_batch) of @p layout (all by default; with
     * the update in the sweep the explicit step updates each chunk of cells
     * just before its forces).
     */
    UpdateResult
    update(const DofLayout      &layout,
           const AlignedDoubles &force,
           const AlignedDoubles &inverse_mass,
           const AlignedDoubles &mass,
           double                velocity_step,
           double                displacement_step,
           AlignedDoubles       &velocity,
           AlignedDoubles       &displacement,
           unsigned int          first_batch = 0,
           unsigned int          end_batch   = all_batches) const;

    /**
     * The same step with the blended mass @p mass instead of the lumped one:
     * M^{-1} f and the damping's power v^T M v per cell, from its blocks.
     */
    UpdateResult
    update(const DofLayout      &layout,
           const AlignedDoubles &force,
           const BlendedMass    &mass,
           double                velocity_step,
           double                displacement_step,
           AlignedDoubles       &velocity,
           AlignedDoubles       &displacement,
           unsigned int          first_batch = 0,
           unsigned int          end_batch   = all_batches) const;

    double
    damping_coefficient() const
    {
      return alpha;
    }

    /** The factors of the velocity update v+ = keep v- + kick M^{-1} f. */
    struct UpdateFactors
    {
      double keep;
      double kick;
    };

    /** The update's factors over @p velocity_step (dt, or dt/2 first). */
    UpdateFactors
    update_factors(const double velocity_step) const
    {
      const double after = 1. / (1 + 0.5 * alpha * velocity_step);
      return {(1 - 0.5 * alpha * velocity_step) * after, velocity_step * after};
    }

  private:
    double alpha;
  };
} // namespace GrainFrac

#endif
