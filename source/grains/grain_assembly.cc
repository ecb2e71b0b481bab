#include <deal.II/fe/fe_dgq.h>

#include <grainfrac/grains/grain_assembly.h>

namespace GrainFrac
{
  GrainAssembly::GrainAssembly(const MPI_Comm communicator)
      : mpi_communicator(communicator)
      , triangulation(communicator)
      , fe(dealii::FE_DGQ<3>(1), 3)
  {
  }

  void
  GrainAssembly::build_grain_structure(const GrainMap::Parameters &parameters)
  {
    grains_of_cells.reinit(parameters, triangulation);
  }

  void
  GrainAssembly::distribute_dofs()
  {
    dofs.reinit(triangulation);
    dofs.distribute_dofs(fe);
  }

  void
  GrainAssembly::distribute(const GrainMaterials      &materials,
                            const bool                 build_operator,
                            const GrainNodeTies::Scope tie_scope)
  {
    grain_materials = materials;
    if (dofs.n_dofs() == 0)
      distribute_dofs();
    // The cells of a grain of many cells share their nodes (all cells do in
    // a specimen that starts continuous): the layout holds the ghost cells
    // around each owned vertex so that GrainNodeTies can make them one node.
    DofLayout::SharesNodes shares_nodes;
    if (tie_scope == GrainNodeTies::Scope::specimen)
      shares_nodes = [](const DofLayout::CellIterator &,
                        const DofLayout::CellIterator &) { return true; };
    else if (grains_of_cells.ties_nodes())
      shares_nodes = [this](const DofLayout::CellIterator &a,
                            const DofLayout::CellIterator &b) {
        return grains_of_cells.shares_nodes(a, b);
      };
    cell_layout.reinit(dofs,
                       ElasticGrainOperator::classify_cells(dofs),
                       ElasticGrainOperator::n_categories,
                       shares_nodes);
    if (build_operator)
      build_grain_operator();
    node_ties.reinit(cell_layout, grains_of_cells, tie_scope);
  }

  void
  GrainAssembly::build_grain_operator()
  {
    grain_operator.reinit(cell_layout,
                          grain_materials,
                          grains_of_cells.modulus_factors());
  }
} // namespace GrainFrac
