#include <deal.II/base/numbers.h>
#include <deal.II/base/utilities.h>

#include <grainfrac/core/error.h>
#include <grainfrac/interfaces/mixed_mode_cohesive_law.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

namespace GrainFrac
{
  namespace InterfaceLaws
  {
    namespace
    {
      /** A number in (0, 1) from a seed and a key (splitmix64). */
      double
      uniform_from_key(const std::uint64_t seed, const std::uint64_t key)
      {
        std::uint64_t x = key + 0x9e3779b97f4a7c15ULL * (seed + 1);
        x               = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
        x               = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
        x               = x ^ (x >> 31);
        return (double(x >> 11) + 0.5) / double(1ULL << 53);
      }

      double
      tan_degrees(const double angle)
      {
        return std::tan(angle * dealii::numbers::PI / 180.);
      }
    } // namespace

    void
    MixedModeCohesiveLaw::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry(
        "Tensile strength",
        "10e6",
        dealii::Patterns::Double(0),
        "t_c, the normal traction at which damage starts in pure "
        "opening (Pa).");
      prm.declare_entry("Cohesion",
                        "30e6",
                        dealii::Patterns::Double(0),
                        "c_c of the Mohr-Coulomb shear strength "
                        "c_c + sigma_n tan(phi_c) (Pa).");
      prm.declare_entry("Friction angle",
                        "35",
                        dealii::Patterns::Double(0, 89),
                        "phi_c of the shear strength (degrees).");
      prm.declare_entry("Residual friction angle",
                        "35",
                        dealii::Patterns::Double(0, 89),
                        "phi_r of the Coulomb friction on a failed interface "
                        "(degrees).");
      prm.declare_entry("Mode I fracture energy",
                        "50",
                        dealii::Patterns::Double(0),
                        "G_I, the energy per area that pure opening dissipates "
                        "(J/m^2).");
      prm.declare_entry("Mode II fracture energy",
                        "250",
                        dealii::Patterns::Double(0),
                        "G_II, the energy per area that pure shear dissipates "
                        "(J/m^2).");
      prm.declare_entry("Propagation criterion",
                        "power law",
                        dealii::Patterns::Selection(
                          "power law|benzeggagh-kenane"),
                        "How the final separation of a mixed mode interpolates "
                        "between G_I and G_II: the power law (G_I/G_Ic)^a + "
                        "(G_II/G_IIc)^a = 1, or Benzeggagh-Kenane.");
      prm.declare_entry(
        "Initial cracks",
        "",
        dealii::Patterns::Anything(),
        "Regions whose interfaces start as cracks (D = 1: contact and "
        "friction only), for notched and pre-cracked specimens: boxes `x0, y0, "
        "z0, x1, y1, z1' (m, two opposite corners) separated by `;'. An "
        "interface belongs to a box when its centre does; a thin box around a "
        "plane makes a crack segment.");
      prm.enter_subsection("Weibull");
      prm.declare_entry(
        "Homogeneity index",
        "0",
        dealii::Patterns::Double(0),
        "lambda, the Weibull shape parameter of the micro-strength "
        "eta of each interface (dimensionless); 0 means "
        "homogeneous. eta scales t_c (and c_c) of the interface by "
        "eta / eta_0.");
      prm.declare_entry(
        "Seed",
        "1",
        dealii::Patterns::Integer(0),
        "Seed of the strength field; with the interface keys it "
        "gives the same field for any number of ranks.");
      prm.declare_entry(
        "Convention",
        "scale",
        dealii::Patterns::Selection("scale|mean"),
        "`scale': eta_0 is the Weibull scale, so the mean factor "
        "is Gamma(1 + 1/lambda) (0.89 at lambda = 2). `mean': the "
        "factors are normalised to mean 1 (the paper calls eta_0 "
        "the average).");
      prm.declare_entry("Scaled strengths",
                        "tensile strength and cohesion",
                        dealii::Patterns::Selection(
                          "tensile strength and cohesion|tensile strength"),
                        "Which strengths the factor scales.");
      prm.declare_entry(
        "Fracture energies",
        "scale with strength",
        dealii::Patterns::Selection("scale with strength|fixed"),
        "`scale with strength': G_I and G_II scale with the factor, "
        "so the final separations stay fixed. `fixed': the energies "
        "do not change.");
      prm.declare_entry(
        "Draw per",
        "interface",
        dealii::Patterns::Selection("interface|point"),
        "One strength per interface (cohesive element), or one per "
        "integration point.");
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
      tensile_strength = prm.get_double("Tensile strength");
      cohesion         = prm.get_double("Cohesion");
      tan_friction     = tan_degrees(prm.get_double("Friction angle"));
      tan_residual_friction =
        tan_degrees(prm.get_double("Residual friction angle"));
      mode_I_energy  = prm.get_double("Mode I fracture energy");
      mode_II_energy = prm.get_double("Mode II fracture energy");
      benzeggagh_kenane =
        prm.get("Propagation criterion") == "benzeggagh-kenane";
      propagation_exponent    = prm.get_double("Propagation exponent");
      const std::string where = "Interfaces/cohesive mixed mode/";
      prm.enter_subsection("Weibull");
      homogeneity_index = prm.get_double("Homogeneity index");
      seed              = prm.get_integer("Seed");
      normalise_to_mean = prm.get("Convention") == "mean";
      scale_cohesion =
        prm.get("Scaled strengths") == "tensile strength and cohesion";
      scale_energies = prm.get("Fracture energies") == "scale with strength";
      draw_per_point = prm.get("Draw per") == "point";
      prm.leave_subsection();
      initial_crack_boxes.clear();
      for (const auto &box :
           dealii::Utilities::split_string_list(prm.get("Initial cracks"), ';'))
        {
          std::vector<double> corners;
          try
            {
              corners = dealii::Utilities::string_to_double(
                dealii::Utilities::split_string_list(box));
            }
          catch (...)
            {
              corners.clear();
            }
          require(corners.size() == 6,
                  where + "Initial cracks: `" + box +
                    "' is not a box `x0, y0, z0, x1, y1, z1'.");
          dealii::Point<3> low, high;
          for (unsigned int d = 0; d < 3; ++d)
            {
              low[d]  = std::min(corners[d], corners[d + 3]);
              high[d] = std::max(corners[d], corners[d + 3]);
            }
          initial_crack_boxes.emplace_back(low, high);
        }
      require(tensile_strength > 0,
              where + "Tensile strength must be positive (Pa).");
      require(cohesion > 0, where + "Cohesion must be positive (Pa).");
      require(mode_I_energy > 0 && mode_II_energy > 0,
              where +
                "Mode I and Mode II fracture energy must be positive (J/m^2).");
      require(propagation_exponent > 0,
              where + "Propagation exponent must be positive.");
    }

