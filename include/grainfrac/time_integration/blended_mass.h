#ifndef grainfrac_time_integration_blended_mass_h
#define grainfrac_time_integration_blended_mass_h

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/simd.h>
#include <grainfrac/grains/elastic_grain_operator.h>

#include <cstddef>
#include <vector>

namespace GrainFrac
{
  /**
   * The grains' mass as a blend of the lumped and the consistent mass,
   *
   *   M = (1 - beta) M_lumped + beta M_consistent,
   *
   * for grains of one cell, whose discontinuous displacement makes M block
   * diagonal: one 8 x 8 block per cell, the same for the three components.
   * Each block is inverted once, so the central difference stays explicit
   * (a = M^{-1} f is a small dense product per cell). beta = 1/2 cancels the
   * leading dispersion error of the lumped lattice (too slow at short
   * waves) against the consistent one's (too fast): doc/validation.md,
   * "Convergence and dispersion", measures it.
   *
   * A prescribed component of a node keeps its lumped mass and no coupling:
   * in its block the consistent coupling to the node's free neighbours
   * moves onto their diagonals, so every row still sums to the node's
   * lumped mass (mass and momentum are those of the lumped mass), the
   * reaction of the prescribed node is its lumped inertia less its force,
   * as with the lumped mass, and the blocks stay symmetric positive
   * definite. Cells with a prescribed component get blocks of their own for
   * that component; all others share one block per cell.
   *
   * Storage: 2 x 64 doubles per cell (block and inverse), stored per batch
   * as [i][j][lane] so that one SIMD load reads an entry of simd_width
   * cells.
   */
  class BlendedMass
  {
  public:
    /**
     * Builds the blocks with the consistent share @p fraction (0 leaves the
     * object inactive and stores nothing). Prescribed components are those
     * whose entry of @p inverse_lumped_mass is 0 (BoundaryConditions::
     * constrain_inverse_mass()).
     */
    void
    reinit(const DofLayout            &layout,
           const ElasticGrainOperator &grains,
           const AlignedDoubles       &inverse_lumped_mass,
           double                      fraction);

    bool
    active() const
    {
      return fraction > 0;
    }

    double
    consistent_fraction() const
    {
      return fraction;
    }

    /** a = M^{-1} f on the owned batches; 0 in prescribed components. */
    void
    apply_inverse(const AlignedDoubles &force,
                  AlignedDoubles       &acceleration) const;

    /** y = M x on the owned batches. */
    void
    apply(const AlignedDoubles &x, AlignedDoubles &y) const;

    /** The block of one owned batch and component, [i][j][lane]. */
    const double *
    block(const unsigned int batch, const unsigned int component) const
    {
      return matrices.data() + block_start(batch, component);
    }

    /** Its inverse; rows and columns of prescribed components are 0. */
    const double *
    inverse_block(const unsigned int batch, const unsigned int component) const
    {
      return inverses.data() + block_start(batch, component);
    }

    static constexpr std::size_t block_size = 64 * simd_width;

  private:
    std::size_t
    block_start(const unsigned int batch, const unsigned int component) const
    {
      return std::size_t(block_of[3 * batch + component]) * block_size;
    }

    double                    fraction = 0;
    const DofLayout          *layout   = nullptr;
    AlignedDoubles            matrices;
    AlignedDoubles            inverses;
    std::vector<unsigned int> block_of; // [3 batch + component]
  };
} // namespace GrainFrac

#endif
