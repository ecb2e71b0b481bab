#include <deal.II/base/utilities.h>

#include <grainfrac/core/error.h>
#include <grainfrac/core/key_hash.h>
#include <grainfrac/interfaces/interface_properties.h>
#include <grainfrac/interfaces/interface_set.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace GrainFrac
{
  static_assert(InterfaceProperties::points_per_face ==
                InterfaceSet::points_per_face);

  void
  InterfaceProperties::Parameters::declare_parameters(
    dealii::ParameterHandler &prm)
  {
    prm.declare_entry(
      "Interface types",
      "",
      dealii::Patterns::Anything(),
      "The interface type of each pair of grain materials, as `m1-m2: type' "
      "separated by commas, e.g. `0-0: 0, 0-1: 1, 1-1: 2' (material ids, and "
      "type indices into the per-type lists of the law's strengths and "
      "energies; the order of m1 and m2 does not matter). Pairs not named "
      "are type 0. Empty: every interface is type 0.");
    prm.declare_entry(
      "Intragranular interface types",
      "",
      dealii::Patterns::Anything(),
      "With Grains/Intragranular cracks = true: the interface type of the "
      "faces inside a grain, by the grain's material id (its phase), as `m: "
      "type' separated by commas, e.g. `0: 2, 1: 3' (type indices into the "
      "law's per-type lists). Materials not named take the type of the pair "
      "`m-m' of Interface types, the boundary between two grains of the "
      "material.");
    prm.declare_entry(
      "Initial cracks",
      "",
      dealii::Patterns::Anything(),
      "Regions whose interfaces start as cracks (broken: contact and "
      "friction only), for notched and pre-cracked specimens: boxes `x0, y0, "
      "z0, x1, y1, z1' (m, two opposite corners) separated by `;'. An "
      "interface belongs to a box when its centre does; a thin box around a "
      "plane makes a crack segment.");
    prm.declare_entry(
      "Initial crack fraction",
      "0",
      dealii::Patterns::Double(0, 1),
      "The fraction of grain boundaries that start as cracks (broken: "
      "contact and friction only), drawn boundary by boundary (all faces of "
      "a boundary between two grains of many cells together; face by face "
      "where grains are cells) from Initial crack seed, the same on any "
      "number of ranks: the pre-existing grain-boundary microcracks of a "
      "rock (dimensionless, 0 to 1). Faces inside grains are never drawn. "
      "Adds to the Initial cracks boxes.");
    prm.declare_entry("Initial crack seed",
                      "1",
                      dealii::Patterns::Integer(0),
                      "Seed of the Initial crack fraction draw "
                      "(dimensionless integer).");
    prm.enter_subsection("Weibull");
    prm.declare_entry("Homogeneity index",
                      "0",
                      dealii::Patterns::Double(0),
                      "lambda, the Weibull shape parameter of the "
                      "micro-strength eta of each interface (dimensionless); "
                      "0 means homogeneous. eta scales the strengths of the "
                      "interface by eta / eta_0; which strengths, the law "
                      "says (for the cohesive law: its own subsection "
                      "Weibull).");
    prm.declare_entry("Seed",
                      "1",
                      dealii::Patterns::Integer(0),
                      "Seed of the strength field; with the interface keys it "
                      "gives the same field for any number of ranks.");
    prm.declare_entry("Convention",
                      "scale",
                      dealii::Patterns::Selection("scale|mean"),
                      "`scale': eta_0 is the Weibull scale, so the mean "
                      "factor is Gamma(1 + 1/lambda) (0.89 at lambda = 2). "
                      "`mean': the factors are normalised to mean 1 (the "
                      "paper calls eta_0 the average).");
    prm.declare_entry("Draw per",
                      "interface",
                      dealii::Patterns::Selection("interface|point"),
                      "One strength per interface (cohesive element), or one "
                      "per integration point.");
    prm.leave_subsection();
  }

  void
  InterfaceProperties::Parameters::parse_parameters(
    dealii::ParameterHandler &prm)
  {
    type_of_material_pair.clear();
    for (const auto &entry :
         dealii::Utilities::split_string_list(prm.get("Interface types")))
      {
        const auto pair_and_type =
          dealii::Utilities::split_string_list(entry, ':');
        const auto materials =
          pair_and_type.size() == 2
            ? dealii::Utilities::split_string_list(pair_and_type[0], '-')
            : std::vector<std::string>();
        int first = -1, second = -1, type = -1;
        try
          {
            if (materials.size() == 2)
              {
                first  = dealii::Utilities::string_to_int(materials[0]);
                second = dealii::Utilities::string_to_int(materials[1]);
                type   = dealii::Utilities::string_to_int(pair_and_type[1]);
              }
          }
        catch (...)
          {
            type = -1;
          }
        require(first >= 0 && second >= 0 && type >= 0,
                "Interfaces/Interface types: `" + entry +
                  "' is not `material-material: type'.");
        require(type < 256,
                "Interfaces/Interface types: `" + entry +
                  "': at most 256 interface types are supported.");
        type_of_material_pair[{std::min(first, second),
                               std::max(first, second)}] = type;
      }

    type_inside_material.clear();
    for (const auto &entry : dealii::Utilities::split_string_list(
           prm.get("Intragranular interface types")))
      {
        const auto material_and_type =
          dealii::Utilities::split_string_list(entry, ':');
        int material = -1, type = -1;
        try
          {
            if (material_and_type.size() == 2)
              {
                material =
                  dealii::Utilities::string_to_int(material_and_type[0]);
                type = dealii::Utilities::string_to_int(material_and_type[1]);
              }
          }
        catch (...)
          {
            type = -1;
          }
        require(material >= 0 && type >= 0 && type < 256,
                "Interfaces/Intragranular interface types: `" + entry +
                  "' is not `material: type' with a type from 0 to 255.");
        type_inside_material[material] = type;
      }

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
                "Interfaces/Initial cracks: `" + box +
                  "' is not a box `x0, y0, z0, x1, y1, z1'.");
        dealii::Point<3> low, high;
        for (unsigned int d = 0; d < 3; ++d)
          {
            low[d]  = std::min(corners[d], corners[d + 3]);
            high[d] = std::max(corners[d], corners[d + 3]);
          }
        initial_crack_boxes.emplace_back(low, high);
      }

    initial_crack_fraction = prm.get_double("Initial crack fraction");
    initial_crack_seed     = prm.get_integer("Initial crack seed");

    prm.enter_subsection("Weibull");
    homogeneity_index = prm.get_double("Homogeneity index");
    seed              = prm.get_integer("Seed");
    normalise_to_mean = prm.get("Convention") == "mean";
    draw_per_point    = prm.get("Draw per") == "point";
    prm.leave_subsection();
  }

  unsigned int
  InterfaceProperties::Parameters::n_types_named() const
  {
    unsigned int n = 1;
    for (const auto &pair_and_type : type_of_material_pair)
      n = std::max(n, pair_and_type.second + 1);
    for (const auto &material_and_type : type_inside_material)
      n = std::max(n, material_and_type.second + 1);
    return n;
  }

  void
  InterfaceProperties::reinit(const InterfaceSet &interfaces,
                              const Parameters   &parameters)
  {
    settings                   = parameters;
    constexpr unsigned int W   = simd_width;
    const std::size_t      n_b = interfaces.n_batches();
    face_types.assign(n_b * W, 0);
    cracked_faces.assign(n_b * W, 0);
    const double lambda = settings.homogeneity_index;
    // Homogeneous interfaces share one batch of ones instead of a factor per
    // point (32 bytes per interface).
    factors.assign(lambda > 0 ? n_b * points_per_face * W : W, 1.);
    // The Weibull factor is the inverse CDF of a uniform number derived from
    // the seed and the interface key (and the point), never from a stream
    // consumed in loop order, so the field does not depend on the partition.
    const double mean_scale = settings.normalise_to_mean && lambda > 0
                                ? 1. / std::tgamma(1 + 1 / lambda)
                                : 1.;
    for (unsigned int b = 0; b < n_b; ++b)
      for (unsigned int l = 0; l < W; ++l)
        {
          const auto &face = interfaces.face(b, l);
          if (face.area == 0)
            continue;
          face_types[std::size_t(b) * W + l] = settings.type_of(face);
          if (!settings.initial_crack_boxes.empty() &&
              settings.in_initial_crack(interfaces.face_centre(b, l)))
            cracked_faces[std::size_t(b) * W + l] = 1;
          // A stream of its own (the seed's complement), so that the flaws
          // do not correlate with the Weibull strengths of the same seed.
          if (settings.initial_crack_fraction > 0 && !face.intragranular &&
              uniform_from_key(~settings.initial_crack_seed,
                               face.boundary_key) <
                settings.initial_crack_fraction)
            cracked_faces[std::size_t(b) * W + l] = 1;
          if (lambda > 0)
            for (unsigned int q = 0; q < points_per_face; ++q)
              {
                const double uniform =
                  uniform_from_key(settings.seed,
                                   settings.draw_per_point ? 4 * face.key + q
                                                           : face.key);
                factors[(std::size_t(b) * points_per_face + q) * W + l] =
                  mean_scale * std::pow(-std::log1p(-uniform), 1 / lambda);
              }
        }
  }

  void
  InterfaceProperties::write_strength_histogram(const InterfaceSet &interfaces,
                                                const std::string  &directory,
                                                MPI_Comm communicator) const
  {
    const double lambda = settings.homogeneity_index;
    if (lambda == 0)
      return;
    // Counts of the realised factors in bins of width 0.05 up to 5 (the last
    // bin takes the rest), each draw counted once.
    constexpr unsigned int n_bins = 100;
    constexpr double       width  = 0.05;
    std::vector<double>    local(n_bins, 0.), counts(n_bins, 0.);
    const unsigned int draws = settings.draw_per_point ? points_per_face : 1;
    for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        if (interfaces.count_weight(b)[l] > 0)
          for (unsigned int q = 0; q < draws; ++q)
            local[std::min<unsigned int>(strength_factor(b, q, l) / width,
                                         n_bins - 1)] += 1;
    dealii::Utilities::MPI::sum(local, communicator, counts);
    if (dealii::Utilities::MPI::this_mpi_process(communicator) != 0)
      return;
    double total = 0;
    for (const double c : counts)
      total += c;
    const double scale =
      settings.normalise_to_mean ? std::tgamma(1 + 1 / lambda) : 1.;
    const auto cdf = [&](const double factor) {
      return 1 - std::exp(-std::pow(factor * scale, lambda));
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
} // namespace GrainFrac