    void
    MixedModeCohesiveLaw::initialize(const InterfaceSet &interfaces)
    {
      interface_set = &interfaces;
      state_values.assign(std::size_t(interfaces.n_batches()) *
                            InterfaceSet::points_per_face * n_state_variables *
                            simd_width,
                          0.);
      constexpr unsigned int W = simd_width;
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < W; ++l)
          {
            const auto &face = interfaces.face(b, l);
            if (face.area == 0)
              continue;
            bool cracked = false;
            for (const auto &[low, high] : initial_crack_boxes)
              {
                bool inside = true;
                for (unsigned int d = 0; d < 3; ++d)
                  inside = inside && face.centre[d] >= low[d] &&
                           face.centre[d] <= high[d];
                cracked = cracked || inside;
              }
            if (cracked)
              for (unsigned int q = 0; q < InterfaceSet::points_per_face; ++q)
                {
                  state_values[state_index(b, q, damage) + l] = 1.;
                  state_values[state_index(b, q, failure_mode) + l] =
                    initial_crack;
                }
          }
      // Weibull factors: the inverse CDF of a uniform number derived from the
      // seed and the interface key (and the point), never from a stream
      // consumed in loop order, so the field does not depend on the partition.
      strength_factors.assign(std::size_t(interfaces.n_batches()) *
                                InterfaceSet::points_per_face * W,
                              1.);
      if (homogeneity_index > 0)
        {
          const double mean_scale =
            normalise_to_mean ? 1. / std::tgamma(1 + 1 / homogeneity_index)
                              : 1.;
          for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
            for (unsigned int l = 0; l < W; ++l)
              {
                const auto &face = interfaces.face(b, l);
                if (face.area == 0)
                  continue;
                for (unsigned int q = 0; q < InterfaceSet::points_per_face; ++q)
                  {
                    const double uniform = uniform_from_key(
                      seed, draw_per_point ? 4 * face.key + q : face.key);
                    strength_factors
                      [(std::size_t(b) * InterfaceSet::points_per_face + q) *
                         W +
                       l] = mean_scale * std::pow(-std::log1p(-uniform),
                                                  1 / homogeneity_index);
                  }
              }
        }
      fracture_dissipation_tension = V{};
      fracture_dissipation_shear   = V{};
      friction_dissipation         = V{};
    }

    void
    MixedModeCohesiveLaw::traction(
      const unsigned int                      batch,
      const unsigned int                      q,
      const InterfaceKernel::PointKinematics &point,
      V                                       result[3])
    {
      double *const     state = state_values.data() + state_index(batch, q, 0);
      const double     *jxw   = interface_set->jxw(batch, q);
      const double     *count = interface_set->count_weight(batch);
      const std::size_t factor_offset =
        (std::size_t(batch) * InterfaceSet::points_per_face + q) * simd_width;
      constexpr unsigned int W = simd_width;

      // The law is a handful of branches per point; it runs lane by lane.
      for (unsigned int l = 0; l < W; ++l)
        {
          const double k_t = point.k_t[l], k_s = point.k_s[l],
                       k_p     = point.k_penalty[l];
          const double n[3]    = {point.normal[0][l],
                                  point.normal[1][l],
                                  point.normal[2][l]};
          const double jump[3] = {point.jump[0][l],
                                  point.jump[1][l],
                                  point.jump[2][l]};
          const double normal_jump =
            jump[0] * n[0] + jump[1] * n[1] + jump[2] * n[2];
          double shear[3];
          for (unsigned int c = 0; c < 3; ++c)
            shear[c] = jump[c] - normal_jump * n[c];
          const double shear_jump = std::sqrt(
            shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]);
          const double opening = std::max(normal_jump, 0.);
          const double contact = k_p * std::max(-normal_jump, 0.); // sigma_n
          double      &kappa_value  = state[kappa * W + l];
          double      &damage_value = state[damage * W + l];
          double      *slip         = state + slip_x * W + l;
          const double area         = jxw[l] * count[l];

          if (damage_value < 1)
            {
              // This point's strengths and energies, scaled by its Weibull
              // factor (1 for a homogeneous material).
              const double factor = strength_factors[factor_offset + l];
              const double tensile_strength_here = tensile_strength * factor;
              const double cohesion_here =
                cohesion * (scale_cohesion ? factor : 1.);
              const double energy_scale = scale_energies ? factor : 1.;
              const double mode_I_here  = mode_I_energy * energy_scale;
              const double mode_II_here = mode_II_energy * energy_scale;
              // Pure-mode critical and final separations.
              const double shear_strength =
                cohesion_here + contact * tan_friction;
              const double critical_normal = tensile_strength_here / k_t;
              const double critical_shear  = shear_strength / k_s;
              const double final_shear     = 2 * mode_II_here / shear_strength;
              double       onset, final_separation, k_effective;
              if (opening > 0)
                {
                  const double beta  = shear_jump / opening;
                  const double beta2 = beta * beta;
                  onset =
                    critical_normal * critical_shear *
                    std::sqrt((1 + beta2) /
                              (critical_shear * critical_shear +
                               beta2 * critical_normal * critical_normal));
                  if (benzeggagh_kenane)
                    {
                      const double ratio = beta2 * k_s / (k_t + beta2 * k_s);
                      final_separation =
                        2 * (1 + beta2) / (onset * (k_t + beta2 * k_s)) *
                        (mode_I_here + (mode_II_here - mode_I_here) *
                                         std::pow(ratio, propagation_exponent));
                    }
                  else
                    final_separation =
                      2 * (1 + beta2) / onset *
                      std::pow(std::pow(k_t / mode_I_here,
                                        propagation_exponent) +
                                 std::pow(k_s * beta2 / mode_II_here,
                                          propagation_exponent),
                               -1. / propagation_exponent);
                  k_effective = (k_t + beta2 * k_s) / (1 + beta2);
                }
              else
                {
                  onset            = critical_shear;
                  final_separation = final_shear;
                  k_effective      = k_s;
                }
              // Under very high confinement the softening branch vanishes:
              // the point then fails as soon as it reaches the onset.
              final_separation =
                std::max(final_separation, onset * (1 + 1e-12));

              const double effective =
                std::sqrt(opening * opening + shear_jump * shear_jump);
              const double old_kappa = kappa_value;
              const double new_kappa = std::max(old_kappa, effective);
              if (new_kappa > onset)
                {
                  const double candidate =
                    std::min(1.,
                             final_separation * (new_kappa - onset) /
                               (new_kappa * (final_separation - onset)));
                  // Energy released as kappa grows within the softening branch.
                  const double grown = std::min(new_kappa, final_separation) -
                                       std::max(old_kappa, onset);
                  if (grown > 0 && candidate > damage_value)
                    {
                      const double released =
                        0.5 * k_effective * onset * final_separation /
                        (final_separation - onset) * grown * area;
                      const double tension_share =
                        k_t * opening * opening /
                        std::max(k_t * opening * opening +
                                   k_s * shear_jump * shear_jump,
                                 1e-300);
                      fracture_dissipation_tension[l] +=
                        tension_share * released;
                      fracture_dissipation_shear[l] +=
                        (1 - tension_share) * released;
                    }
                  damage_value = std::max(damage_value, candidate);
                  if (damage_value >= 1)
                    {
                      damage_value = 1;
                      state[failure_mode * W + l] =
                        opening >= shear_jump ? tensile_crack : shear_crack;
                      // Friction starts from the current shear separation.
                      for (unsigned int c = 0; c < 3; ++c)
                        slip[c * W] = shear[c];
                    }
                }
              kappa_value = new_kappa;
            }

          double traction[3];
          if (damage_value < 1)
            {
              const double intact          = 1 - damage_value;
              const double normal_traction = intact * k_t * opening - contact;
              for (unsigned int c = 0; c < 3; ++c)
                traction[c] = intact * k_s * shear[c] + normal_traction * n[c];
            }
          else
            {
              // A crack: contact in compression, Coulomb friction in shear,
              // by an elastic predictor and a return to the friction cone.
              double trial[3], trial_size = 0;
              for (unsigned int c = 0; c < 3; ++c)
                {
                  // The slip stays in the current tangent plane.
                  trial[c] = k_s * (shear[c] - slip[c * W]);
                }
              const double slip_normal =
                slip[0] * n[0] + slip[W] * n[1] + slip[2 * W] * n[2];
              for (unsigned int c = 0; c < 3; ++c)
                {
                  trial[c] += k_s * slip_normal * n[c];
                  trial_size += trial[c] * trial[c];
                }
              trial_size         = std::sqrt(trial_size);
              const double limit = tan_residual_friction * contact;
              if (trial_size > limit)
                {
                  const double excess = (trial_size - limit) / k_s;
                  for (unsigned int c = 0; c < 3; ++c)
                    {
                      slip[c * W] += excess * trial[c] / trial_size;
                      trial[c] *= limit / trial_size;
                    }
                  friction_dissipation[l] += limit * excess * area;
                }
              for (unsigned int c = 0; c < 3; ++c)
                traction[c] = trial[c] - contact * n[c];
            }
          for (unsigned int c = 0; c < 3; ++c)
            result[c][l] = traction[c];
        }
    }

    std::map<std::string, double>
    MixedModeCohesiveLaw::statistics(const InterfaceSet &interfaces) const
    {
      // A face counts once, by its most advanced point: broken before
      // damaged, and a broken face by the mode of its first failed point.
      double damaged = 0, counts[4] = {0, 0, 0, 0};
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          {
            if (interfaces.count_weight(b)[l] == 0)
              continue;
            double largest = 0, mode = intact;
            for (unsigned int q = 0; q < InterfaceSet::points_per_face; ++q)
              {
                const double D = state(b, q, damage, l);
                largest        = std::max(largest, D);
                if (mode == intact && D >= 1)
                  mode = state(b, q, failure_mode, l);
              }
            if (largest >= 1)
              counts[static_cast<unsigned int>(mode)] += 1;
            else if (largest > 0)
              damaged += 1;
          }
      return {{"damaged_interfaces", damaged},
              {"tensile_cracks", counts[1]},
              {"shear_cracks", counts[2]},
              {"initial_cracks", counts[3]}};
    }

    std::vector<double>
    MixedModeCohesiveLaw::face_damage(const InterfaceSet &interfaces) const
    {
      std::vector<double> result(std::size_t(interfaces.n_batches()) *
                                   simd_width,
                                 0.);
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          for (unsigned int q = 0; q < InterfaceSet::points_per_face; ++q)
            result[std::size_t(b) * simd_width + l] =
              std::max(result[std::size_t(b) * simd_width + l],
                       state(b, q, damage, l));
      return result;
    }

    void
    MixedModeCohesiveLaw::write_initial_output(const std::string &directory,
                                               MPI_Comm communicator) const
    {
      // Counts of the realised factors in bins of width 0.05 up to 5 (the
      // last bin takes the rest), next to the counts the Weibull law expects.
      constexpr unsigned int n_bins = 100;
      constexpr double       width  = 0.05;
      std::vector<double>    local(n_bins, 0.), counts(n_bins, 0.);
      const unsigned int     points =
        draw_per_point ? InterfaceSet::points_per_face : 1;
      for (unsigned int b = 0; b < interface_set->n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          if (interface_set->count_weight(b)[l] > 0)
            for (unsigned int q = 0; q < points; ++q)
              local[std::min<unsigned int>(strength_factor(b, q, l) / width,
                                           n_bins - 1)] += 1;
      dealii::Utilities::MPI::sum(local, communicator, counts);
      if (dealii::Utilities::MPI::this_mpi_process(communicator) != 0)
        return;
      double total = 0;
      for (const double c : counts)
        total += c;
      const double scale = normalise_to_mean && homogeneity_index > 0
                             ? std::tgamma(1 + 1 / homogeneity_index)
                             : 1.;
      const auto   cdf   = [&](const double factor) {
        if (homogeneity_index == 0)
          return factor >= 1 ? 1. : 0.;
        return 1 - std::exp(-std::pow(factor * scale, homogeneity_index));
      };
      std::ofstream csv(directory + "/interface_strengths.csv");
      csv << "factor_low,factor_high,count,expected\n";
      for (unsigned int i = 0; i < n_bins; ++i)
        {
          const double low  = i * width,
                       high = (i + 1 == n_bins) ? 1e300 : (i + 1) * width;
          csv << low << ','
              << (i + 1 == n_bins ? std::string("inf") : std::to_string(high))
              << ',' << counts[i] << ',' << total * (cdf(high) - cdf(low))
              << '\n';
        }
    }

    std::map<std::string, double>
    MixedModeCohesiveLaw::energies(const InterfaceSet   &interfaces,
                                   const AlignedDoubles &u) const
    {
      // Recoverable energy from the state as it is, without advancing it.
      V stored = {};
      InterfaceKernel::visit_points(
        interfaces,
        u,
        [&](const unsigned int                      batch,
            const unsigned int                      q,
            const InterfaceKernel::PointKinematics &point) {
          const double *state = state_values.data() + state_index(batch, q, 0);
          for (unsigned int l = 0; l < simd_width; ++l)
            {
              double normal_jump = 0, shear2 = 0, relative2 = 0,
                     slip_normal = 0;
              for (unsigned int c = 0; c < 3; ++c)
                normal_jump += point.jump[c][l] * point.normal[c][l];
              for (unsigned int c = 0; c < 3; ++c)
                slip_normal +=
                  state[(slip_x + c) * simd_width + l] * point.normal[c][l];
              for (unsigned int c = 0; c < 3; ++c)
                {
                  const double s =
                    point.jump[c][l] - normal_jump * point.normal[c][l];
                  const double r = s - (state[(slip_x + c) * simd_width + l] -
                                        slip_normal * point.normal[c][l]);
                  shear2 += s * s;
                  relative2 += r * r;
                }
              const double opening = std::max(normal_jump, 0.),
                           closing = std::max(-normal_jump, 0.);
              const double D       = state[damage * simd_width + l];
              const double energy =
                D < 1
                  ? 0.5 * (1 - D) *
                      (point.k_t[l] * opening * opening + point.k_s[l] * shear2)
                  : 0.5 * point.k_s[l] * relative2;
              stored[l] +=
                (energy + 0.5 * point.k_penalty[l] * closing * closing) *
                interfaces.jxw(batch, q)[l] * interfaces.count_weight(batch)[l];
            }
        });
      return {{"interface_energy", sum_lanes(stored)},
              {"fracture_dissipation_tension",
               sum_lanes(fracture_dissipation_tension)},
              {"fracture_dissipation_shear",
               sum_lanes(fracture_dissipation_shear)},
              {"friction_dissipation", sum_lanes(friction_dissipation)}};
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
