#ifndef grainfrac_grains_elastic_grain_operator_h
#define grainfrac_grains_elastic_grain_operator_h

#include <deal.II/base/symmetric_tensor.h>

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/grains/grain_materials.h>

#include <array>
#include <functional>
#include <vector>

namespace GrainFrac
{
  /**
   * The grain interiors: isotropic linear elastic FE_DGQ(1) hexahedra with
   * 2x2x2 Gauss points, and their lumped (vertex-quadrature) mass.
   *
   * The operator precomputes the geometry once: for affine cells
   * (parallelepipeds, the structured meshes) one inverse Jacobian and JxW per
   * cell, for general hexahedra one per quadrature point. The layout groups
   * the two kinds in separate batches so that each runs its own kernel.
   */
  class ElasticGrainOperator
  {
  public:
    enum Category : unsigned int
    {
      affine_cells  = 0,
      general_cells = 1,
      n_categories  = 2
    };

    /** The category of each active cell (indexed by active_cell_index). */
    static std::vector<unsigned int>
    classify_cells(const dealii::DoFHandler<3> &dof_handler);

    /**
     * The factor on the moduli (E and so both Lame parameters) of a cell:
     * heterogeneous stiffness (GrainMap::modulus_factor()). Empty: 1.
     */
    using ModulusFactor =
      std::function<double(const DofLayout::CellIterator &)>;

    void
    reinit(const DofLayout      &layout,
           const GrainMaterials &materials,
           const ModulusFactor  &modulus_factor = {});

    /**
     * force = -K u on the owned cells (ghost slots are not written). With
     * @p strain_energy, also adds the strain energy of the owned grains
     * there in the same pass, exactly the value strain_energy() gives; the
     * forces are the same bits either way.
     */
    void
    apply(const AlignedDoubles &u,
          AlignedDoubles       &force,
          ExactSum             *strain_energy = nullptr) const;

    /**
     * apply() on the owned cell batches [@p first, @p end) only (the
     * explicit step's sweep, block by block): the same bits.
     */
    void
    apply(const AlignedDoubles &u,
          AlignedDoubles       &force,
          ExactSum             *strain_energy,
          unsigned int          first,
          unsigned int          end) const;

    /**
     * Elastic strain energy of the owned grains (J), summed exactly over the
     * cells (sum_over_ranks() gives the total).
     */
    ExactSum
    strain_energy(const AlignedDoubles &u) const;

    /** Volume average of the stress in each owned slot (Pa). */
    std::vector<dealii::SymmetricTensor<2, 3>>
    cell_stresses(const AlignedDoubles &u) const;

    /** Lumped nodal mass in the layout (kg); zero in padding and ghosts. */
    const AlignedDoubles &
    lumped_mass() const
    {
      return mass;
    }

    /** The factor on the moduli of slot @p s (owned or ghost; 1 if none). */
    double
    modulus_factor(const unsigned int s) const
    {
      return modulus_factors.empty() ? 1. : modulus_factors[s];
    }

    /** The largest factor on the moduli of this rank's slots. */
    double
    largest_modulus_factor() const;

    /** The paper's bulk stable step, min over owned cells of h_e / c_p (s). */
    double
    local_bulk_time_step_limit() const
    {
      return bulk_time_step_limit;
    }

    /**
     * Bytes of cell data (geometry, Lame parameters) apply() reads besides
     * the nodal arrays: what the benchmark's bandwidth floor counts.
     */
    std::size_t
    cell_data_bytes() const
    {
      return (geometry.size() + lambda.size() + mu.size()) * sizeof(double);
    }

    /** Volume of the cell in @p slot (m^3). */
    double
    cell_volume(const unsigned int slot) const
    {
      return volumes[slot];
    }

    /**
     * The consistent mass rho int N_i N_j dV of the cell in @p slot (kg),
     * row-major 8 x 8 over its nodes, with the 2 x 2 x 2 Gauss points of the
     * stiffness. Its row sums are the lumped masses (sum_j N_j = 1), so a
     * blend of the two keeps every node's share of the mass.
     */
    std::array<double, 64>
    consistent_mass(unsigned int slot) const;

    /** Lumped mass of one node (kg), also for ghost slots. */
    double
    node_mass(const unsigned int slot, const unsigned int node) const
    {
      return node_masses[std::size_t(slot) * 8 + node];
    }

    const DofLayout &
    dof_layout() const
    {
      return *layout;
    }

  private:
    /**
     * The kernel of the affine or the general cells on the batches
     * [@p first, @p end) of those that are of that kind.
     */
    template <bool affine, bool with_stress, bool with_energy>
    void
    loop(const AlignedDoubles &u,
         AlignedDoubles       *force,
         VectorizedDouble     *stresses,
         ExactSum             *energy,
         unsigned int          first = 0,
         unsigned int end = dealii::numbers::invalid_unsigned_int) const;

    const DofLayout         *layout = nullptr;
    AlignedDoubles           geometry;
    std::vector<std::size_t> geometry_offset;
    AlignedDoubles           lambda;
    AlignedDoubles           mu;
    AlignedDoubles           mass;
    std::vector<double>      node_masses;
    std::vector<double>      volumes;
    std::vector<double>      modulus_factors; // per slot; empty: all 1
    double                   bulk_time_step_limit = 0;
  };
} // namespace GrainFrac

#endif
