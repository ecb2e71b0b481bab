#ifndef grainfrac_grains_grain_materials_h
#define grainfrac_grains_grain_materials_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <vector>

namespace GrainFrac
{
  /** Isotropic linear elastic properties of one mineral phase. */
  struct ElasticMaterial
  {
    double youngs_modulus; // Pa
    double poissons_ratio; // -
    double density;        // kg/m^3

    double
    lame_lambda() const
    {
      return youngs_modulus * poissons_ratio /
             ((1 + poissons_ratio) * (1 - 2 * poissons_ratio));
    }
    double
    shear_modulus() const
    {
      return youngs_modulus / (2 * (1 + poissons_ratio));
    }
    /** P-wave modulus lambda + 2 mu (Pa). */
    double
    p_wave_modulus() const
    {
      return lame_lambda() + 2 * shear_modulus();
    }
    /** Dilatational wave speed sqrt((lambda + 2 mu) / rho) (m/s). */
    double
    p_wave_speed() const;
  };

  /**
   * The elastic properties of the grains, one set per material id. Each
   * entry takes one value (for every material id) or a comma-separated list
   * indexed by material id 0, 1, 2...
   */
  class GrainMaterials
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    void
    parse_parameters(dealii::ParameterHandler &prm);

    /** The material of @p material_id; an error names the entry if absent. */
    const ElasticMaterial &
    material(const dealii::types::material_id material_id) const;

    unsigned int
    n_materials() const
    {
      return materials.size();
    }

  private:
    std::vector<ElasticMaterial> materials;
  };
} // namespace GrainFrac

#endif
