#ifndef grainfrac_loading_prescribed_displacement_h
#define grainfrac_loading_prescribed_displacement_h

#include <deal.II/base/function_parser.h>

#include <grainfrac/loading/boundary_load.h>

#include <memory>

namespace GrainFrac
{
  namespace BoundaryLoads
  {
    /**
     * A kinematic load of the static problem (Pre-stress): chosen
     * displacement components u(x, y, z) prescribed on the boundary, then
     * held (zero velocity) through the explicit run. It has no meaning in
     * the explicit run alone, which starts from zero displacement, and is
     * refused there.
     */
    class PrescribedDisplacement : public BoundaryLoad
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      void
      parse_parameters(dealii::ParameterHandler &prm) override;

      Kind
      kind() const override
      {
        return Kind::kinematic;
      }

      std::array<bool, 3>
      constrained_components(const dealii::Tensor<1, 3> &normal) const override;

      double
      static_displacement(const dealii::Point<3> &position,
                          unsigned int            component) const override;

      bool
      static_only() const override
      {
        return true;
      }

    private:
      std::unique_ptr<dealii::FunctionParser<3>> displacement;
      std::array<bool, 3>                        components;
    };
  } // namespace BoundaryLoads
} // namespace GrainFrac

#endif
