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
        elastic_traction(point.jump,
                         point.normal,
                         point.k_t,
                         point.k_s,
                         point.k_penalty,
                         traction);
      }

      /** Its recoverable energy density 1/2 t . [[u]] (J/m^2). */
      static constexpr unsigned int n_energy_densities               = 1;
      static constexpr const char  *energy_names[n_energy_densities] = {
         "interface_energy"};

      void
      energy_densities(const unsigned int                      batch,
                       const unsigned int                      q,
                       const InterfaceKernel::PointKinematics &point,
                       VectorizedDouble density[n_energy_densities]) const
      {
        VectorizedDouble t[3];
        traction(batch, q, point, t);
        density[0] = 0.5 * (t[0] * point.jump[0] + t[1] * point.jump[1] +
                            t[2] * point.jump[2]);
      }

      /**
       * The law's arithmetic, for a batch of points or (in the benchmark's
       * flop count) a counting number type.
       */
      template <typename Number>
      static void
      elastic_traction(const Number jump[3],
                       const Number normal[3],
                       const Number k_t,
                       const Number k_s,
                       const Number k_penalty,
                       Number       traction[3])
      {
        const Number normal_jump =
          InterfaceKernel::normal_opening(jump, normal);
        const Number k_n = select_non_negative(normal_jump, k_t, k_penalty);
        const Number normal_part = (k_n - k_s) * normal_jump;
        for (unsigned int c = 0; c < 3; ++c)
          traction[c] = k_s * jump[c] + normal_part * normal[c];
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
