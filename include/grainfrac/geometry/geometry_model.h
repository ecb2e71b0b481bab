#ifndef grainfrac_geometry_geometry_model_h
#define grainfrac_geometry_geometry_model_h

#include <deal.II/base/parameter_handler.h>

#include <deal.II/grid/tria.h>

#include <grainfrac/core/plugin_base.h>
#include <grainfrac/core/plugin_registry.h>

#include <string>

namespace GrainFrac
{
  namespace Geometry
  {
    /**
     * A geometry model builds the coarse hexahedral mesh of the specimen, with
     * boundary ids for the loaded surfaces and material ids for the mineral
     * phases. The simulator copies it into a
     * parallel::distributed::Triangulation and refines it globally, so a model
     * only describes the shape; the boundary ids each model sets are listed in
     * its registration text.
     */
    class GeometryModel : public PluginBase
    {
    public:
      /** Fills @p coarse_mesh, a serial triangulation of level-0 cells. */
      virtual void
      create_coarse_mesh(dealii::Triangulation<3> &coarse_mesh) const = 0;

      /**
       * Attaches the manifolds that global refinement should follow (curved
       * boundaries), after the coarse mesh is in the parallel triangulation.
       */
      virtual void
      attach_manifolds(dealii::Triangulation<3> &mesh) const;
    };

    using Registry = PluginRegistry<GeometryModel>;

    /**
     * Refuses a coarse mesh of more than 1e8 grains, naming the entries
     * @p entries that set its size: every rank holds the whole coarse mesh,
     * which is built before the memory check of the refined mesh can run.
     * For the parse_parameters() of geometry models.
     */
    void
    require_coarse_mesh_fits(double coarse_cells, const std::string &entries);
  } // namespace Geometry
} // namespace GrainFrac

#define GRAINFRAC_REGISTER_GEOMETRY_MODEL(classname, name, description) \
  GRAINFRAC_REGISTER_PLUGIN(::GrainFrac::Geometry::GeometryModel,       \
                            classname,                                  \
                            name,                                       \
                            description)

#endif
