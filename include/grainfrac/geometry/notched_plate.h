#ifndef grainfrac_geometry_notched_plate_h
#define grainfrac_geometry_notched_plate_h

#include <grainfrac/geometry/geometry_model.h>

namespace GrainFrac
{
  namespace Geometry
  {
    /**
     * A plate of width W (x), height H (y) and thickness t (z) with an edge
     * notch: the cells whose centres lie within the notch (from x = 0 to the
     * notch depth, within half the notch width of y = H/2) are removed.
     * Boundary ids as for the box (0/1 x, 2/3 y, 4/5 z), and 6 on the notch
     * flanks and root.
     */
    class NotchedPlate : public GeometryModel
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      void
      parse_parameters(dealii::ParameterHandler &prm) override;

      void
      create_coarse_mesh(dealii::Triangulation<3> &coarse_mesh) const override;

    private:
      double       width;
      double       height;
      double       thickness;
      double       notch_depth;
      double       notch_width;
      unsigned int cells_x;
      unsigned int cells_y;
      unsigned int cells_z;
    };
  } // namespace Geometry
} // namespace GrainFrac

#endif
