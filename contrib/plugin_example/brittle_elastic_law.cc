// An example interface law, loaded from a user library with
//
//   set Additional shared libraries = libgrainfrac-example-plugins.so
//   subsection Interfaces
//     set Law = brittle elastic
//     subsection brittle elastic
//       set Tensile strength = 2e6
//     end
//   end
//
// Elastic springs (k_t in opening, k_penalty in compression, k_s in shear)
// that break for good, without softening, once the normal traction at a point
// reaches its strength, t_c times the point's Weibull factor. A broken point
// carries only contact in compression, no shear. A point dissipates what the
// discrete equations of motion lose with it in a step: the work of its
// traction over the jump increment (trapezoidal rule) less the change of its
// stored energy. That is the account the central difference scheme sees, so
// a break costs the energy balance nothing however large the jump increment
// of the breaking step (run/user_plugin: 1.6e-3 of the work, the error of the
// time integration itself). It shows
// what a law with state needs: the shared face loop (LawWithKernel), the
// interface properties every law receives (Weibull factors, initial cracks),
// damage for the output and statistics, energies, and the state a checkpoint
// keeps.

#include <grainfrac/core/error.h>
#include <grainfrac/interfaces/interface_law.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace
{
  using namespace GrainFrac;
  using V = VectorizedDouble;

  class BrittleElasticLaw
      : public InterfaceLaws::LawWithKernel<BrittleElasticLaw>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Tensile strength",
                        "10e6",
                        dealii::Patterns::Double(0),
                        "t_c, the normal traction at which a point breaks "
                        "(Pa), scaled by the point's Weibull factor.");
    }

    void
    parse_parameters(dealii::ParameterHandler &prm) override
    {
      tensile_strength = prm.get_double("Tensile strength");
      require(tensile_strength > 0,
              "Interfaces/brittle elastic/Tensile strength must be positive "
              "(Pa).");
    }

    void
    initialize(const InterfaceSet &interfaces) override
    {
      // One strength for every interface: refuse a file that gives its
      // interfaces types, rather than ignore them.
      require(interfaces.properties().parameters().n_types_named() == 1,
              "Interfaces/Interface types: the brittle elastic law has one "
              "tensile strength for every interface type.");
      set = &interfaces;
      broken.assign(std::size_t(interfaces.n_batches()) * points * W, 0.);
      previous_jump.assign(3 * broken.size(), 0.);
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < W; ++l)
          if (interfaces.properties().initially_cracked(b, l))
            for (unsigned int q = 0; q < points; ++q)
              broken[index(b, q) + l] = 1;
      dissipated = ExactSum();
    }

    /** Called by the shared face loop for simd_width faces at once. */
    void
    traction(const unsigned int                      b,
             const unsigned int                      q,
             const InterfaceKernel::PointKinematics &p,
             V                                       t[3])
    {
      double *const last = previous_jump.data() + 3 * index(b, q);
      V             last_jump[3];
      for (unsigned int c = 0; c < 3; ++c)
        last_jump[c] = load(last + c * W);
      const V was_intact = 1. - load(broken.data() + index(b, q));

      // A point breaks when its normal traction reaches its strength.
      const V opening = InterfaceKernel::normal_opening(p.jump, p.normal);
      const V strength =
        tensile_strength * load(set->properties().strength_factors(b, q));
      for (unsigned int l = 0; l < W; ++l)
        if (p.k_t[l] * opening[l] >= strength[l])
          broken[index(b, q) + l] = 1;
      const V intact = 1. - load(broken.data() + index(b, q));

      // What the springs lose in this step is dissipated: the work of the
      // traction over the jump increment (trapezoidal rule, the account the
      // central difference scheme sees) less the change of stored energy.
      // A breaking point loses its stored energy and the work of the step.
      // Otherwise it is zero, but for the step in which the opening changes
      // sign: the normal spring switches between k_t (or none) and
      // k_penalty at zero opening, and the trapezoidal rule books the
      // small kink (the cohesive law does the same).
      V       last_t[3];
      const V last_energy = springs(p, last_jump, was_intact, last_t);
      const V energy      = springs(p, p.jump, intact, t);
      V       work        = {};
      for (unsigned int c = 0; c < 3; ++c)
        work += 0.5 * (last_t[c] + t[c]) * (p.jump[c] - last_jump[c]);
      dissipated.add_lanes((work - (energy - last_energy)) *
                           load(set->jxw(b, q)) * load(set->count_weight(b)));
      for (unsigned int c = 0; c < 3; ++c)
        store(last + c * W, p.jump[c]);
    }

    // Sums exact over the faces (ExactSum), so that the totals do not
    // depend on how the faces are split over the ranks.
    std::map<std::string, ExactSum>
    energies(const InterfaceSet   &interfaces,
             const AlignedDoubles &u) const override
    {
      const auto stored = InterfaceKernel::integrate_over_faces<1>(
        interfaces,
        u,
        [&](const unsigned int                      b,
            const unsigned int                      q,
            const InterfaceKernel::PointKinematics &p,
            V                                       density[1]) {
          const V intact = 1. - load(broken.data() + index(b, q));
          V       t[3];
          density[0] = springs(p, p.jump, intact, t);
        });
      return {{"interface_energy", stored[0]},
              {"fracture_dissipation", dissipated}};
    }

    // --- damage, for crack statistics, solution.pvd and cracks.pvd -------

    bool
    has_damage() const override
    {
      return true;
    }

    std::vector<double>
    face_damage(const InterfaceSet &interfaces) const override
    {
      std::vector<double> damage(std::size_t(interfaces.n_batches()) * W, 0.);
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int q = 0; q < points; ++q)
          for (unsigned int l = 0; l < W; ++l)
            damage[std::size_t(b) * W + l] =
              std::max(damage[std::size_t(b) * W + l], broken[index(b, q) + l]);
      return damage;
    }

    DamageStatistics
    damage_statistics(const InterfaceSet &interfaces) const override
    {
      DamageStatistics statistics;
      const auto       damage = face_damage(interfaces);
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < W; ++l)
          if (interfaces.count_weight(b)[l] > 0 &&
              damage[std::size_t(b) * W + l] > 0)
            (interfaces.properties().initially_cracked(b, l)
               ? statistics.initial_cracks
               : statistics.tensile_cracks) += 1;
      return statistics;
    }

    PointState
    point_state(const unsigned int b,
                const unsigned int q,
                const unsigned int l) const override
    {
      const double d = broken[index(b, q) + l];
      return {d,
              d > 0 ? (set->properties().initially_cracked(b, l) ? 3. : 1.)
                    : 0.};
    }

    // --- what a checkpoint keeps -----------------------------------------

    unsigned int
    n_saved_values_per_face() const override
    {
      return 4 * points; // broken and the last jump (3) per point
    }

    void
    save_face_state(const unsigned int b,
                    const unsigned int l,
                    double            *values) const override
    {
      for (unsigned int q = 0; q < points; ++q)
        {
          values[4 * q] = broken[index(b, q) + l];
          for (unsigned int c = 0; c < 3; ++c)
            values[4 * q + 1 + c] = previous_jump[3 * index(b, q) + c * W + l];
        }
    }

    void
    load_face_state(const unsigned int b,
                    const unsigned int l,
                    const double      *values) override
    {
      for (unsigned int q = 0; q < points; ++q)
        {
          broken[index(b, q) + l] = values[4 * q];
          for (unsigned int c = 0; c < 3; ++c)
            previous_jump[3 * index(b, q) + c * W + l] = values[4 * q + 1 + c];
        }
    }

    std::vector<double>
    rank_totals() const override
    {
      return dissipated.state();
    }

    void
    set_rank_totals(const std::vector<double> &totals) override
    {
      // The state of this rank, or on a resume on another number of ranks,
      // the entry-wise sum of all of them (exact) on rank 0, zeros elsewhere.
      dissipated.set_state(totals);
    }

  private:
    /**
     * The springs at @p jump: the traction @p t and the stored energy per
     * area. Intact (1): k_t in opening, k_penalty in compression, k_s in
     * shear; broken (0): contact only.
     */
    static V
    springs(const InterfaceKernel::PointKinematics &p,
            const V                                 jump[3],
            const V                                 intact,
            V                                       t[3])
    {
      const V opening = InterfaceKernel::normal_opening(jump, p.normal);
      V       shear[3];
      InterfaceKernel::shear_jump(jump, p.normal, opening, shear);
      const V k_n = select_non_negative(opening, intact * p.k_t, p.k_penalty);
      V       shear2 = {};
      for (unsigned int c = 0; c < 3; ++c)
        {
          t[c] = k_n * opening * p.normal[c] + intact * p.k_s * shear[c];
          shear2 += shear[c] * shear[c];
        }
      return 0.5 * (k_n * opening * opening + intact * p.k_s * shear2);
    }

    static constexpr unsigned int W      = simd_width;
    static constexpr unsigned int points = InterfaceSet::points_per_face;

    static std::size_t
    index(const unsigned int b, const unsigned int q)
    {
      return (std::size_t(b) * points + q) * W;
    }

    double              tensile_strength = 0;
    const InterfaceSet *set              = nullptr;
    AlignedDoubles      broken;   // 0 or 1: [(b * 4 + q) * W + l]
    AlignedDoubles previous_jump; // [[u]]_(n-1): [3 (b * 4 + q) W + c W + l]
    ExactSum       dissipated;    // J, this rank
  };
} // namespace

GRAINFRAC_REGISTER_INTERFACE_LAW(
  BrittleElasticLaw,
  "brittle elastic",
  "Elastic interfaces that break without softening when the normal traction "
  "reaches t_c (example plugin).")
