#include <deal.II/base/numbers.h>
#include <deal.II/base/utilities.h>

#include <grainfrac/core/error.h>
#include <grainfrac/interfaces/mixed_mode_cohesive_law.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace GrainFrac
{
  namespace InterfaceLaws
  {
    namespace
    {
      double
      tan_degrees(const double angle)
      {
        return std::tan(angle * dealii::numbers::PI / 180.);
      }
    } // namespace

    MixedModeCohesiveLaw::MixedModeCohesiveLaw()
        : LawWithKernel(n_state_variables,
                        {"fracture_dissipation_tension",
                         "fracture_dissipation_shear",
                         "friction_dissipation"})
    {
    }

    void
    MixedModeCohesiveLaw::declare_parameters(dealii::ParameterHandler &prm)
    {
      const dealii::Patterns::List positive_values(dealii::Patterns::Double(0),
                                                   1);
      const dealii::Patterns::List angles(dealii::Patterns::Double(0, 89), 1);
      const std::string            per_type =
        " One value, or a comma-separated list with one per interface type.";
      prm.declare_entry("Tensile strength",
                        "10e6",
                        positive_values,
                        "t_c, the normal traction at which damage starts in "
                        "pure opening (Pa)." +
                          per_type);
      prm.declare_entry("Cohesion",
                        "30e6",
                        positive_values,
                        "c_c of the Mohr-Coulomb shear strength "
                        "c_c + sigma_n tan(phi_c) (Pa)." +
                          per_type);
      prm.declare_entry("Friction angle",
                        "35",
                        angles,
                        "phi_c of the shear strength (degrees)." + per_type);
      prm.declare_entry("Residual friction angle",
                        "35",
                        angles,
                        "phi_r of the Coulomb friction on a failed interface "
                        "(degrees)." +
                          per_type);
      prm.declare_entry("Mode I fracture energy",
                        "50",
                        positive_values,
                        "G_I, the energy per area that pure opening "
                        "dissipates (J/m^2)." +
                          per_type);
      prm.declare_entry("Mode II fracture energy",
                        "250",
                        positive_values,
                        "G_II, the energy per area that pure shear dissipates "
                        "(J/m^2)." +
                          per_type);
      prm.declare_entry("Propagation criterion",
                        "power law",
                        dealii::Patterns::Selection(
                          "power law|benzeggagh-kenane"),
                        "How the final separation of a mixed mode interpolates "
                        "between G_I and G_II: the power law (G_I/G_Ic)^a + "
                        "(G_II/G_IIc)^a = 1, or Benzeggagh-Kenane.");
      prm.enter_subsection("Weibull");
      prm.declare_entry("Scaled strengths",
                        "tensile strength and cohesion",
                        dealii::Patterns::Selection(
                          "tensile strength and cohesion|tensile strength"),
                        "Which strengths the Weibull factor of the point "
                        "(Interfaces/Weibull) scales.");
      prm.declare_entry(
        "Fracture energies",
        "scale with strength",
        dealii::Patterns::Selection("scale with strength|fixed"),
        "`scale with strength': G_I and G_II scale with the factor, "
        "so the final separations stay fixed. `fixed': the energies "
        "do not change.");
      prm.leave_subsection();
      prm.declare_entry("Propagation exponent",
                        "1",
                        dealii::Patterns::Double(0),
                        "a of the power law, or eta of Benzeggagh-Kenane "
                        "(dimensionless).");
    }

    void
    MixedModeCohesiveLaw::parse_parameters(dealii::ParameterHandler &prm)
    {
      const std::string where  = "Interfaces/" + name + "/";
      const auto        values = parse_per_type_entries(prm,
                                                 {"Tensile strength",
                                                         "Cohesion",
                                                         "Friction angle",
                                                         "Residual friction angle",
                                                         "Mode I fracture energy",
                                                         "Mode II fracture energy"});
      types.clear();
      for (std::size_t t = 0; t < values.size(); ++t)
        {
          const auto &value = values[t];
          types.push_back(InterfaceType{value[0],
                                        value[1],
                                        tan_degrees(value[2]),
                                        tan_degrees(value[3]),
                                        value[4],
                                        value[5]});
          const std::string type_name =
            values.size() == 1 ? ""
                               : " (interface type " + std::to_string(t) + ")";
          require(types.back().tensile_strength > 0,
                  where + "Tensile strength must be positive (Pa)" + type_name +
                    ".");
          require(types.back().cohesion > 0,
                  where + "Cohesion must be positive (Pa)" + type_name + ".");
          require(types.back().mode_I_energy > 0 &&
                    types.back().mode_II_energy > 0,
                  where +
                    "Mode I and Mode II fracture energy must be positive "
                    "(J/m^2)" +
                    type_name + ".");
        }

      benzeggagh_kenane =
        prm.get("Propagation criterion") == "benzeggagh-kenane";
      propagation_exponent = prm.get_double("Propagation exponent");
      linear_propagation   = propagation_exponent == 1;
      prm.enter_subsection("Weibull");
      scale_cohesion =
        prm.get("Scaled strengths") == "tensile strength and cohesion";
      scale_energies = prm.get("Fracture energies") == "scale with strength";
      prm.leave_subsection();
      require(propagation_exponent > 0,
              where + "Propagation exponent must be positive.");
    }

    void
    MixedModeCohesiveLaw::traction(
      const unsigned int                      batch,
      const unsigned int                      q,
      const InterfaceKernel::PointKinematics &point,
      V                                       result[3])
    {
      // The state of a batch of points is 416 bytes (13 values a lane),
      // which the elastic path reads in part; perf put a fifth of
      // advance_batch() on the first load of it, waiting for memory. The state
      // and the strength factors of the same point two batches ahead are asked
      // for now.
      constexpr unsigned int ahead = 2;
      if (batch + ahead < interface_set->n_batches())
        {
          const double *next =
            state_values.data() + state_index(batch + ahead, q, 0);
          constexpr std::size_t block_bytes =
            n_state_variables * simd_width * sizeof(double);
          for (std::size_t offset = 0; offset < block_bytes; offset += 64)
            __builtin_prefetch(reinterpret_cast<const char *>(next) + offset,
                               1);
          __builtin_prefetch(reinterpret_cast<const char *>(next) +
                               block_bytes - 1,
                             1);
          __builtin_prefetch(
            interface_set->properties().strength_factors(batch + ahead, q));
        }
      // The face loop calls this for q = 0 .. 3 of a batch in order, so the
      // dissipation is summed over each face and then exactly, as every
      // face integral is; adding every point exactly took a fifth of a step
      // with every interface damaged.
      V dissipated[3];
      if (advance_batch(batch,
                        q,
                        point,
                        state_values.data() + state_index(batch, q, 0),
                        result,
                        dissipated))
        dissipation_integral.add_weighted(q, dissipated, dissipation_totals());
      else
        dissipation_integral.add_nothing(q, dissipation_totals());
    }

    bool
    MixedModeCohesiveLaw::advance_batch(
      const unsigned int                      batch,
      const unsigned int                      q,
      const InterfaceKernel::PointKinematics &point,
      double *const                           state,
      V                                       result[3],
      V                                       dissipated[3]) const
    {
      constexpr unsigned int W = simd_width;

      // The elastic path: a lane intact and inside the onset surface
      // (<delta_n> / delta_n0)^2 + (delta_s / delta_s0)^2 <= 1, which is
      // kappa <= onset for the current mode mix, since onset^2 =
      // delta_eff^2 / that sum. The largest separation so far must be inside
      // it too, or an unloaded point would miss damage at a new mode mix.
      const V damage_now = load(state + damage * W);
      // Extrinsic points have no elastic path: all take the whole law.
      Mask elastic = (damage_now == 0.) & (V{} == broadcast(extrinsic_flag()));
      // Set below whenever a lane can be elastic. Not zero-initialised: GCC
      // clears such an array with rep stos, whose stores the vector code
      // then waited for (a fifth of this function's time).
      V elastic_result[3], elastic_kappa = V{};
      if (!all_lanes(elastic == 0))
        {
          const V normal_jump =
            InterfaceKernel::normal_opening(point.jump, point.normal);
          V shear[3];
          InterfaceKernel::shear_jump(point.jump,
                                      point.normal,
                                      normal_jump,
                                      shear);
          const V shear2 =
            shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2];
          const V opening = max(normal_jump, V{}),
                  contact = point.k_penalty * max(-normal_jump, V{});
          V tensile_strength_here, cohesion_here, tan_friction_here;
          if (types.size() == 1)
            {
              tensile_strength_here = broadcast(types[0].tensile_strength);
              cohesion_here         = broadcast(types[0].cohesion);
              tan_friction_here     = broadcast(types[0].tan_friction);
            }
          else
            for (unsigned int l = 0; l < W; ++l)
              {
                const auto &type =
                  types[interface_set->properties().type(batch, l)];
                tensile_strength_here[l] = type.tensile_strength;
                cohesion_here[l]         = type.cohesion;
                tan_friction_here[l]     = type.tan_friction;
              }
          const V factor =
            load(interface_set->properties().strength_factors(batch, q));
          tensile_strength_here *= factor;
          if (scale_cohesion)
            cohesion_here *= factor;
          const V shear_strength = cohesion_here + contact * tan_friction_here;
          const V normal_ratio   = opening * point.k_t / tensile_strength_here;
          const V shear_ratio2   = shear2 * (point.k_s * point.k_s) /
                                 (shear_strength * shear_strength);
          const V onset_measure = normal_ratio * normal_ratio + shear_ratio2;
          const V effective2    = opening * opening + shear2;
          const V kappa_old     = load(state + kappa * W);
          const V kappa2        = max(kappa_old * kappa_old, effective2);
          elastic = elastic & (kappa2 * onset_measure <= effective2) &
                    ((effective2 > 0.) | (kappa_old == 0.));
          elastic_kappa =
            effective2 > kappa_old * kappa_old ? sqrt(effective2) : kappa_old;
          for (unsigned int c = 0; c < 3; ++c)
            elastic_result[c] =
              point.k_s * shear[c] +
              (point.k_t * opening - contact) * point.normal[c];
          if (all_lanes(elastic))
            {
              store(state + kappa * W, elastic_kappa);
              for (unsigned int c = 0; c < 3; ++c)
                {
                  store(state + (previous_jump_x + c) * W, point.jump[c]);
                  result[c] = elastic_result[c];
                }
              return false;
            }
        }
      if (all_lanes(elastic == 0))
        {
          inelastic_traction(
            batch, q, point, elastic, state, result, dissipated);
          return true;
        }
      // A batch with both: the general law for all lanes, after which the
      // elastic lanes get what the elastic path gives them, state included,
      // so that no point's result depends on the points that share its
      // batch (which depends on the partition).
      V saved[n_state_variables];
      for (unsigned int v = 0; v < n_state_variables; ++v)
        saved[v] = load(state + v * W);
      inelastic_traction(batch, q, point, elastic, state, result, dissipated);
      saved[kappa] = elastic_kappa;
      for (unsigned int c = 0; c < 3; ++c)
        {
          saved[previous_jump_x + c] = point.jump[c];
          result[c]                  = elastic ? elastic_result[c] : result[c];
        }
      for (unsigned int v = 0; v < n_state_variables; ++v)
        store(state + v * W, elastic ? saved[v] : load(state + v * W));
      return true;
    }

    namespace
    {
      // The law below is written once for a Number that is either double
      // (one point) or VectorizedDouble (a batch of points, one per lane),
      // with selects instead of branches. These give both the same spelling.
      inline double
      select(const bool condition, const double if_true, const double if_false)
      {
        return condition ? if_true : if_false;
      }

      template <typename Mask>
      inline VectorizedDouble
      select(const Mask             condition,
             const VectorizedDouble if_true,
             const VectorizedDouble if_false)
      {
        return condition ? if_true : if_false;
      }

      inline double
      max(const double a, const double b)
      {
        return std::max(a, b);
      }

      inline double
      min(const double a, const double b)
      {
        return std::min(a, b);
      }

      inline double
      sqrt(const double a)
      {
        return std::sqrt(a);
      }

      using GrainFrac::max;
      using GrainFrac::min;
      using GrainFrac::sqrt;

      inline double
      power(const double base, const double exponent)
      {
        return std::pow(base, exponent);
      }

      inline VectorizedDouble
      power(const VectorizedDouble base, const double exponent)
      {
        VectorizedDouble result;
        for (unsigned int l = 0; l < simd_width; ++l)
          result[l] = std::pow(base[l], exponent);
        return result;
      }

      inline void
      read(const double *pointer, double &value)
      {
        value = *pointer;
      }

      inline void
      read(const double *pointer, VectorizedDouble &value)
      {
        value = load(pointer);
      }

      inline void
      write(double *pointer, const double value)
      {
        *pointer = value;
      }

      inline void
      write(double *pointer, const VectorizedDouble value)
      {
        store(pointer, value);
      }

      /** Whether the condition holds for the point, or for any lane. */
      inline bool
      any_lane(const bool condition)
      {
        return condition;
      }

      template <typename Mask>
      inline bool
      any_lane(const Mask condition)
      {
        return !all_lanes(condition == 0);
      }
    } // namespace

    template <typename Number>
    Number
    MixedModeCohesiveLaw::benzeggagh_kenane_energy(
      const PointData<Number> &p,
      const Number             shear_ratio) const
    {
      return p.mode_I_energy + (p.mode_II_energy - p.mode_I_energy) *
                                 (linear_propagation
                                    ? shear_ratio
                                    : power(shear_ratio, propagation_exponent));
    }

    template <typename Number>
    void
    MixedModeCohesiveLaw::evaluate(const PointData<Number> &p,
                                   double *const            state,
                                   const std::size_t        stride,
                                   Number                   traction[3],
                                   Number                   dissipated[3]) const
    {
      const Number zero = Number{}, one = zero + 1.;
      const Number normal_jump =
        InterfaceKernel::normal_opening(p.jump, p.normal);
      Number shear[3];
      InterfaceKernel::shear_jump(p.jump, p.normal, normal_jump, shear);
      const Number shear2 =
        shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2];
      const Number opening = max(normal_jump, zero);
      const Number closing = max(-normal_jump, zero);
      const Number contact = p.k_penalty * closing; // sigma_n

      Number kappa_old, damage_old, mode, slip[3], last_jump[3],
        last_traction[3], last_energy;
      read(state + kappa * stride, kappa_old);
      read(state + damage * stride, damage_old);
      read(state + failure_mode * stride, mode);
      read(state + previous_stored_energy * stride, last_energy);
      for (unsigned int c = 0; c < 3; ++c)
        {
          read(state + (slip_x + c) * stride, slip[c]);
          read(state + (previous_jump_x + c) * stride, last_jump[c]);
          read(state + (previous_traction_x + c) * stride, last_traction[c]);
        }

      // Traction and stored energy of the last step. An intact point may
      // have come through the elastic path, which keeps only the jump: both
      // follow from it.
      // An extrinsic point keeps its traction and energy from the start
      // (the traction of its insertion); an intrinsic one may have come
      // through the elastic path.
      const auto   was_intact = (damage_old == 0.) & (zero == extrinsic_flag());
      const Number old_normal =
        InterfaceKernel::normal_opening(last_jump, p.normal);
      const Number old_opening = max(old_normal, zero),
                   old_closing = max(-old_normal, zero);
      Number old_traction[3], old_shear2 = zero;
      for (unsigned int c = 0; c < 3; ++c)
        {
          const Number s = last_jump[c] - old_normal * p.normal[c];
          old_shear2 += s * s;
          old_traction[c] = select(was_intact,
                                   p.k_s * s + (p.k_t * old_opening -
                                                p.k_penalty * old_closing) *
                                                 p.normal[c],
                                   last_traction[c]);
        }
      const Number old_energy =
        select(was_intact,
               0.5 *
                 (p.k_t * old_opening * old_opening +
                  p.k_penalty * old_closing * old_closing + p.k_s * old_shear2),
               last_energy);

      const Number elastic_normal = p.k_t * opening * opening;
      const Number elastic_shear  = p.k_s * shear2;
      const Number elastic_sum    = elastic_normal + elastic_shear;

      // Softening: a batch whose points have all failed skips it, and a
      // batch with no failed point skips the friction below. The selects
      // give each lane the same bits either way, so that no point's result
      // depends on the points beside it in the batch.
      const auto softening  = damage_old < 1.;
      Number     kappa_new  = kappa_old;
      Number     damage_new = damage_old;
      Number     cohesive_traction[3];
      Number     cohesive_energy = zero;
      Number     tension_weight = elastic_normal, shear_weight = elastic_shear;
      for (unsigned int c = 0; c < 3; ++c)
        cohesive_traction[c] = zero;
      if (extrinsic && any_lane(softening))
        {
          // The extrinsic branch (doc/method.md, "Extrinsic insertion"): no
          // elastic part; from its insertion the point softens linearly in
          // the largest effective separation kappa, t = (1 - D) / kappa
          // (t_c <delta_n> n + S delta_s) with S = c + sigma_n tan(phi),
          // D = kappa / delta_c, so that on loading the traction lies on
          // the onset surface scaled by (1 - D) and, on a radial path, the
          // work to D = 1 is the fracture energy of the mode mix. Unloading
          // is secant, capped by k_t and k_s so that the stable step of the
          // interfaces bounds it. Until the point first separates it holds
          // the traction it was inserted with.
          const Number shear_strength = p.cohesion + contact * p.tan_friction;
          const Number effective2     = opening * opening + shear2;
          const Number effective      = sqrt(effective2);
          const auto   separated      = effective2 > 0.;
          tension_weight              = p.tensile_strength * opening * opening;
          shear_weight                = shear_strength * shear2;
          Number       final_separation;
          const Number weight_sum = tension_weight + shear_weight;
          if (benzeggagh_kenane)
            {
              const Number energy = benzeggagh_kenane_energy(
                p, select(weight_sum > 0., shear_weight / weight_sum, one));
              final_separation =
                2. * effective2 * energy / select(separated, weight_sum, one);
            }
          else if (linear_propagation)
            final_separation = 2. * effective2 /
                               select(separated,
                                      tension_weight / p.mode_I_energy +
                                        shear_weight / p.mode_II_energy,
                                      one);
          else
            final_separation =
              2. * effective2 *
              power(select(separated,
                           power(tension_weight / p.mode_I_energy,
                                 propagation_exponent) +
                             power(shear_weight / p.mode_II_energy,
                                   propagation_exponent),
                           one),
                    -1. / propagation_exponent);
          final_separation = select(separated,
                                    final_separation,
                                    2. * p.mode_II_energy / shear_strength);
          kappa_new = select(softening, max(kappa_old, effective), kappa_old);
          const Number candidate =
            min(one, kappa_new / max(final_separation, zero + 1e-300));
          damage_new              = select(softening & separated,
                              max(damage_old, candidate),
                              damage_old);
          const Number intact     = one - damage_new;
          const Number safe_kappa = select(kappa_new > 0., kappa_new, one);
          // The secant, capped by k_t and k_s: below the separation at
          // which the cap acts (t_c / k_t, the intrinsic onset) the point
          // is elastic, so that a face that has barely opened neither
          // chatters nor asks for a step shorter than the interfaces' own.
          const Number normal_stiffness =
            min(intact * p.tensile_strength / safe_kappa, p.k_t);
          const Number shear_stiffness =
            min(intact * shear_strength / safe_kappa, p.k_s);
          // Held: the jump is still exactly zero (the copies were tied up
          // to this step). A point that closes before it ever separates
          // has contact only.
          const auto held = (kappa_new == 0.) & (closing == 0.);
          for (unsigned int c = 0; c < 3; ++c)
            cohesive_traction[c] =
              select(held,
                     last_traction[c],
                     shear_stiffness * shear[c] +
                       (normal_stiffness * opening - contact) * p.normal[c]);
          cohesive_energy = select(held,
                                   zero,
                                   0.5 * (normal_stiffness * opening * opening +
                                          shear_stiffness * shear2)) +
                            0.5 * p.k_penalty * closing * closing;
        }
      else if (any_lane(softening))
        {
          // Onset and final separation of the current mode mix. With
          // q = (<delta_n> / delta_ct)^2 + (delta_s / delta_c)^2 the
          // quadratic onset is delta_0 = delta_eff / sqrt(q), and beta =
          // delta_s / <delta_n> is eliminated so that pure shear needs no
          // special case.
          const Number shear_strength  = p.cohesion + contact * p.tan_friction;
          const Number critical_normal = p.tensile_strength / p.k_t;
          const Number critical_shear  = shear_strength / p.k_s;
          const Number effective2      = opening * opening + shear2;
          const Number effective       = sqrt(effective2);
          const auto   separated       = effective2 > 0.;
          const Number normal_ratio    = opening / critical_normal;
          const Number onset_measure =
            normal_ratio * normal_ratio +
            shear2 / (critical_shear * critical_shear);
          const Number onset =
            select(separated, sqrt(effective2 / onset_measure), critical_shear);
          Number final_separation;
          if (benzeggagh_kenane)
            {
              const Number energy = benzeggagh_kenane_energy(
                p, select(elastic_sum > 0., elastic_shear / elastic_sum, one));
              final_separation =
                2. * effective2 * energy / (onset * elastic_sum);
            }
          else if (linear_propagation)
            // a = 1, the default: no pow() (tens of ns each).
            final_separation = 2. * effective2 /
                               (onset * (elastic_normal / p.mode_I_energy +
                                         elastic_shear / p.mode_II_energy));
          else
            final_separation = 2. * effective2 / onset *
                               power(power(elastic_normal / p.mode_I_energy,
                                           propagation_exponent) +
                                       power(elastic_shear / p.mode_II_energy,
                                             propagation_exponent),
                                     -1. / propagation_exponent);
          final_separation = select(separated,
                                    final_separation,
                                    2. * p.mode_II_energy / shear_strength);
          // Under very high confinement the softening branch vanishes: the
          // point then fails as soon as it reaches the onset.
          final_separation = max(final_separation, onset * (1 + 1e-12));

          // Damage from the largest separation so far; it never decreases.
          kappa_new = select(softening, max(kappa_old, effective), kappa_old);
          const Number candidate =
            min(one,
                final_separation * (kappa_new - onset) /
                  (kappa_new * (final_separation - onset)));
          damage_new = select(softening & (kappa_new > onset),
                              max(damage_old, candidate),
                              damage_old);
          // Intact or softening: the secant law with penalty contact.
          const Number intact = one - damage_new;
          for (unsigned int c = 0; c < 3; ++c)
            cohesive_traction[c] =
              intact * p.k_s * shear[c] +
              (intact * p.k_t * opening - contact) * p.normal[c];
          cohesive_energy =
            0.5 * intact * elastic_sum + 0.5 * p.k_penalty * closing * closing;
        }

      // A point that fails in this step: its mode, and friction from the
      // current shear separation.
      const auto fails = softening & (damage_new >= 1.);
      mode             = select(fails,
                    select(opening >= sqrt(shear2),
                           zero + tensile_crack,
                           zero + shear_crack),
                    mode);
      for (unsigned int c = 0; c < 3; ++c)
        slip[c] = select(fails, shear[c], slip[c]);

      // A crack: contact in compression, Coulomb friction in shear, by an
      // elastic predictor and a return to the friction cone; the slip stays
      // in the current tangent plane.
      const auto broken = damage_new >= 1.;
      Number     energy = cohesive_energy;
      for (unsigned int c = 0; c < 3; ++c)
        traction[c] = cohesive_traction[c];
      if (any_lane(broken))
        {
          const Number slip_normal = slip[0] * p.normal[0] +
                                     slip[1] * p.normal[1] +
                                     slip[2] * p.normal[2];
          Number trial[3], trial2 = zero;
          for (unsigned int c = 0; c < 3; ++c)
            {
              trial[c] = p.k_s * (shear[c] - slip[c]) +
                         p.k_s * slip_normal * p.normal[c];
              trial2 += trial[c] * trial[c];
            }
          const Number trial_size = sqrt(trial2);
          const Number limit      = p.tan_residual_friction * contact;
          const auto   slides     = broken & (trial_size > limit);
          const Number scale      = select(slides, limit / trial_size, one);
          const Number excess =
            select(slides, (trial_size - limit) / p.k_s, zero);
          for (unsigned int c = 0; c < 3; ++c)
            slip[c] =
              select(slides, slip[c] + excess * trial[c] / trial_size, slip[c]);
          const Number stuck = trial_size * scale;
          const Number crack_energy =
            0.5 * stuck * stuck / p.k_s + 0.5 * p.k_penalty * closing * closing;
          for (unsigned int c = 0; c < 3; ++c)
            traction[c] = select(broken,
                                 trial[c] * scale - contact * p.normal[c],
                                 cohesive_traction[c]);
          energy = select(broken, crack_energy, cohesive_energy);
        }

      // Dissipation of the step: the work of the traction over the jump
      // increment less the change of stored energy (zero to round-off while
      // the point is elastic); fracture before failure, split by the share
      // of k_t <delta_n>^2 in the elastic energy, friction after.
      Number work = zero;
      for (unsigned int c = 0; c < 3; ++c)
        work +=
          0.5 * (old_traction[c] + traction[c]) * (p.jump[c] - last_jump[c]);
      const Number dissipation  = work - (energy - old_energy);
      const Number weight_total = tension_weight + shear_weight;
      const Number tension_share =
        select(weight_total > 0., tension_weight / weight_total, zero);
      dissipated[0] = select(softening, tension_share * dissipation, zero);
      dissipated[1] =
        select(softening, (one - tension_share) * dissipation, zero);
      dissipated[2] = select(softening, zero, dissipation);

      write(state + kappa * stride, kappa_new);
      write(state + damage * stride, damage_new);
      write(state + failure_mode * stride, mode);
      write(state + previous_stored_energy * stride, energy);
      for (unsigned int c = 0; c < 3; ++c)
        {
          write(state + (slip_x + c) * stride, slip[c]);
          write(state + (previous_jump_x + c) * stride, p.jump[c]);
          write(state + (previous_traction_x + c) * stride, traction[c]);
        }
    }

    template <typename Number>
    void
    MixedModeCohesiveLaw::scale_strengths(PointData<Number> &p,
                                          const Number       factor) const
    {
      p.tensile_strength *= factor;
      if (scale_cohesion)
        p.cohesion *= factor;
      if (scale_energies)
        {
          p.mode_I_energy *= factor;
          p.mode_II_energy *= factor;
        }
    }

    void
    MixedModeCohesiveLaw::inelastic_traction(
      const unsigned int                      batch,
      const unsigned int                      q,
      const InterfaceKernel::PointKinematics &point,
      const Mask                              elastic,
      double *const                           state,
      V                                       result[3],
      V                                       dissipated[3]) const
    {
      constexpr unsigned int W = simd_width;
      PointData<V>           p;
      for (unsigned int c = 0; c < 3; ++c)
        {
          p.jump[c]   = point.jump[c];
          p.normal[c] = point.normal[c];
        }
      p.k_t       = point.k_t;
      p.k_s       = point.k_s;
      p.k_penalty = point.k_penalty;
      // One type: broadcasts; filling the lanes one by one goes through
      // memory, and the vector loads that follow wait for those stores.
      if (types.size() == 1)
        {
          const auto &type        = types[0];
          p.tensile_strength      = broadcast(type.tensile_strength);
          p.cohesion              = broadcast(type.cohesion);
          p.tan_friction          = broadcast(type.tan_friction);
          p.tan_residual_friction = broadcast(type.tan_residual_friction);
          p.mode_I_energy         = broadcast(type.mode_I_energy);
          p.mode_II_energy        = broadcast(type.mode_II_energy);
        }
      else
        for (unsigned int l = 0; l < W; ++l)
          {
            const auto &type =
              types[interface_set->properties().type(batch, l)];
            p.tensile_strength[l]      = type.tensile_strength;
            p.cohesion[l]              = type.cohesion;
            p.tan_friction[l]          = type.tan_friction;
            p.tan_residual_friction[l] = type.tan_residual_friction;
            p.mode_I_energy[l]         = type.mode_I_energy;
            p.mode_II_energy[l]        = type.mode_II_energy;
          }
      scale_strengths(
        p, load(interface_set->properties().strength_factors(batch, q)));
      evaluate(p, state, W, result, dissipated);
      // Elastic lanes dissipate nothing (the general law may leave a
      // rounding error there); the others are summed exactly, point by point.
      const V area = elastic ? V{}
                             : load(interface_set->jxw(batch, q)) *
                                 load(interface_set->count_weight(batch));
      for (unsigned int i = 0; i < 3; ++i)
        dissipated[i] *= area;
    }

    MixedModeCohesiveLaw::Dissipation
    MixedModeCohesiveLaw::evaluate_point(const PointInput &input,
                                         double *const     state,
                                         const std::size_t stride,
                                         double            traction[3]) const
    {
      const InterfaceType &type = types[input.type];
      PointData<double>    p;
      for (unsigned int c = 0; c < 3; ++c)
        {
          p.jump[c]   = input.jump[c];
          p.normal[c] = input.normal[c];
        }
      p.k_t                   = input.k_t;
      p.k_s                   = input.k_s;
      p.k_penalty             = input.k_penalty;
      p.tensile_strength      = type.tensile_strength;
      p.cohesion              = type.cohesion;
      p.tan_friction          = type.tan_friction;
      p.tan_residual_friction = type.tan_residual_friction;
      p.mode_I_energy         = type.mode_I_energy;
      p.mode_II_energy        = type.mode_II_energy;
      scale_strengths(p, input.strength_factor);
      double dissipated[3];
      evaluate(p, state, stride, traction, dissipated);
      return {dissipated[0], dissipated[1], dissipated[2]};
    }

    MixedModeCohesiveLaw::PointInput
    MixedModeCohesiveLaw::point_input(
      const unsigned int                      batch,
      const unsigned int                      q,
      const unsigned int                      lane,
      const InterfaceKernel::PointKinematics &point) const
    {
      PointInput input;
      for (unsigned int c = 0; c < 3; ++c)
        {
          input.jump[c]   = point.jump[c][lane];
          input.normal[c] = point.normal[c][lane];
        }
      input.k_t              = point.k_t[lane];
      input.k_s              = point.k_s[lane];
      input.k_penalty        = point.k_penalty[lane];
      const auto &properties = interface_set->properties();
      input.strength_factor  = properties.strength_factor(batch, q, lane);
      input.type             = properties.type(batch, lane);
      return input;
    }

    template <typename Visitor>
    void
    MixedModeCohesiveLaw::evaluate_state_copies(
      const InterfaceSet      &interfaces,
      const AlignedDoubles    &u,
      const std::vector<bool> &selected,
      Visitor                &&visitor) const
    {
      constexpr std::size_t batch_values = n_state_variables * simd_width;
      InterfaceKernel::visit_selected_points(
        interfaces,
        u,
        selected,
        [&](const unsigned int                      batch,
            const unsigned int                      q,
            const InterfaceKernel::PointKinematics &point) {
          alignas(64) double copy[batch_values];
          const double *state = state_values.data() + state_index(batch, q, 0);
          std::copy(state, state + batch_values, copy);
          V traction[3], dissipated[3];
          advance_batch(batch, q, point, copy, traction, dissipated);
          visitor(batch, q, traction, static_cast<const double *>(copy));
        });
    }

    namespace
    {
      /** The index of point @p q of face @p lane of @p batch, point by point.
       */
      std::size_t
      point_index(const unsigned int batch,
                  const unsigned int q,
                  const unsigned int lane)
      {
        return (std::size_t(batch) * InterfaceSet::points_per_face + q) *
                 simd_width +
               lane;
      }
    } // namespace

    std::vector<double>
    MixedModeCohesiveLaw::point_tractions(
      const InterfaceSet      &interfaces,
      const AlignedDoubles    &u,
      const std::vector<bool> &selected_batches) const
    {
      std::vector<double> result(std::size_t(interfaces.n_batches()) *
                                 InterfaceSet::points_per_face * simd_width *
                                 3);
      evaluate_state_copies(interfaces,
                            u,
                            selected_batches,
                            [&](const unsigned int batch,
                                const unsigned int q,
                                const V            traction[3],
                                const double *) {
                              for (unsigned int l = 0; l < simd_width; ++l)
                                for (unsigned int c = 0; c < 3; ++c)
                                  result[point_index(batch, q, l) * 3 + c] =
                                    traction[c][l];
                            });
      return result;
    }

    std::vector<double>
    MixedModeCohesiveLaw::damage_at(const InterfaceSet   &interfaces,
                                    const AlignedDoubles &u) const
    {
      std::vector<double> result(std::size_t(interfaces.n_batches()) *
                                 InterfaceSet::points_per_face * simd_width);
      evaluate_state_copies(interfaces,
                            u,
                            {},
                            [&](const unsigned int batch,
                                const unsigned int q,
                                const V *,
                                const double *state) {
                              for (unsigned int l = 0; l < simd_width; ++l)
                                result[point_index(batch, q, l)] =
                                  state[damage * simd_width + l];
                            });
      return result;
    }

    void
    MixedModeCohesiveLaw::energy_densities(
      const unsigned int                      batch,
      const unsigned int                      q,
      const InterfaceKernel::PointKinematics &point,
      V                                       density[n_energy_densities]) const
    {
      // Recoverable energy from the state as it is, without advancing it.
      const double *state = state_values.data() + state_index(batch, q, 0);
      const V       normal_jumps =
        InterfaceKernel::normal_opening(point.jump, point.normal);
      V shear_jumps[3];
      InterfaceKernel::shear_jump(point.jump,
                                  point.normal,
                                  normal_jumps,
                                  shear_jumps);
      constexpr unsigned int W = simd_width;
      V                      slip[3];
      for (unsigned int c = 0; c < 3; ++c)
        slip[c] = load(state + (slip_x + c) * W);
      const V slip_normal = slip[0] * point.normal[0] +
                            slip[1] * point.normal[1] +
                            slip[2] * point.normal[2];
      V shear2 = {}, relative2 = {};
      for (unsigned int c = 0; c < 3; ++c)
        {
          const V s = shear_jumps[c];
          const V r = s - (slip[c] - slip_normal * point.normal[c]);
          shear2 += s * s;
          relative2 += r * r;
        }
      const V opening = max(normal_jumps, V{}),
              closing = max(-normal_jumps, V{});
      const V D       = load(state + damage * W);
      density[1]      = 0.5 * point.k_penalty * closing * closing;
      // The extrinsic branch has no closed form in the jump alone (its
      // secant depends on kappa): its energy is the one the step stored.
      const V softening_energy =
        extrinsic ? load(state + previous_stored_energy * W) - density[1]
                  : 0.5 * (1 - D) *
                      (point.k_t * opening * opening + point.k_s * shear2);
      density[0] = D < 1. ? softening_energy : 0.5 * point.k_s * relative2;
    }

    void
    MixedModeCohesiveLaw::enable_extrinsic_insertion()
    {
      extrinsic = true;
    }

    double
    MixedModeCohesiveLaw::insertion_measure(const unsigned int type,
                                            const double       strength_factor,
                                            const double       traction[3],
                                            const double       normal[3]) const
    {
      const InterfaceType &strengths       = types[type];
      const double         normal_traction = traction[0] * normal[0] +
                                     traction[1] * normal[1] +
                                     traction[2] * normal[2];
      double shear2 = 0;
      for (unsigned int c = 0; c < 3; ++c)
        {
          const double s = traction[c] - normal_traction * normal[c];
          shear2 += s * s;
        }
      const double tensile = strengths.tensile_strength * strength_factor;
      const double cohesion =
        strengths.cohesion * (scale_cohesion ? strength_factor : 1.);
      const double shear_strength =
        cohesion + std::max(-normal_traction, 0.) * strengths.tan_friction;
      const double normal_ratio = std::max(normal_traction, 0.) / tensile;
      return normal_ratio * normal_ratio +
             shear2 / (shear_strength * shear_strength);
    }

    void
    MixedModeCohesiveLaw::insert_face(const unsigned int batch,
                                      const unsigned int lane,
                                      const double       traction[3])
    {
      Assert(extrinsic, dealii::ExcInternalError());
      for (unsigned int q = 0; q < InterfaceSet::points_per_face; ++q)
        {
          double *const state = state_values.data() + state_index(batch, q, 0);
          for (unsigned int v = 0; v < n_state_variables; ++v)
            state[v * simd_width + lane] = 0.;
          for (unsigned int c = 0; c < 3; ++c)
            state[(previous_traction_x + c) * simd_width + lane] = traction[c];
        }
    }

    std::map<std::string, ExactSum>
    MixedModeCohesiveLaw::stored_energies(const InterfaceSet   &interfaces,
                                          const AlignedDoubles &u) const
    {
      return integrate_energies(interfaces, u);
    }
  } // namespace InterfaceLaws
} // namespace GrainFrac

GRAINFRAC_REGISTER_INTERFACE_LAW(
  GrainFrac::InterfaceLaws::MixedModeCohesiveLaw,
  "cohesive mixed mode",
  "The mixed-mode cohesive law of the paper: bilinear tension (t_c, G_I) and "
  "Mohr-Coulomb shear (c_c, phi_c, G_II) softening with Camanho-Davila "
  "interpolation, irreversible damage, penalty contact and Coulomb friction "
  "(phi_r) after failure.")
