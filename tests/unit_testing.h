// What GrainFrac's unit tests share: the check that counts failures, the
// registry of the cases, and the grain assembly of a box most cases use.
//
// A case is a function defined with GRAINFRAC_UNIT_TEST(name) in one of the
// tests/unit_*.cc files, one file per concept; the macro registers it, and
// tests/CMakeLists.txt finds the names in those files, so that a case is
// named in one place. `grainfrac-unit-tests NAME' runs it.

#ifndef grainfrac_tests_unit_testing_h
#define grainfrac_tests_unit_testing_h

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/utilities.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_dgq.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <fstream>
#include <functional>
#include <grainfrac/checkpoint/saved_state.h>
#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/error.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/core/key_hash.h>
#include <grainfrac/core/trilinear_geometry.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/grains/grain_assembly.h>
#include <grainfrac/grains/grain_map.h>
#include <grainfrac/grains/grain_node_ties.h>
#include <grainfrac/interfaces/damage_law.h>
#include <grainfrac/interfaces/interface_kernel.h>
#include <grainfrac/interfaces/interface_set.h>
#include <grainfrac/interfaces/linear_elastic_law.h>
#include <grainfrac/interfaces/mixed_mode_cohesive_law.h>
#include <grainfrac/loading/pulse_shape.h>
#include <grainfrac/simulator/simulator.h>
#include <grainfrac/time_integration/blended_mass.h>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>

namespace GrainFrac
{
  namespace UnitTesting
  {
    /** Prints @p what as ok or FAILED; a failure makes the case fail. */
    void
    check(bool condition, const std::string &what);

    /** The registered cases, by name. */
    std::map<std::string, std::function<void()>> &
    cases();

    /** Registers a case at start-up (GRAINFRAC_UNIT_TEST). */
    struct Registration
    {
      Registration(const char *name, void (*function)())
      {
        cases()[name] = function;
      }
    };

    /**
     * A GrainAssembly of a box, optionally with randomly moved interior
     * vertices, or of a given coarse mesh, with E = 50 GPa and nu = 0.2; its
     * parts by name, as the tests use them.
     */
    struct Assembly
    {
      GrainAssembly                                          grain_assembly;
      const dealii::parallel::distributed::Triangulation<3> &mesh;
      const dealii::DoFHandler<3>                           &dofs;
      const GrainMaterials                                  &materials;
      const GrainMap                                        &grain_map;
      const DofLayout                                       &layout;
      const ElasticGrainOperator                            &grains;
      const GrainNodeTies                                   &ties;

      explicit Assembly(const bool                       distorted,
                        const std::vector<unsigned int> &cells = {4, 3, 3},
                        const dealii::Point<3> &extent = {0.04, 0.03, 0.03})
          : Assembly()
      {
        dealii::Triangulation<3> coarse;
        dealii::GridGenerator::subdivided_hyper_rectangle(
          coarse, cells, dealii::Point<3>(0, 0, 0), extent);
        if (distorted)
          dealii::GridTools::distort_random(0.25, coarse, true, 42);
        build(coarse, true);
      }

      /**
       * The mesh @p coarse; the grain operator only with @p with_grains, so
       * that a test can watch its build refuse a cell.
       */
      Assembly(const dealii::Triangulation<3> &coarse, const bool with_grains)
          : Assembly()
      {
        build(coarse, with_grains);
      }

      /** The interfaces between the grains, with @p stiffness. */
      InterfaceSet
      interfaces(const InterfaceSet::StiffnessParameters &stiffness) const
      {
        InterfaceSet set;
        set.reinit(layout, grains, materials, grain_map, stiffness);
        return set;
      }

      /** The mesh @p coarse with the grain structure of @p grain_parameters. */
      Assembly(const dealii::Triangulation<3> &coarse,
               const GrainMap::Parameters     &grain_parameters)
          : Assembly()
      {
        build(coarse, true, &grain_parameters);
      }

