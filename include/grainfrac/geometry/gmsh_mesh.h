#ifndef grainfrac_geometry_gmsh_mesh_h
#define grainfrac_geometry_gmsh_mesh_h

#include <grainfrac/geometry/geometry_model.h>

#include <string>

namespace GrainFrac
{
  namespace Geometry
  {
    /**
     * A hexahedral mesh read from a Gmsh .msh file. Physical tags of surface
     * elements become boundary ids, physical tags of volume elements become
     * material ids (deal.II's GridIn convention).
     */
    class GmshMesh : public GeometryModel
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      void
      parse_parameters(dealii::ParameterHandler &prm) override;

      void
      create_coarse_mesh(dealii::Triangulation<3> &coarse_mesh) const override;

    private:
      std::string file_name;
      double      scale;
    };
  } // namespace Geometry
} // namespace GrainFrac

#endif
