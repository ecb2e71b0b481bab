#include <deal.II/base/utilities.h>

#include <grainfrac/core/error.h>
#include <grainfrac/grains/grain_materials.h>

#include <algorithm>
#include <cmath>

namespace GrainFrac
{
  double
  ElasticMaterial::p_wave_speed() const
  {
    return std::sqrt(p_wave_modulus() / density);
  }

  void
  GrainMaterials::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Grains");
    {
      const auto list = dealii::Patterns::List(dealii::Patterns::Double(), 1);
      prm.declare_entry("Young's modulus",
                        "60e9",
                        list,
                        "Young's modulus E of the grains (Pa, 1e3 to 1e13): "
                        "one value, or one per material id 0, 1, 2... "
                        "separated by commas.");
      prm.declare_entry(
        "Poisson's ratio",
        "0.25",
        list,
        "Poisson's ratio nu of the grains (dimensionless, "
        "between -1 and 0.5): one value or one per material id.");
      prm.declare_entry("Density",
                        "2700",
                        list,
                        "Mass density rho of the grains (kg/m^3, 10 to 1e5): "
                        "one value or one per material id.");
    }
    prm.leave_subsection();
  }

  void
  GrainMaterials::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Grains");
    const auto read = [&](const std::string &entry) {
      return dealii::Utilities::string_to_double(
        dealii::Utilities::split_string_list(prm.get(entry)));
    };
    const auto youngs_moduli   = read("Young's modulus");
    const auto poissons_ratios = read("Poisson's ratio");
    const auto densities       = read("Density");
    prm.leave_subsection();

    const std::size_t n = std::max(
      {youngs_moduli.size(), poissons_ratios.size(), densities.size()});
    const auto value = [n](const std::vector<double> &values,
                           const std::size_t          index,
                           const std::string         &entry) {
      require(values.size() == 1 || values.size() == n,
              "Grains/" + entry + " has " + std::to_string(values.size()) +
                " values, but other Grains entries have " + std::to_string(n) +
                ": give one value or one per material id.");
      return values.size() == 1 ? values[0] : values[index];
    };

    materials.clear();
    for (std::size_t m = 0; m < n; ++m)
      {
        ElasticMaterial material;
        material.youngs_modulus = value(youngs_moduli, m, "Young's modulus");
        material.poissons_ratio = value(poissons_ratios, m, "Poisson's ratio");
        material.density        = value(densities, m, "Density");
        require(material.youngs_modulus > 0 &&
                  std::isfinite(material.youngs_modulus),
                "Grains/Young's modulus must be positive (Pa), got " +
                  to_text(material.youngs_modulus) + " for material " +
                  std::to_string(m) + ".");
        // Solids lie between gels (1e3 Pa) and diamond (1.2e12 Pa); a value
        // outside is a unit slip (GPa given as Pa) or a typo.
        require(material.youngs_modulus >= 1e3 &&
                  material.youngs_modulus <= 1e13,
                "Grains/Young's modulus = " + to_text(material.youngs_modulus) +
                  " Pa for material " + std::to_string(m) +
                  " is outside 1e3 to 1e13 Pa; the entry is in Pa (60e9 for "
                  "60 GPa).");
        require(material.poissons_ratio > -1 && material.poissons_ratio < 0.5,
                "Grains/Poisson's ratio must lie in (-1, 0.5), got " +
                  to_text(material.poissons_ratio) + " for material " +
                  std::to_string(m) + ".");
        require(material.density > 0 && std::isfinite(material.density),
                "Grains/Density must be positive (kg/m^3), got " +
                  to_text(material.density) + " for material " +
                  std::to_string(m) + ".");
        // Solids lie between aerogels (10 kg/m^3) and osmium (2.3e4).
        require(material.density >= 10 && material.density <= 1e5,
                "Grains/Density = " + to_text(material.density) +
                  " kg/m^3 for material " + std::to_string(m) +
                  " is outside 10 to 1e5 kg/m^3; the entry is in kg/m^3 "
                  "(2700, not 2.7 g/cm^3).");
        materials.push_back(material);
      }
  }

  const ElasticMaterial &
  GrainMaterials::material(const dealii::types::material_id material_id) const
  {
    if (materials.size() == 1)
      return materials[0];
    require(material_id < materials.size(),
            "The mesh has material id " + std::to_string(material_id) +
              " but Grains/Young's modulus, Poisson's ratio and Density give "
              "only " +
              std::to_string(materials.size()) + " material(s).");
    return materials[material_id];
  }
} // namespace GrainFrac
