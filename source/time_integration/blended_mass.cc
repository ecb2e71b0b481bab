#include <deal.II/lac/full_matrix.h>

#include <grainfrac/time_integration/blended_mass.h>

#include <array>
#include <vector>

namespace GrainFrac
{
  namespace
  {
    using V = VectorizedDouble;

    /** y = B x over the 8 nodes of one component of one batch. */
    void
    multiply_block(const double *__restrict block,
                   const double *__restrict x,
                   double *__restrict y)
    {
      for (unsigned int i = 0; i < 8; ++i)
        {
          V sum = {};
          for (unsigned int j = 0; j < 8; ++j)
            sum +=
              load(block + (8 * i + j) * simd_width) * load(x + j * simd_width);
          store(y + i * simd_width, sum);
        }
    }

    /**
     * Writes lane @p lane of one block and of its inverse: the blend of
     * the cell's @p consistent and @p lumped masses with share @p beta, the
     * consistent coupling to the nodes prescribed in @p mask moved onto the
     * free nodes' diagonals; prescribed nodes keep their lumped mass alone,
     * and their rows and columns of the inverse stay 0.
     */
    void
    write_lane(const std::array<double, 64> &consistent,
               const std::array<double, 8>  &lumped,
               const unsigned int            mask,
               const double                  beta,
               const unsigned int            lane,
               double                       *matrix,
               double                       *inverse)
    {
      dealii::FullMatrix<double> blend(8, 8), free_block;
      std::vector<unsigned int>  free_nodes;
      for (unsigned int i = 0; i < 8; ++i)
        {
          if (mask & (1u << i))
            {
              blend(i, i) = lumped[i];
              continue;
            }
          free_nodes.push_back(i);
          blend(i, i) += (1 - beta) * lumped[i];
          for (unsigned int j = 0; j < 8; ++j)
            if (mask & (1u << j))
              blend(i, i) += beta * consistent[8 * i + j];
            else
              blend(i, j) += beta * consistent[8 * i + j];
        }
      free_block.reinit(free_nodes.size(), free_nodes.size());
      for (unsigned int i = 0; i < free_nodes.size(); ++i)
        for (unsigned int j = 0; j < free_nodes.size(); ++j)
          free_block(i, j) = blend(free_nodes[i], free_nodes[j]);
      if (!free_nodes.empty())
        free_block.gauss_jordan();
      for (unsigned int i = 0; i < 8; ++i)
        for (unsigned int j = 0; j < 8; ++j)
          matrix[(8 * i + j) * simd_width + lane] = blend(i, j);
      for (unsigned int i = 0; i < free_nodes.size(); ++i)
        for (unsigned int j = 0; j < free_nodes.size(); ++j)
          inverse[(8 * free_nodes[i] + free_nodes[j]) * simd_width + lane] =
            free_block(i, j);
    }
  } // namespace

  void
  BlendedMass::reinit(const DofLayout            &dof_layout,
                      const ElasticGrainOperator &grains,
                      const AlignedDoubles       &inverse_lumped_mass,
                      const double                consistent_share)
  {
    fraction = consistent_share;
    layout   = &dof_layout;
    matrices.clear();
    inverses.clear();
    block_of.clear();
    if (!active())
      return;

    const unsigned int n_batches = dof_layout.n_owned_batches();
    block_of.resize(3 * n_batches);
    // Per batch: which components have a prescribed node in some lane. A
    // batch without any shares one block over its three components.
    std::vector<std::array<unsigned int, 3>> masks(dof_layout.n_owned_slots());
    unsigned int                             n_blocks = 0;
    for (unsigned int b = 0; b < n_batches; ++b)
      {
        bool constrained[3] = {false, false, false};
        for (unsigned int lane = 0; lane < simd_width; ++lane)
          {
            const unsigned int s = b * simd_width + lane;
            for (unsigned int c = 0; c < 3; ++c)
              {
                masks[s][c] = 0;
                if (dof_layout.is_padding(s))
                  continue;
                for (unsigned int n = 0; n < 8; ++n)
                  if (inverse_lumped_mass[dof_layout.offset(s, c, n)] == 0.)
                    masks[s][c] |= 1u << n;
                constrained[c] = constrained[c] || masks[s][c] != 0;
              }
          }
        // The shared block only if a component uses it.
        const bool any_free =
          !(constrained[0] && constrained[1] && constrained[2]);
        const unsigned int shared = any_free ? n_blocks++ : 0;
        for (unsigned int c = 0; c < 3; ++c)
          block_of[3 * b + c] = constrained[c] ? n_blocks++ : shared;
      }
    matrices.assign(std::size_t(n_blocks) * block_size, 0.);
    inverses.assign(std::size_t(n_blocks) * block_size, 0.);

    for (unsigned int s = 0; s < dof_layout.n_owned_slots(); ++s)
      {
        if (dof_layout.is_padding(s))
          continue;
        const unsigned int    b = s / simd_width, lane = s % simd_width;
        const auto            consistent = grains.consistent_mass(s);
        std::array<double, 8> lumped;
        for (unsigned int n = 0; n < 8; ++n)
          lumped[n] = grains.node_mass(s, n);
        // Each block of the batch once: components that share it have no
        // prescribed node in the batch, so mask 0 in this lane too.
        for (unsigned int c = 0; c < 3; ++c)
          {
            const unsigned int block = block_of[3 * b + c];
            if ((c > 0 && block == block_of[3 * b]) ||
                (c > 1 && block == block_of[3 * b + 1]))
              continue;
            write_lane(consistent,
                       lumped,
                       masks[s][c],
                       fraction,
                       lane,
                       matrices.data() + std::size_t(block) * block_size,
                       inverses.data() + std::size_t(block) * block_size);
          }
      }
  }

  void
  BlendedMass::apply_inverse(const AlignedDoubles &force,
                             AlignedDoubles       &acceleration) const
  {
    for (unsigned int b = 0; b < layout->n_owned_batches(); ++b)
      for (unsigned int c = 0; c < 3; ++c)
        {
          const std::size_t first = std::size_t(b) * DofLayout::dofs_per_batch +
                                    c * DofLayout::component_stride;
          multiply_block(inverse_block(b, c),
                         force.data() + first,
                         acceleration.data() + first);
        }
  }

  void
  BlendedMass::apply(const AlignedDoubles &x, AlignedDoubles &y) const
  {
    for (unsigned int b = 0; b < layout->n_owned_batches(); ++b)
      for (unsigned int c = 0; c < 3; ++c)
        {
          const std::size_t first = std::size_t(b) * DofLayout::dofs_per_batch +
                                    c * DofLayout::component_stride;
          multiply_block(block(b, c), x.data() + first, y.data() + first);
        }
  }
} // namespace GrainFrac