      void
      build(const dealii::Triangulation<3> &coarse,
            const bool                      with_grains,
            const GrainMap::Parameters     *grain_parameters = nullptr)
      {
        grain_assembly.mesh().copy_triangulation(coarse);
        if (grain_parameters != nullptr)
          grain_assembly.build_grain_structure(*grain_parameters);

        dealii::ParameterHandler prm;
        GrainMaterials::declare_parameters(prm);
        prm.enter_subsection("Grains");
        prm.set("Young's modulus", "50e9");
        prm.set("Poisson's ratio", "0.2");
        prm.leave_subsection();
        GrainMaterials given;
        given.parse_parameters(prm);
        grain_assembly.distribute(given, with_grains);
      }

    private:
      Assembly()
          : grain_assembly(MPI_COMM_WORLD)
          , mesh(grain_assembly.mesh())
          , dofs(grain_assembly.dof_handler())
          , materials(grain_assembly.materials())
          , grain_map(grain_assembly.grain_map())
          , layout(grain_assembly.layout())
          , grains(grain_assembly.grains())
          , ties(grain_assembly.ties())
      {
      }

    public:
      /** Sets u(x) at every node of every owned cell. */
      AlignedDoubles
      nodal_field(
        const std::function<dealii::Tensor<1, 3>(const dealii::Point<3> &)>
          &field) const
      {
        AlignedDoubles u = layout.make_vector();
        for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
          if (!layout.is_padding(s))
            for (unsigned int n = 0; n < 8; ++n)
              {
                const auto value = field(layout.cell(s)->vertex(n));
                for (unsigned int c = 0; c < 3; ++c)
                  u[layout.offset(s, c, n)] = value[c];
              }
        return u;
      }
    };

    /**
     * A ball refined three times and flattened into 3,584 coarse cells: cells
     * of several orientations (faces that are x for one cell and y for the
     * other, whose forces wait for a later pass) and curved, non-affine
     * cells.
     */
    inline dealii::Triangulation<3>
    flattened_ball()
    {
      dealii::Triangulation<3> ball, flat;
      dealii::GridGenerator::hyper_ball(ball, dealii::Point<3>(), 0.02);
      ball.refine_global(3);
      dealii::GridGenerator::flatten_triangulation(ball, flat);
      return flat;
    }

    /**
     * Sets up the interfaces of @p assembly with the stiffness and interface
     * property entries of @p prm.
     */
    inline void
    reinit_interfaces(const Assembly           &assembly,
                      dealii::ParameterHandler &prm,
                      InterfaceSet             &interfaces)
    {
      InterfaceSet::StiffnessParameters stiffness;
      stiffness.parse_parameters(prm);
      InterfaceProperties::Parameters properties;
      properties.parse_parameters(prm);
      interfaces.reinit(assembly.layout,
                        assembly.grains,
                        assembly.materials,
                        GrainMap(),
                        stiffness,
                        properties);
    }

    /**
     * Declares the interface, interface property and cohesive-law entries in
     * @p prm (defaults) and sets up the interfaces of @p assembly with them.
     */
    inline void
    cohesive_interfaces(const Assembly           &assembly,
                        dealii::ParameterHandler &prm,
                        InterfaceSet             &interfaces)
    {
      InterfaceSet::StiffnessParameters::declare_parameters(prm);
      InterfaceProperties::Parameters::declare_parameters(prm);
      InterfaceLaws::MixedModeCohesiveLaw::declare_parameters(prm);
      reinit_interfaces(assembly, prm, interfaces);
    }

    /**
     * The interfaces of @p assembly with the default stiffnesses and no
     * interface properties (one type, no Weibull factors, no cracks).
     */
    inline void
    default_interfaces(const Assembly &assembly, InterfaceSet &interfaces)
    {
      dealii::ParameterHandler prm;
      InterfaceSet::StiffnessParameters::declare_parameters(prm);
      InterfaceSet::StiffnessParameters parameters;
      parameters.parse_parameters(prm);
      interfaces.reinit(assembly.layout,
                        assembly.grains,
                        assembly.materials,
                        GrainMap(),
                        parameters);
    }
  } // namespace UnitTesting
} // namespace GrainFrac

/** Defines the unit test case @p name and registers it under that name. */
#define GRAINFRAC_UNIT_TEST(name)                                         \
  void                                         name();                    \
  const ::GrainFrac::UnitTesting::Registration name##_registration(#name, \
                                                                   name); \
  void                                         name()

#endif
