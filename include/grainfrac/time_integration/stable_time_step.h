#ifndef grainfrac_time_integration_stable_time_step_h
#define grainfrac_time_integration_stable_time_step_h

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/grains/grain_node_ties.h>
#include <grainfrac/interfaces/interface_set.h>
#include <grainfrac/time_integration/blended_mass.h>

#include <mpi.h>

namespace GrainFrac
{
  /** The three limits on the explicit time step that a run reports (s). */
  struct TimeStepLimits
  {
    /** The paper's Eq. (4): min over cells of h_e / c_p. */
    double bulk = 0;
    /** The node-pair spring estimate of METHOD 2 for the interfaces. */
    double interface = 0;
    /**
     * Extrinsic insertion: the same estimate for the faces that start tied,
     * the limit their interfaces' initial stiffness would set once they
     * are all inserted (0 with intrinsic insertion).
     */
    double candidate_interface = 0;
    /**
     * Extrinsic insertion with a law that breaks: eigenvalue_step of the
     * specimen with every tied face inserted (0 otherwise).
     */
    double inserted_eigenvalue_step = 0;
    /**
     * 2 / sqrt(lambda_max) of M^{-1} K, grains and interfaces together,
     * from a power iteration (with a margin of eigenvalue_margin on
     * lambda_max): the honest limit of the central difference.
     */
    double eigenvalue_step = 0;
    /** The estimate of lambda_max(M^{-1} K), margin included (1/s^2). */
    double       max_eigenvalue = 0;
    unsigned int iterations     = 0;
    /** Relative change of lambda_max in the last iteration. */
    double last_change = 0;
  };

  /**
   * Estimates the stable step of the central difference scheme. The power
   * iteration starts from a vector derived from the global cell indices and
   * always runs @p iterations times, so that the estimate does not depend on
   * the partition beyond round-off (a convergence test could stop one rank
   * count an iteration earlier than another). The Rayleigh quotient
   * approaches lambda_max from below. With tied nodes (@p ties) the
   * iteration runs on the tied system, as the update does; with an active
   * @p blended_mass on M^{-1} K of that mass, on the free components (its
   * inverse is 0 in prescribed ones), as the update does.
   */
  /** Relative margin added to the power-method estimate of lambda_max. */
  extern const double eigenvalue_margin;

  TimeStepLimits
  estimate_stable_time_step(const DofLayout            &layout,
                            const ElasticGrainOperator &grains,
                            const InterfaceSet         &interfaces,
                            const GrainNodeTies        &ties,
                            const BlendedMass          &blended_mass,
                            MPI_Comm                    communicator,
                            unsigned int                iterations);
} // namespace GrainFrac

#endif
