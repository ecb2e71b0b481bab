#ifndef grainfrac_grains_grain_assembly_h
#define grainfrac_grains_grain_assembly_h

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_system.h>

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/grains/grain_map.h>
#include <grainfrac/grains/grain_materials.h>
#include <grainfrac/grains/grain_node_ties.h>

#include <mpi.h>

namespace GrainFrac
{
  /**
   * The deformable grains of a specimen, built once: the mesh, its
   * discontinuous Q1 degrees of freedom, the grain structure, the materials,
   * the SIMD layout of the cells, the grain operator (stiffness and lumped
   * mass) and the ties of the grains of many cells.
   *
   * Everything that works on the grains (the explicit operator, the static
   * solver, the stable step, the benchmark and the unit tests) takes them
   * from here, so that the assembly is written once. Building takes three
   * calls, in order, because the run reports the time of each phase and
   * checks its input between them:
   *
   *   mesh() filled (coarse mesh, manifolds, refinement),
   *   build_grain_structure(), then distribute().
   */
  class GrainAssembly
  {
  public:
    explicit GrainAssembly(MPI_Comm communicator);

    /** The mesh, to be filled before build_grain_structure(). */
    dealii::parallel::distributed::Triangulation<3> &
    mesh()
    {
      return triangulation;
    }

    const dealii::parallel::distributed::Triangulation<3> &
    mesh() const
    {
      return triangulation;
    }

    /**
     * Assigns the grains of @p parameters to the cells (and the phases to
     * their material ids). Without this call every cell is a grain.
     * Collective.
     */
    void
    build_grain_structure(const GrainMap::Parameters &parameters);

    /**
     * Distributes the degrees of freedom on the mesh as it is; distribute()
     * does it if it has not been done (the benchmark measures the memory of
     * deal.II's objects before GrainFrac's).
     */
    void
    distribute_dofs();

    /**
     * Distributes the degrees of freedom (unless distribute_dofs() did),
     * lays out the cells (those of one
     * grain sharing their nodes) and builds the grain operator with the
     * moduli of @p materials and the ties (of @p tie_scope: the grains of
     * many cells, or the whole specimen for extrinsic insertion). With
     * @p build_grain_operator
     * false the operator is left for build_grain_operator(), so that a test
     * can watch it refuse a cell. Collective.
     */
    void
    distribute(const GrainMaterials &materials,
               bool                  build_grain_operator = true,
               GrainNodeTies::Scope  tie_scope = GrainNodeTies::Scope::grains);

    /** Builds (or rebuilds) the grain operator from the layout. */
    void
    build_grain_operator();

    const dealii::DoFHandler<3> &
    dof_handler() const
    {
      return dofs;
    }

    const GrainMap &
    grain_map() const
    {
      return grains_of_cells;
    }

    const GrainMaterials &
    materials() const
    {
      return grain_materials;
    }

    const DofLayout &
    layout() const
    {
      return cell_layout;
    }

    const ElasticGrainOperator &
    grains() const
    {
      return grain_operator;
    }

    /** The tied nodes of the grains of many cells (or of the specimen). */
    const GrainNodeTies &
    ties() const
    {
      return node_ties;
    }

    /** The ties, for extrinsic insertion, which parts them. */
    GrainNodeTies &
    ties()
    {
      return node_ties;
    }

    /**
     * Marks the tied components that @p inverse_mass prescribes (0 there),
     * so that the ties keep them (GrainNodeTies::mark_prescribed()).
     */
    void
    mark_prescribed_ties(const AlignedDoubles &inverse_mass)
    {
      node_ties.mark_prescribed(inverse_mass);
    }

    MPI_Comm
    communicator() const
    {
      return mpi_communicator;
    }

  private:
    MPI_Comm                                        mpi_communicator;
    dealii::parallel::distributed::Triangulation<3> triangulation;
    dealii::FESystem<3>                             fe;
    dealii::DoFHandler<3>                           dofs;
    GrainMap                                        grains_of_cells;
    GrainMaterials                                  grain_materials;
    DofLayout                                       cell_layout;
    ElasticGrainOperator                            grain_operator;
    GrainNodeTies                                   node_ties;
  };
} // namespace GrainFrac

#endif
