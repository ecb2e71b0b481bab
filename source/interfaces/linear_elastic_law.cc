#include <grainfrac/core/error.h>
#include <grainfrac/interfaces/linear_elastic_law.h>

namespace GrainFrac
{
  namespace InterfaceLaws
  {
    void
    LinearElasticLaw::declare_parameters(dealii::ParameterHandler &)
    {
      // The stiffnesses are common to all laws (subsection Interfaces).
    }

    void
    LinearElasticLaw::initialize(const InterfaceSet &interfaces)
    {
      require(
        interfaces.properties().parameters().initial_crack_boxes.empty() &&
          interfaces.properties().parameters().initial_crack_fraction == 0,
        "Interfaces/Initial cracks and Initial crack fraction need a "
        "law that breaks (`cohesive "
        "mixed mode'); the linear elastic law is unbreakable.");
    }

    std::vector<double>
    LinearElasticLaw::point_tractions(
      const InterfaceSet      &interfaces,
      const AlignedDoubles    &u,
      const std::vector<bool> &selected_batches) const
    {
      constexpr unsigned int W = simd_width, P = InterfaceSet::points_per_face;
      std::vector<double> result(std::size_t(interfaces.n_batches()) * P * W *
                                 3);
      InterfaceKernel::visit_selected_points(
        interfaces,
        u,
        selected_batches,
        [&](const unsigned int                      batch,
            const unsigned int                      q,
            const InterfaceKernel::PointKinematics &point) {
          VectorizedDouble t[3];
          traction(batch, q, point, t);
          for (unsigned int l = 0; l < W; ++l)
            for (unsigned int c = 0; c < 3; ++c)
              result[((std::size_t(batch) * P + q) * W + l) * 3 + c] = t[c][l];
        });
      return result;
    }

    std::map<std::string, ExactSum>
    LinearElasticLaw::energies(const InterfaceSet   &interfaces,
                               const AlignedDoubles &u) const
    {
      return integrate_energies(interfaces, u);
    }
  } // namespace InterfaceLaws
} // namespace GrainFrac

GRAINFRAC_REGISTER_INTERFACE_LAW(
  GrainFrac::InterfaceLaws::LinearElasticLaw,
  "linear elastic",
  "Unbreakable elastic interfaces with stiffness k_t in opening, k_penalty in "
  "compression and k_s in shear (subsection Interfaces).")
