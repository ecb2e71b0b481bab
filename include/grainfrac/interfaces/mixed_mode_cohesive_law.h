#ifndef grainfrac_interfaces_mixed_mode_cohesive_law_h
#define grainfrac_interfaces_mixed_mode_cohesive_law_h

#include <grainfrac/interfaces/damage_law.h>
#include <grainfrac/interfaces/interface_law.h>

#include <cstddef>
#include <map>
#include <string>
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
     * Parameters belong to interface types: each entry takes one value, or
     * one per type; the interface set gives each face its type (by the pair
     * of grain materials), each point its Weibull factor, which scales its
     * strengths, and the faces that start cracked (InterfaceProperties).
     *
     * State per integration point (DamageLaw's store): the damage D and the
     * failure mode, the largest effective separation kappa, the frictional
     * slip (a vector in the tangent plane), and the jump, traction and
     * stored energy of the last step. The
     * dissipated energy of a step is the work of the traction over the jump
     * increment (trapezoidal rule) less the change of stored energy: the
     * account the discrete equations of motion see, so that the energy
     * balance closes even when a point breaks within one step. Dissipation
     * before failure is fracture energy (split into tension and shear by the
     * share of k_t <delta_n>^2 in the elastic energy), after it friction.
     *
     * Points that are intact and below the onset surface, the bulk of every
     * run, take a short elastic path; the others the whole law. Both are
     * vectorised: the law is written once, with selects instead of branches,
     * for a batch of points and (evaluate_point()) for a single one.
     */
    class MixedModeCohesiveLaw
        : public LawWithKernel<MixedModeCohesiveLaw, DamageLaw>
    {
    public:
      using V    = VectorizedDouble;
      using Mask = decltype(V{} == V{});

      /** Indices of the state variables of a point. */
      enum StateVariable : unsigned int
      {
        damage       = damage_variable,
        failure_mode = failure_mode_variable,
        kappa        = first_law_variable,
        slip_x,
        slip_y,
        slip_z,
        previous_jump_x,
        previous_jump_y,
        previous_jump_z,
        previous_traction_x,
        previous_traction_y,
        previous_traction_z,
        previous_stored_energy,
        n_state_variables
      };

      /** Values of the failure_mode state (FailureMode), for the kernel. */
      static constexpr double intact        = double(FailureMode::intact),
                              tensile_crack = double(FailureMode::tensile),
                              shear_crack   = double(FailureMode::shear),
                              initial_crack = double(FailureMode::initial);

      MixedModeCohesiveLaw();

      static void
      declare_parameters(dealii::ParameterHandler &prm);

      void
      parse_parameters(dealii::ParameterHandler &prm) override;

      /**
       * interface_energy (recoverable energy of the cohesive springs and of
       * the stuck friction springs) and contact_energy (penalty springs in
       * compression); DamageLaw adds the fracture energies dissipated in
       * tension and shear and the friction dissipation (J).
       */
      std::map<std::string, ExactSum>
      stored_energies(const InterfaceSet   &interfaces,
                      const AlignedDoubles &u) const override;

      static constexpr unsigned int n_energy_densities = 2;
      static constexpr const char  *energy_names[n_energy_densities] =
        {"interface_energy", "contact_energy"};

      /**
       * The two energy densities (J/m^2) at a batch of points from their
       * state as it is (after traction() in a step): the cohesive and stuck
       * friction springs, and the penalty springs in compression.
       */
      void
      energy_densities(unsigned int                            batch,
                       unsigned int                            q,
                       const InterfaceKernel::PointKinematics &point,
                       V density[n_energy_densities]) const;

      /** The step's law on a copy of each point's state. */
      std::vector<double>
      point_tractions(const InterfaceSet      &interfaces,
                      const AlignedDoubles    &u,
                      const std::vector<bool> &selected_batches) const override;

      /** The step's law on a copy of each point's state. */
      std::vector<double>
      damage_at(const InterfaceSet   &interfaces,
                const AlignedDoubles &u) const override;

      /** The traction at a batch of points; advances their state. */
      void
      traction(unsigned int                            batch,
               unsigned int                            q,
               const InterfaceKernel::PointKinematics &point,
               V                                       traction[3]);

      /** What the law needs of one integration point. */
      struct PointInput
      {
        double       jump[3];   // [[u]] (m)
        double       normal[3]; // unit normal, minus to plus
        double       k_t, k_s, k_penalty;
        double       strength_factor; // Weibull factor of the point
        unsigned int type;            // interface type
      };

      /**
       * The input of point @p q of face @p lane of @p batch, from the
       * batch's kinematics and the interface properties.
       */
      PointInput
      point_input(unsigned int                            batch,
                  unsigned int                            q,
                  unsigned int                            lane,
                  const InterfaceKernel::PointKinematics &point) const;

      /** Energy a point dissipated in one step, per area (J/m^2). */
      struct Dissipation
      {
        double tension, shear, friction;
      };

      /**
       * The law at one point, in scalar form: the traction at
       * @p input.jump from the point's state, which it advances. The state
       * variables of the point are state[v * stride], v < n_state_variables
       * (stride simd_width in the law's own batched layout, 1 for a state
       * kept per point, as the benchmark's textbook reference does).
       */
      Dissipation
      evaluate_point(const PointInput &input,
                     double           *state,
                     std::size_t       stride,
                     double            traction[3]) const;

      void
      enable_extrinsic_insertion() override;

      /**
       * (<t_n> / t_c)^2 + (t_s / S)^2 with the point's Weibull factor, S =
       * c + <-t_n> tan(phi_c): the quadratic onset criterion of the law.
       */
      double
      insertion_measure(unsigned int type,
                        double       strength_factor,
                        const double traction[3],
                        const double normal[3]) const override;

      /**
       * Starts the extrinsic branch at every point of the face: no damage,
       * no separation, the traction @p traction held until it separates.
       */
      void
      insert_face(unsigned int batch,
                  unsigned int lane,
                  const double traction[3]) override;

    private:
      /** Whether the law runs its extrinsic branch (on every face). */
      bool extrinsic = false;

      /** extrinsic as a number, for the selects of the batched law. */
      double
      extrinsic_flag() const
      {
        return extrinsic ? 1. : 0.;
      }

      /** Strengths and energies of one interface type. */
      struct InterfaceType
      {
        double tensile_strength;      // Pa
        double cohesion;              // Pa
        double tan_friction;          // tan(phi_c)
        double tan_residual_friction; // tan(phi_r)
        double mode_I_energy;         // J/m^2
        double mode_II_energy;        // J/m^2
      };

      /** A point's kinematics and (Weibull-scaled) strengths. */
      template <typename Number>
      struct PointData
      {
        Number jump[3], normal[3], k_t, k_s, k_penalty;
        Number tensile_strength, cohesion, tan_friction, tan_residual_friction,
          mode_I_energy, mode_II_energy;
      };

      /**
       * G_I + (G_II - G_I) r^eta, Benzeggagh and Kenane's fracture energy at
       * the shear share r of the mode mix.
       */
      template <typename Number>
      Number
      benzeggagh_kenane_energy(const PointData<Number> &p,
                               Number                   shear_ratio) const;

      /**
       * The law, written once for Number = double (one point, used by
       * evaluate_point()) and Number = VectorizedDouble (a batch of points):
       * the traction at p.jump, the energy dissipated per area in tension,
       * shear and friction, and the advanced state state[v * stride].
       */
      template <typename Number>
      void
      evaluate(const PointData<Number> &p,
               double                  *state,
               std::size_t              stride,
               Number                   traction[3],
               Number                   dissipated[3]) const;

      /** Scales the strengths (and energies) of @p p by a Weibull factor. */
      template <typename Number>
      void
      scale_strengths(PointData<Number> &p, Number factor) const;

      /**
       * The law on the batch of points @p q of @p batch whose state
       * variables are state[v * simd_width], which it advances: the
       * traction in @p traction and, on the lanes that left the elastic
       * path, the energy dissipated in tension, shear and friction times the
       * point's share of the face area in @p dissipated. Returns whether any
       * lane did (else @p dissipated is untouched). traction() calls it on
       * the law's state, evaluate_state_copies() on a copy: the same code,
       * so that what a postprocessor reports is what the step did.
       */
      bool
      advance_batch(unsigned int                            batch,
                    unsigned int                            q,
                    const InterfaceKernel::PointKinematics &point,
                    double                                 *state,
                    V                                       traction[3],
                    V dissipated[3]) const;

      /**
       * Calls @p visitor(batch, q, traction, state) with the tractions and
       * the advanced state (state[v * simd_width + lane]) of advance_batch()
       * at @p u on a copy of the state of every batch of points (of those in
       * @p selected, if not empty): what the law would do, without doing it.
       */
      template <typename Visitor>
      void
      evaluate_state_copies(const InterfaceSet      &interfaces,
                            const AlignedDoubles    &u,
                            const std::vector<bool> &selected,
                            Visitor                &&visitor) const;

      /**
       * evaluate() on a batch: points that damage, slide or broke. Lanes in
       * @p elastic are overwritten by the elastic path afterwards and
       * dissipate nothing.
       */
      void
      inelastic_traction(unsigned int                            batch,
                         unsigned int                            q,
                         const InterfaceKernel::PointKinematics &point,
                         Mask                                    elastic,
                         double                                 *state,
                         V                                       traction[3],
                         V dissipated[3]) const;

      /** DamageLaw::state_index(), with the count known at compile time. */
      static constexpr std::size_t
      state_index(const unsigned int batch,
                  const unsigned int q,
                  const unsigned int variable)
      {
        return state_offset<n_state_variables>(batch, q, variable);
      }

      std::vector<InterfaceType> types;
      bool                       benzeggagh_kenane;
      double                     propagation_exponent;
      bool                       linear_propagation; // exponent 1

      // What the Weibull factor of a point (METHOD 4) scales.
      bool scale_cohesion = true;
      bool scale_energies = true;

      // The dissipation of the face batch that traction() is in.
      InterfaceKernel::FaceIntegral<3> dissipation_integral;
    };
  } // namespace InterfaceLaws
} // namespace GrainFrac

#endif
