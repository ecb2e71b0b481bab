#ifndef grainfrac_interfaces_mixed_mode_cohesive_law_h
#define grainfrac_interfaces_mixed_mode_cohesive_law_h

#include <grainfrac/interfaces/interface_law.h>

#include <deal.II/base/point.h>

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace GrainFrac
{
  namespace InterfaceLaws
  {
    /**
     * The intrinsic mixed-mode cohesive law of METHOD section 3: bilinear in
     * the effective separation delta_eff = sqrt(<delta_n>^2 + delta_s^2),
     * with onset and final separations interpolated between the pure modes
     * (quadratic-traction onset and power-law or Benzeggagh-Kenane
     * propagation, as LS-DYNA's *MAT_138), Mohr-Coulomb shear strength
     * c_c + sigma_n tan(phi_c), irreversible damage, penalty contact in
     * compression, and Coulomb friction tan(phi_r) sigma_n once a point has
     * failed.
     *
     * State per integration point: the largest effective separation kappa,
     * the damage D, the frictional slip (a vector in the tangent plane), and
     * the failure mode (0 intact, 1 tensile crack, 2 shear crack). The
     * dissipated energies are integrated in the law: the fracture energy as
     * kappa grows, with the rate 1/2 k_eff delta_0 delta_u / (delta_u -
     * delta_0) of the bilinear law (exact for a fixed mode mix; pure mode I
     * then dissipates G_I, pure mode II G_II), and the friction work
     * tan(phi_r) sigma_n |d slip|.
     */
    class MixedModeCohesiveLaw : public LawWithKernel<MixedModeCohesiveLaw>
    {
    public:
      using V = VectorizedDouble;

      /** Indices of the state variables of a point. */
      enum StateVariable : unsigned int
      {
        kappa = 0,
        damage,
        slip_x,
        slip_y,
        slip_z,
        failure_mode,
        n_state_variables
      };

      /** Values of the failure_mode state. */
      static constexpr double intact = 0, tensile_crack = 1, shear_crack = 2,
                              initial_crack = 3;

      static void
      declare_parameters(dealii::ParameterHandler &prm);

      void
      parse_parameters(dealii::ParameterHandler &prm) override;

      void
      initialize(const InterfaceSet &interfaces) override;

      std::map<std::string, double>
      energies(const InterfaceSet   &interfaces,
               const AlignedDoubles &u) const override;

      /**
       * `damaged_interfaces' (some point with 0 < D < 1), `tensile_cracks',
       * `shear_cracks' and `initial_cracks' (faces with a failed point, by the
       * mode of its failure).
       */
      std::map<std::string, double>
      statistics(const InterfaceSet &interfaces) const override;

      std::vector<double>
      face_damage(const InterfaceSet &interfaces) const override;

      /** interface_strengths.csv: the histogram of the strength factors. */
      void
      write_initial_output(const std::string &directory,
                           MPI_Comm           communicator) const override;

      /**
       * The Weibull factor eta / eta_0 (or eta / mean) of a point, which
       * scales its strengths (1 for a homogeneous material).
       */
      double
      strength_factor(const unsigned int batch,
                      const unsigned int q,
                      const unsigned int lane) const
      {
        return strength_factors
          [(std::size_t(batch) * InterfaceSet::points_per_face + q) *
             simd_width +
           lane];
      }

      /** The traction at a batch of points; advances their state. */
      void
      traction(unsigned int                            batch,
               unsigned int                            q,
               const InterfaceKernel::PointKinematics &point,
               V                                       traction[3]);

      /** A state variable of a point (for tests and output). */
      double
      state(const unsigned int batch,
            const unsigned int q,
            const unsigned int variable,
            const unsigned int lane) const
      {
        return state_values[state_index(batch, q, variable) + lane];
      }

    private:
      std::size_t
      state_index(const unsigned int batch,
                  const unsigned int q,
                  const unsigned int variable) const
      {
        return ((std::size_t(batch) * InterfaceSet::points_per_face + q) *
                  n_state_variables +
                variable) *
               simd_width;
      }

      // Parameters (Pa, J/m^2, dimensionless).
      double tensile_strength;
      double cohesion;
      double tan_friction;
      double tan_residual_friction;
      double mode_I_energy;
      double mode_II_energy;
      bool   benzeggagh_kenane;
      double propagation_exponent;

      // Weibull heterogeneity (METHOD 4).
      double         homogeneity_index = 0; // 0: homogeneous
      std::uint64_t  seed              = 0;
      bool           normalise_to_mean = false;
      bool           scale_cohesion    = true;
      bool           scale_energies    = true;
      bool           draw_per_point    = false;
      AlignedDoubles strength_factors;

      /** Boxes (min and max corner, m) whose faces start broken. */
      std::vector<std::pair<dealii::Point<3>, dealii::Point<3>>>
        initial_crack_boxes;

      AlignedDoubles      state_values;
      const InterfaceSet *interface_set                = nullptr;
      V                   fracture_dissipation_tension = {};
      V                   fracture_dissipation_shear   = {};
      V                   friction_dissipation         = {};
    };
  } // namespace InterfaceLaws
} // namespace GrainFrac

#endif
