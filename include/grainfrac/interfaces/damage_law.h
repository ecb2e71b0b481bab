#ifndef grainfrac_interfaces_damage_law_h
#define grainfrac_interfaces_damage_law_h

#include <deal.II/base/parameter_handler.h>

#include <grainfrac/core/exact_sum.h>
#include <grainfrac/core/simd.h>
#include <grainfrac/interfaces/interface_law.h>
#include <grainfrac/interfaces/interface_set.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace GrainFrac
{
  namespace InterfaceLaws
  {
    /** How an integration point failed; stored as a double in its state. */
    enum class FailureMode : unsigned int
    {
      intact  = 0,
      tensile = 1,
      shear   = 2,
      initial = 3 // cracked from the start (Interfaces/Initial cracks)
    };

    /**
     * The machinery every law with damage needs, so that a law is its
     * physics: a store of state variables per integration point, of which
     * the first two are the damage D (0 intact ... 1 broken) and the
     * FailureMode; the faces that start cracked; the per-face save and load
     * of a checkpoint; the damage statistics, face damage and point states
     * of the output; named dissipation totals, summed exactly and restored
     * across restarts; and per-type parameter lists (one value, or one per
     * interface type).
     *
     * State layout: variable v of point q of the faces of batch b is at
     * ((b * points_per_face + q) * n_variables + v) * simd_width + lane, so
     * that one SIMD load reads a variable of simd_width faces; a law with a
     * fixed count indexes it at compile time with state_offset<N>().
     *
     * A law derives from LawWithKernel<YourLaw, DamageLaw>, passes its
     * variable count and the names of its dissipation totals to the
     * constructor, and implements traction() and stored_energies().
     */
    class DamageLaw : public InterfaceLaw
    {
    public:
      /** The variables of the state store that every damage law has. */
      static constexpr unsigned int damage_variable       = 0;
      static constexpr unsigned int failure_mode_variable = 1;
      /** The first index a law can use for its own variables. */
      static constexpr unsigned int first_law_variable = 2;

      /**
       * A law with @p n_variables state variables per point (the two of the
       * base included) and the dissipation totals @p dissipation_names (J).
       */
      DamageLaw(unsigned int                    n_variables,
                const std::vector<std::string> &dissipation_names);

      /**
       * Allocates the state (zeros), marks the points of initially cracked
       * faces broken (D = 1, FailureMode::initial), resets the totals and
       * checks that the law's lists define every interface type named.
       */
      void
      initialize(const InterfaceSet &interfaces) override;

      bool
      has_damage() const override;

      /**
       * Faces by state, by their most advanced point; a broken point (D >=
       * 1) whose failure mode the law left intact counts as tensile.
       */
      DamageStatistics
      damage_statistics(const InterfaceSet &interfaces) const override;

      std::vector<double>
      face_damage(const InterfaceSet &interfaces) const override;

      PointState
      point_state(unsigned int batch,
                  unsigned int q,
                  unsigned int lane) const override;

      /** stored_energies() and the dissipation totals, by name. */
      std::map<std::string, ExactSum>
      energies(const InterfaceSet   &interfaces,
               const AlignedDoubles &u) const override;

      /** The step's record of stored_energies() and the totals. */
      std::map<std::string, ExactSum>
      recorded_energies() const override;

      /**
       * The recoverable energies of the law at @p u (J), from the state as
       * it is: at least "interface_energy"; summed exactly over the faces
       * this rank counts (InterfaceKernel::integrate_over_faces()).
       */
      virtual std::map<std::string, ExactSum>
      stored_energies(const InterfaceSet   &interfaces,
                      const AlignedDoubles &u) const = 0;

      /** Every state variable of every point of a face. */
      unsigned int
      n_saved_values_per_face() const override;

      void
      save_face_state(unsigned int batch,
                      unsigned int lane,
                      double      *values) const override;

      void
      load_face_state(unsigned int  batch,
                      unsigned int  lane,
                      const double *values) override;

      /** The states of the dissipation totals, one after the other. */
      std::vector<double>
      rank_totals() const override;

      void
      set_rank_totals(const std::vector<double> &totals) override;

      /** A state variable of a point (for tests and output). */
      double
      state(const unsigned int batch,
            const unsigned int q,
            const unsigned int variable,
            const unsigned int lane) const
      {
        return state_values[state_index(batch, q, variable) + lane];
      }

      /** Where variable @p v of point @p q of batch @p b starts (N variables).
       */
      template <unsigned int N>
      static constexpr std::size_t
      state_offset(const unsigned int b,
                   const unsigned int q,
                   const unsigned int v)
      {
        return ((std::size_t(b) * InterfaceSet::points_per_face + q) * N + v) *
               simd_width;
      }

      // --- parameters: one value, or one per interface type ---------------

      /**
       * Declares the list entry @p name of positive (or any, per @p pattern)
       * doubles, its help text @p documentation followed by the per-type
       * rule.
       */
      static void
      declare_per_type_entry(dealii::ParameterHandler     &prm,
                             const std::string            &name,
                             const std::string            &default_value,
                             const dealii::Patterns::List &pattern,
                             const std::string            &documentation);

      /**
       * Reads the list entries @p names: each has one value or one per
       * interface type, the longest list setting the number of types.
       * Returns values[type][entry]; throws InputError naming the entry
       * (below Interfaces/<law name>) that has another count.
       */
      std::vector<std::vector<double>>
      parse_per_type_entries(dealii::ParameterHandler       &prm,
                             const std::vector<std::string> &names);

      /** The interface types the law's lists define. */
      unsigned int
      n_types() const
      {
        return types_defined;
      }

    protected:
      /** The state variable @p v of point @p q of batch @p b, simd_width lanes.
       */
      double *
      state_pointer(const unsigned int b,
                    const unsigned int q,
                    const unsigned int v)
      {
        return state_values.data() + state_index(b, q, v);
      }

      const double *
      state_pointer(const unsigned int b,
                    const unsigned int q,
                    const unsigned int v) const
      {
        return state_values.data() + state_index(b, q, v);
      }

      std::size_t
      state_index(const unsigned int b,
                  const unsigned int q,
                  const unsigned int v) const
      {
        return ((std::size_t(b) * InterfaceSet::points_per_face + q) *
                  n_variables +
                v) *
               simd_width;
      }

      /** The dissipation total @p i (J, this rank), in the constructor's order.
       */
      ExactSum &
      dissipation_total(const unsigned int i)
      {
        return totals[i];
      }

      /**
       * The dissipation totals in the constructor's order, for a sum of
       * several at once (InterfaceKernel::FaceIntegral).
       */
      ExactSum *
      dissipation_totals()
      {
        return totals.data();
      }

      /**
       * Books the energy the springs of point @p q of batch @p b lose in a
       * step into dissipation_total(@p i): the work of the traction over
       * the jump increment (trapezoidal rule, the account the central
       * difference scheme sees: tractions @p last_traction at @p last_jump
       * and @p traction at @p jump) less the change of stored energy
       * @p stored - @p last_stored, over the point's area, counted once.
       */
      void
      add_dissipated_increment(const unsigned int      i,
                               const unsigned int      b,
                               const unsigned int      q,
                               const VectorizedDouble  last_traction[3],
                               const VectorizedDouble  traction[3],
                               const VectorizedDouble  last_jump[3],
                               const VectorizedDouble  jump[3],
                               const VectorizedDouble &last_stored,
                               const VectorizedDouble &stored)
      {
        VectorizedDouble work = {};
        for (unsigned int c = 0; c < 3; ++c)
          work +=
            0.5 * (last_traction[c] + traction[c]) * (jump[c] - last_jump[c]);
        totals[i].add_lanes((work - (stored - last_stored)) *
                            load(interface_set->jxw(b, q)) *
                            load(interface_set->count_weight(b)));
      }

      /** The interfaces of initialize(). */
      const InterfaceSet *interface_set = nullptr;

      /** The store, laid out as the class documentation says. */
      AlignedDoubles state_values;

    private:
      unsigned int             n_variables;
      std::vector<std::string> dissipation_names;
      std::vector<ExactSum>    totals;
      unsigned int             types_defined = 1;
    };
  } // namespace InterfaceLaws
} // namespace GrainFrac

#endif
