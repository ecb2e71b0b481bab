#ifndef grainfrac_interfaces_interface_law_h
#define grainfrac_interfaces_interface_law_h

#include <deal.II/base/parameter_handler.h>

#include <grainfrac/core/exact_sum.h>
#include <grainfrac/core/plugin_base.h>
#include <grainfrac/core/plugin_registry.h>
#include <grainfrac/core/simd.h>
#include <grainfrac/interfaces/interface_kernel.h>
#include <grainfrac/interfaces/interface_set.h>

#include <algorithm>
#include <functional>
#include <iterator>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace GrainFrac
{
  namespace InterfaceLaws
  {
    /**
     * The traction-separation law of the cohesive interfaces. A law turns the
     * displacement jump at each integration point into a traction and keeps
     * whatever history it needs (damage, slip) per point.
     *
     * Laws are plugins. Derive from LawWithKernel<YourLaw> and write an
     * inline `traction()`: the shared vectorised face loop then calls it for
     * simd_width faces at a time, with no virtual call per point.
     */
    class InterfaceLaw : public PluginBase
    {
    public:
      /** Allocates per-point state for @p interfaces. */
      virtual void
      initialize(const InterfaceSet &interfaces);

      /**
       * Adds the interface forces of the batches [begin, end) of
       * @p interfaces at displacement @p u to @p force, and advances the
       * law's history to @p u. The explicit step calls it on the ranges of
       * its sweep (add_forces_in_sweep()); add_all_forces() calls it pass by
       * pass (InterfaceSet::pass_batches()), each pass followed by
       * InterfaceSet::add_deferred_forces(). Either way every batch comes
       * once per evaluation.
       */
      virtual void
      add_forces(const InterfaceSet   &interfaces,
                 const AlignedDoubles &u,
                 AlignedDoubles       &force,
                 unsigned int          begin,
                 unsigned int          end) = 0;

      /**
       * The forces of every batch, pass by pass, added to @p force: first
       * the inner batches (faces between owned cells, which read no ghost
       * slot), then @p after_inner_batches (if given: the explicit step in
       * its three_passes order finishes its ghost exchange there), then the
       * rest of each pass and its deferred forces. The order of the sums is
       * the same with or without the call.
       */
      void
      add_all_forces(const InterfaceSet          &interfaces,
                     const AlignedDoubles        &u,
                     AlignedDoubles              &force,
                     const std::function<void()> &after_inner_batches = {});

      /**
       * The same forces as add_all_forces(), the same bits, in the explicit
       * step's one sweep (InterfaceSet, "the sweep"): block by block,
       * @p cell_forces(first, end) writes the grain forces of the cell
       * batches [first, end) into @p force, then the block's face batches of
       * each pass add theirs. @p before_ghost_faces runs before the last
       * block, the faces that read ghost slots (the explicit step finishes
       * its ghost exchange there).
       */
      void
      add_forces_in_sweep(
        const InterfaceSet                                    &interfaces,
        const AlignedDoubles                                  &u,
        AlignedDoubles                                        &force,
        const std::function<void(unsigned int, unsigned int)> &cell_forces,
        const std::function<void()> &before_ghost_faces);

      /**
       * Whether the law damages interfaces at all; a law that does provides
       * damage_statistics(), face_damage() and point_state(). False by
       * default.
       */
      virtual bool
      has_damage() const;

      /** Faces by state, each counted once by its most advanced point. */
      struct DamageStatistics
      {
        double partly_damaged = 0; // some point damaged, none broken
        double tensile_cracks = 0; // broken, first point in tension
        double shear_cracks   = 0; // broken, first point in shear
        double initial_cracks = 0; // cracked from the start
      };

      /**
       * The counts over the faces this rank counts (not reduced over the
       * ranks): history.csv columns of the `crack statistics' postprocessor.
       * Zeros by default.
       */
      virtual DamageStatistics
      damage_statistics(const InterfaceSet &interfaces) const;

      /**
       * The damage (0 intact, 1 broken) of each face, the largest over its
       * points, indexed [batch * simd_width + lane]; empty for laws without
       * damage. solution.pvd shows the largest of each cell's faces.
       */
      virtual std::vector<double>
      face_damage(const InterfaceSet &interfaces) const;

      /**
       * The traction (Pa) at every integration point at @p u, from the state
       * as it is, without advancing it: entry ((batch * points_per_face + q)
       * * simd_width + lane) * 3 + component. Used by postprocessors that
       * measure stresses on interfaces, which name the batches they need in
       * @p selected_batches (indexed by batch; empty: all): the entries of
       * the others are left zero (InterfaceKernel::visit_selected_points()).
       * Empty if the law does not provide it.
       */
      virtual std::vector<double>
      point_tractions(const InterfaceSet      &interfaces,
                      const AlignedDoubles    &u,
                      const std::vector<bool> &selected_batches) const;

      /**
       * The damage (0 intact ... 1 broken) every integration point would
       * have at @p u from its state as it is, without advancing it: entry
       * (batch * points_per_face + q) * simd_width + lane. The static problem
       * of Pre-stress checks its solution with it. Empty (the default) for
       * laws without damage.
       */
      virtual std::vector<double>
      damage_at(const InterfaceSet &interfaces, const AlignedDoubles &u) const;

      /** What cracks.pvd shows of an integration point. */
      struct PointState
      {
        double damage;       // 0 intact ... 1 broken
        double failure_mode; // 0 intact, 1 tensile, 2 shear, 3 initial
      };

      /**
       * The state of point @p q of face @p lane of @p batch; laws without
       * damage (face_damage() empty) need not override it.
       */
      virtual PointState
      point_state(unsigned int batch, unsigned int q, unsigned int lane) const;

      /**
       * The energies of the law at @p u: named values (J), summed exactly
       * over the faces this rank counts (InterfaceKernel::
       * integrate_over_faces() does this), so that their totals over the
       * ranks do not depend on the partition. Every law reports
       * "interface_energy", the recoverable elastic energy; laws that
       * dissipate add their own names.
       */
      virtual std::map<std::string, ExactSum>
      energies(const InterfaceSet   &interfaces,
               const AlignedDoubles &u) const = 0;

      /**
       * Asks the next add_all_forces() (or add_forces_in_sweep()) to
       * integrate, besides the forces,
       * the law's energies at the displacement it is given: what energies()
       * would return there, the same bits, without another pass over the
       * interfaces (a step that a history row follows). Laws whose kernel
       * has no energy densities (LawWithKernel) ignore the request.
       */
      void
      record_energies_of_next_step()
      {
        energy_record_requested = true;
      }

      /**
       * energies() at the displacement of the last add_all_forces(), if it
       * recorded them (record_energies_of_next_step()); empty otherwise.
       */
      virtual std::map<std::string, ExactSum>
      recorded_energies() const;

      /**
       * Asks the next add_all_forces() (or add_forces_in_sweep()) to record
       * each face's normal force, the integral of t.n over the face (N,
       * tension positive), from the tractions the step itself applies: what
       * the postprocessors that measure stresses on interfaces read at a
       * history row, without evaluating the law once more. Laws whose
       * add_forces() is not LawWithKernel's ignore the request.
       */
      void
      record_normal_forces_of_next_step()
      {
        normal_force_record_requested = true;
      }

      /**
       * The normal forces of the last add_all_forces() (entry batch *
       * simd_width + lane; lanes that carry no face hold 0), if it recorded
       * them; empty otherwise.
       */
      /**
       * Whether the last add_all_forces() recorded the normal forces: the
       * same on every rank, a rank without faces included (whose record is
       * empty).
       */
      bool
      normal_forces_recorded() const
      {
        return normal_force_record_complete;
      }

      const AlignedDoubles &
      recorded_normal_forces() const
      {
        return normal_force_record_complete ? recorded_normal_force_values
                                            : no_record;
      }

      /**
       * Makes @p forces (indexed as recorded_normal_forces()) the record of
       * the last evaluation: a checkpoint's, on restart, so that the resumed
       * run's first history row reads what the uninterrupted run read.
       */
      void
      restore_recorded_normal_forces(AlignedDoubles forces);

      /**
       * The normal force of each face of @p selected_batches (all if empty)
       * at @p u from the state as it is, without advancing it, from
       * point_tractions(), indexed as recorded_normal_forces(), each the sum
       * of its points' t.n JxW in the order of the points, as the step
       * records it; empty if the law does not report tractions.
       */
      AlignedDoubles
      normal_forces(const InterfaceSet      &interfaces,
                    const AlignedDoubles    &u,
                    const std::vector<bool> &selected_batches) const;

      // --- checkpoint and restart ------------------------------------------

      /**
       * Extrinsic insertion (Interfaces/Insertion = extrinsic): makes every
       * face of the law's set run the law's extrinsic branch, which starts
       * at the traction the face was inserted with. Laws that cannot
       * refuse with an InputError (the default).
       */
      virtual void
      enable_extrinsic_insertion();

      /**
       * The law's onset criterion at a traction @p traction (Pa) on a face
       * of unit normal @p normal, of interface type @p type, at a point of
       * Weibull factor @p strength_factor: 1 or more where an interface is
       * to be inserted. Only for laws that enable_extrinsic_insertion().
       */
      virtual double
      insertion_measure(unsigned int type,
                        double       strength_factor,
                        const double traction[3],
                        const double normal[3]) const;

      /**
       * Starts the state of face @p lane of @p batch, just inserted, at the
       * traction @p traction (Pa) the continuous body carried there.
       */
      virtual void
      insert_face(unsigned int batch,
                  unsigned int lane,
                  const double traction[3]);

      /**
       * How many doubles of history a face keeps (all its points together):
       * what a checkpoint stores per face under the face's partition-
       * independent key. 0 (the default) for a law without history.
       */
      virtual unsigned int
      n_saved_values_per_face() const;

      /** Copies the history of face @p lane of @p batch into @p values. */
      virtual void
      save_face_state(unsigned int batch,
                      unsigned int lane,
                      double      *values) const;

      /** The inverse of save_face_state(), after initialize() on restart. */
      virtual void
      load_face_state(unsigned int  batch,
                      unsigned int  lane,
                      const double *values);

      /**
       * Totals this rank has accumulated (dissipated energies) whose sum
       * over the ranks the law reports; restored per rank on the same
       * number of ranks, as totals on rank 0 otherwise. Keep them as
       * ExactSum and return their state(): the entry-wise sums of states are
       * exact, so that a restart on any number of ranks continues bit for
       * bit.
       */
      virtual std::vector<double>
      rank_totals() const;

      virtual void
      set_rank_totals(const std::vector<double> &totals);

    protected:
      /**
       * Before and after the passes of one evaluation of all forces: a
       * requested record of the energies is summed by the passes between.
       */
      void
      begin_all_forces(const InterfaceSet &interfaces);
      void
      end_all_forces();

      /**
       * Whether add_forces() records normal forces when asked
       * (LawWithKernel's does).
       */
      virtual bool
      can_record_normal_forces() const;

      /**
       * The names of the energies the law's kernel integrates during a
       * step (LawWithKernel, from the law's energy_names); empty: none.
       */
      virtual std::vector<std::string>
      step_energy_names() const;

      // The energies a step records: requested, being summed, complete.
      bool                  energy_record_requested = false;
      bool                  recording_energies      = false;
      bool                  energy_record_complete  = false;
      std::vector<ExactSum> recorded_energy_sums;
      // The same for the faces' normal forces.
      bool                        normal_force_record_requested = false;
      bool                        recording_normal_forces       = false;
      bool                        normal_force_record_complete  = false;
      AlignedDoubles              recorded_normal_force_values;
      static const AlignedDoubles no_record;
    };

    /** Whether @p Law's kernel provides energy densities (LawWithKernel). */
    template <typename Law, typename = void>
    struct HasEnergyDensities : std::false_type
    {
    };

    template <typename Law>
    struct HasEnergyDensities<Law,
                              std::void_t<decltype(Law::n_energy_densities)>>
        : std::true_type
    {
    };

    /**
     * Implements add_forces() with the shared face loop for a law @p Derived
     * (derived from @p Base: InterfaceLaw, or DamageLaw for a law with
     * damage) that provides
     *   void traction(unsigned int batch, unsigned int q,
     *                 const InterfaceKernel::PointKinematics &, V traction[3]);
     *
     * A law may also provide its recoverable energies as densities per area
     * (doc/plugins.md), read from the state as traction() left it:
     *   static constexpr unsigned int n_energy_densities = N;
     *   static constexpr const char *energy_names[N] = {...};
     *   void energy_densities(unsigned int batch, unsigned int q,
     *                         const InterfaceKernel::PointKinematics &,
     *                         V density[N]) const;
     * integrate_energies() then implements its energies() (or DamageLaw's
     * stored_energies()), and a step that a history row follows integrates
     * them in its own face pass (InterfaceLaw::
     * record_energies_of_next_step()), with the same bits.
     */
    template <typename Derived, typename Base = InterfaceLaw>
    class LawWithKernel : public Base
    {
    public:
      using Base::Base;

      void
      add_forces(const InterfaceSet   &interfaces,
                 const AlignedDoubles &u,
                 AlignedDoubles       &force,
                 const unsigned int    begin,
                 const unsigned int    end) override
      {
        auto &law = static_cast<Derived &>(*this);
        // A step that a history row follows records what the row reads.
        if (this->recording_energies || this->recording_normal_forces)
          {
            constexpr unsigned int N = n_recorded_energies();
            InterfaceKernel::FaceIntegral<std::max(N, 1u)> integral;
            double *const                                  normal_forces =
              this->recorded_normal_force_values.data();
            InterfaceKernel::dispatch(
              interfaces,
              u,
              &force,
              begin,
              end,
              [&](const unsigned int                      batch,
                  const unsigned int                      q,
                  const InterfaceKernel::PointKinematics &point,
                  VectorizedDouble                        traction[3]) {
                law.traction(batch, q, point, traction);
                if constexpr (N > 0)
                  if (this->recording_energies)
                    {
                      VectorizedDouble density[N];
                      law.energy_densities(batch, q, point, density);
                      integral.add(interfaces,
                                   batch,
                                   q,
                                   density,
                                   this->recorded_energy_sums.data());
                    }
                if (this->recording_normal_forces)
                  {
                    const VectorizedDouble force_per_area =
                      InterfaceKernel::normal_opening(traction, point.normal);
                    const VectorizedDouble jxw = load(interfaces.jxw(batch, q));
                    double *const          face_forces =
                      normal_forces + std::size_t(batch) * simd_width;
                    store(face_forces,
                          load(face_forces) + force_per_area * jxw);
                  }
              });
            return;
          }
        InterfaceKernel::dispatch(
          interfaces,
          u,
          &force,
          begin,
          end,
          [&law](const unsigned int                      batch,
                 const unsigned int                      q,
                 const InterfaceKernel::PointKinematics &point,
                 VectorizedDouble                        traction[3]) {
            law.traction(batch, q, point, traction);
          });
      }

    protected:
      bool
      can_record_normal_forces() const override
      {
        return true;
      }

      /** How many energy densities the kernel records (0: none). */
      static constexpr unsigned int
      n_recorded_energies()
      {
        if constexpr (HasEnergyDensities<Derived>::value)
          return Derived::n_energy_densities;
        else
          return 0;
      }

      std::vector<std::string>
      step_energy_names() const override
      {
        if constexpr (HasEnergyDensities<Derived>::value)
          return {std::begin(Derived::energy_names),
                  std::end(Derived::energy_names)};
        else
          return {};
      }

      /**
       * The law's energies at @p u from its energy densities, by name:
       * what its energies() (or stored_energies()) returns.
       */
      std::map<std::string, ExactSum>
      integrate_energies(const InterfaceSet   &interfaces,
                         const AlignedDoubles &u) const
      {
        constexpr unsigned int N   = Derived::n_energy_densities;
        const auto            &law = static_cast<const Derived &>(*this);
        const auto totals          = InterfaceKernel::integrate_over_faces<N>(
          interfaces,
          u,
          [&](const unsigned int                      batch,
              const unsigned int                      q,
              const InterfaceKernel::PointKinematics &point,
              VectorizedDouble                        density[N]) {
            law.energy_densities(batch, q, point, density);
          });
        std::map<std::string, ExactSum> energies;
        for (unsigned int k = 0; k < N; ++k)
          energies[Derived::energy_names[k]] = totals[k];
        return energies;
      }
    };

    using Registry = PluginRegistry<InterfaceLaw>;
  } // namespace InterfaceLaws
} // namespace GrainFrac

#define GRAINFRAC_REGISTER_INTERFACE_LAW(classname, name, description) \
  GRAINFRAC_REGISTER_PLUGIN(::GrainFrac::InterfaceLaws::InterfaceLaw,  \
                            classname,                                 \
                            name,                                      \
                            description)

#endif
