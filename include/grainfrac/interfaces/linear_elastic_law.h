#ifndef grainfrac_interfaces_linear_elastic_law_h
#define grainfrac_interfaces_linear_elastic_law_h

#include <grainfrac/interfaces/interface_law.h>

#include <vector>

namespace GrainFrac
{
  namespace InterfaceLaws
  {
    /**
     * Unbreakable elastic interfaces: T = k_s [[u]]_s + k_n [[u]]_n n with
     * k_n = k_t in opening and k_penalty in compression. It has no state.
     */
    class LinearElasticLaw : public LawWithKernel<LinearElasticLaw>
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /**
       * Refuses Interfaces/Initial cracks, which an unbreakable interface
       * cannot represent (Weibull factors scale strengths, which it has
       * none of; they are ignored).
       */
      void
      initialize(const InterfaceSet &interfaces) override;

      void
      traction(const unsigned int,
               const unsigned int,
               const InterfaceKernel::PointKinematics &point,
               VectorizedDouble                        traction[3]) const
      {
        const VectorizedDouble normal_jump =
          InterfaceKernel::normal_opening(point.jump, point.normal);
        const VectorizedDouble k_n =
          select_non_negative(normal_jump, point.k_t, point.k_penalty);
        const VectorizedDouble normal_part = (k_n - point.k_s) * normal_jump;
        for (unsigned int c = 0; c < 3; ++c)
          traction[c] =
            point.k_s * point.jump[c] + normal_part * point.normal[c];
      }

      std::vector<double>
      point_tractions(const InterfaceSet      &interfaces,
                      const AlignedDoubles    &u,
                      const std::vector<bool> &selected_batches) const override;

      std::map<std::string, ExactSum>
      energies(const InterfaceSet   &interfaces,
               const AlignedDoubles &u) const override;
    };
  } // namespace InterfaceLaws
} // namespace GrainFrac

#endif
