#ifndef grainfrac_grains_grain_map_h
#define grainfrac_grains_grain_map_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <grainfrac/core/cell_key.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace GrainFrac
{
  /**
   * Which grain each cell belongs to, and each grain's mineral phase.
   *
   * A grain is a set of cells; inside it the displacement is continuous
   * (GrainNodeTies ties its coincident nodes) and interfaces exist only
   * between cells of different grains. Where the grains come from is the
   * grain model:
   *
   * - `cells': every cell is its own grain (the paper's model), identified
   *   by its partition-independent cell key;
   * - `voronoi': the grain of a cell is the Voronoi region (VoronoiSeeds) its
   *   centre lies in, the seeds drawn inside the specimen;
   * - `mesh': the grain of a cell is its material id, the physical volume of
   *   an imported Gmsh mesh.
   *
   * The phase of a grain is a material id of the Grains entries (its E, nu,
   * density) and, in pairs, selects the interface type (Interfaces/Interface
   * types). With Phase volume fractions given, reinit() draws each grain's
   * phase and writes it into the material id of the grain's cells; without,
   * the cells keep the material ids of the mesh.
   *
   * Everything here is a function of the cells' keys, vertices and material
   * ids and of the seeds, so that it is the same on any number of ranks.
   */
  class GrainMap
  {
  public:
    using CellIterator = dealii::DoFHandler<3>::active_cell_iterator;

    enum class Model
    {
      cells,
      voronoi,
      mesh
    };

    struct Parameters
    {
      Model         model            = Model::cells;
      unsigned int  number_of_grains = 0; // voronoi: 0 means from the size
      double        mean_grain_size  = 0; // m, equivalent sphere diameter
      double        regularity       = 0; // minimum seed distance / size
      std::uint64_t voronoi_seed     = 1;
      /** voronoi: the interface law works in the plane of the two seeds. */
      bool planar_boundaries = true;
      /** voronoi, mesh: faces inside a grain are interfaces too. */
      bool intragranular_cracks = false;
      /** Weibull shape of the grains' modulus factors; 0: homogeneous. */
      double              modulus_homogeneity_index = 0;
      std::uint64_t       modulus_seed              = 1;
      std::vector<double> phase_fractions; // empty: phases from the mesh
      std::uint64_t       phase_seed = 1;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      /** Reads subsection Grains; throws InputError naming an entry. */
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /** Figures of the grain structure, the same on every partition. */
    struct Statistics
    {
      /** Grains that hold at least one cell. */
      unsigned long long n_grains        = 0;
      double             specimen_volume = 0; // m^3
      /** Equivalent sphere diameter of the mean grain volume (m). */
      double mean_grain_size = 0;
      /** Mean over the grains of their equivalent sphere diameters (m). */
      double mean_equivalent_diameter = 0;
      /** Coefficient of variation of the grain volumes. */
      double volume_variation = 0;
      /** Volume fraction of each phase (material id), as realised. */
      std::vector<double> phase_volume_fractions;
    };

    /**
     * Assigns the grains (and, with fractions, the phases) of the locally
     * owned and ghost cells of @p mesh; sets their material ids to the
     * phases. Collective.
     */
    void
    reinit(const Parameters                                &parameters,
           dealii::parallel::distributed::Triangulation<3> &mesh);

    /** The grain of an owned or ghost cell. */
    template <typename Iterator>
    std::uint64_t
    grain_id(const Iterator &cell) const
    {
      return grain_of_active_cell.empty()
               ? partition_independent_key(cell)
               : grain_of_active_cell[cell->active_cell_index()];
    }

    template <typename IteratorA, typename IteratorB>
    bool
    same_grain(const IteratorA &a, const IteratorB &b) const
    {
      return grain_id(a) == grain_id(b);
    }

    /** Whether every grain is one cell. */
    bool
    one_cell_per_grain() const
    {
      return grain_of_active_cell.empty();
    }

    /**
     * Whether the cells of a grain share their nodes: grains of many cells
     * that cannot break through (Intragranular cracks = false).
     */
    bool
    ties_nodes() const
    {
      return !one_cell_per_grain() && !breakable_grains;
    }

    /**
     * Whether cells @p a and @p b share their common nodes, so that no
     * interface lies between them.
     */
    template <typename IteratorA, typename IteratorB>
    bool
    shares_nodes(const IteratorA &a, const IteratorB &b) const
    {
      return !breakable_grains && same_grain(a, b);
    }

    /**
     * Whether the faces inside grains are interfaces (Intragranular cracks
     * = true with grains of many cells).
     */
    bool
    has_intragranular_interfaces() const
    {
      return !one_cell_per_grain() && breakable_grains;
    }

    /** Whether the grains' moduli vary (Modulus homogeneity index > 0). */
    bool
    has_modulus_heterogeneity() const
    {
      return modulus_shape > 0;
    }

    /**
     * The factor on the moduli (E, hence both Lame parameters) of the grain
     * of an owned or ghost cell: Weibull-distributed with shape Modulus
     * homogeneity index and mean 1, drawn from the grain's id and Modulus
     * seed (the same on any partition), at least 0.01.
     */
    template <typename Iterator>
    double
    modulus_factor(const Iterator &cell) const
    {
      return modulus_factor_of_grain(grain_id(cell));
    }

    double
    modulus_factor_of_grain(std::uint64_t grain) const;

    /**
     * modulus_factor() as a function of the cell, for
     * ElasticGrainOperator::reinit(); empty where the moduli do not vary.
     */
    std::function<double(const CellIterator &)>
    modulus_factors() const
    {
      if (!has_modulus_heterogeneity())
        return {};
      return [this](const CellIterator &cell) { return modulus_factor(cell); };
    }

    Model
    model() const
    {
      return grain_model;
    }

    /**
     * Whether a grain boundary is a plane whose normal is known apart from
     * the cell faces that make it up: the Voronoi plane between two seeds
     * (Grain model = voronoi, Grain boundaries = planes).
     */
    bool
    has_boundary_planes() const
    {
      return !seed_points.empty();
    }

    /**
     * The unit normal of the plane between grains @p from and @p to (ids of
     * has_boundary_planes() structures), pointing from @p from to @p to: the
     * direction from one seed to the other, which is normal to the Voronoi
     * plane that bisects them.
     */
    dealii::Tensor<1, 3>
    boundary_plane_normal(std::uint64_t from, std::uint64_t to) const;

    /** The Voronoi seeds by grain id, where has_boundary_planes(). */
    const std::vector<dealii::Point<3>> &
    boundary_plane_seeds() const
    {
      return seed_points;
    }

    /** Set by reinit(). */
    const Statistics &
    statistics() const
    {
      return figures;
    }

    /** The name of @p model in the parameter file. */
    static std::string
    model_name(Model model);

  private:
    /** Draws each grain's phase; sets the cells' material ids. */
    void
    assign_phases(const Parameters                                &parameters,
                  dealii::parallel::distributed::Triangulation<3> &mesh,
                  const std::vector<std::uint64_t>                &grain_ids,
                  const std::vector<long long> &grain_volumes);

    Model                      grain_model      = Model::cells;
    bool                       breakable_grains = false;
    double                     modulus_shape    = 0;
    std::uint64_t              modulus_seed     = 1;
    std::vector<std::uint64_t> grain_of_active_cell; // empty: cells model
    // The Voronoi seeds, indexed by grain id, where boundaries are planes.
    std::vector<dealii::Point<3>> seed_points;
    Statistics                    figures;
  };
} // namespace GrainFrac

#endif
