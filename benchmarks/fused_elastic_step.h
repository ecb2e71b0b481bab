#ifndef grainfrac_benchmarks_fused_elastic_step_h
#define grainfrac_benchmarks_fused_elastic_step_h

#include <deal.II/base/tensor.h>

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/gauss_points.h>
#include <grainfrac/core/simd.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/grains/elastic_kernel.h>
#include <grainfrac/interfaces/interface_kernel.h>
#include <grainfrac/interfaces/interface_set.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace GrainFrac
{
  /**
   * The cell-centric fused step of doc/benchmark.md, written for the
   * benchmark to measure what it would gain before GrainFrac's kernels are
   * rewritten around it: one sweep over the cell batches in which each batch
   * computes its grain force, the forces of its six faces on its own nodes
   * (every interface is evaluated twice, once from each side, with the jump
   * u_other - u_own and the outward normal of the own side; the linear law
   * gives exactly opposite tractions), and the central-difference update of
   * its own velocity and displacement. There is no force array and no
   * scatter; the displacement is double-buffered, because the neighbours of
   * a batch still read the old values after it has moved.
   *
   * What it does not store but derives: the face normals and areas of an
   * affine cell follow from its inverse Jacobian (row d of J^{-1} is normal
   * to the faces of direction d, and Nanson's formula gives their area from
   * det J), and the inverse mass is one value per node, not per component.
   * A boundary face points at its own cell (a valid address) and keeps zero
   * stiffnesses, so it adds no force and needs no branch.
   *
   * Its limits, which the production kernels would have to lift: affine
   * cells only, one material, the linear interface law, neighbours whose
   * face nodes match across the face as in a structured mesh (a general
   * mesh needs one orientation byte per face), no prescribed nodes or
   * damping. The constructor refuses a mesh outside them.
   */
  class FusedElasticStep
  {
  public:
    using V = VectorizedDouble;

    FusedElasticStep(const DofLayout            &layout,
                     const ElasticGrainOperator &grains,
                     const InterfaceSet         &interfaces,
                     const double                lame_lambda,
                     const double                shear_modulus)
        : n_batches(layout.n_owned_batches())
        , geometry(std::size_t(n_batches) * 10 * simd_width, 0.)
        , lambda(broadcast(lame_lambda))
        , mu(broadcast(shear_modulus))
        , neighbour(std::size_t(n_batches) * 6 * simd_width)
        , stiffness(std::size_t(n_batches) * 6 * 3 * simd_width, 0.)
        , inverse_node_mass(std::size_t(n_batches) * 8 * simd_width, 0.)
    {
      const auto [affine_begin, affine_end] =
        layout.batch_range(ElasticGrainOperator::affine_cells);
      refuse_unless(affine_begin == 0 && affine_end == n_batches,
                    "every cell must be affine");
      refuse_unless(!interfaces.nodal_integration(),
                    "the interfaces must use Gauss points");
      // Boundary faces (and padding lanes) point at their own cell; their
      // stiffnesses stay zero. Padding lanes get an identity inverse
      // Jacobian and zero JxW, so that their face normals stay finite.
      for (unsigned int b = 0; b < n_batches; ++b)
        for (unsigned int k = 0; k < 3; ++k)
          for (unsigned int l = 0; l < simd_width; ++l)
            geometry[std::size_t(b) * 10 * simd_width +
                     (k * 3 + k) * simd_width + l] = 1.;
      for (unsigned int b = 0; b < n_batches; ++b)
        for (unsigned int f = 0; f < 6; ++f)
          for (unsigned int l = 0; l < simd_width; ++l)
            neighbour[(std::size_t(b) * 6 + f) * simd_width + l] =
              b * DofLayout::dofs_per_batch + l;

      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          {
            if (interfaces.face(b, l).area == 0)
              continue;
            const std::uint32_t *sides[2] = {interfaces.minus_offsets(b),
                                             interfaces.plus_offsets(b)};
            for (unsigned int side = 0; side < 2; ++side)
              {
                const std::uint32_t *own        = sides[side];
                const std::uint32_t *other      = sides[1 - side];
                const auto [own_base, own_face] = cell_and_face(own, l);
                const std::uint32_t other_base  = cell_and_face(other, l).first;
                // Only faces this rank owns the cell of are evaluated.
                const unsigned int own_batch =
                  own_base / DofLayout::dofs_per_batch;
                if (own_batch >= n_batches)
                  continue;
                const unsigned int d = own_face / 2;
                for (unsigned int v = 0; v < 4; ++v)
                  refuse_unless(node(other[v * simd_width + l]) ==
                                  (node(own[v * simd_width + l]) ^ (1u << d)),
                                "the face nodes of two neighbours must match "
                                "as in a structured mesh");
                const unsigned int own_lane = own_base % simd_width;
                const std::size_t  entry =
                  (std::size_t(own_batch) * 6 + own_face) * simd_width +
                  own_lane;
                neighbour[entry] = other_base;
                for (unsigned int k = 0; k < 3; ++k)
                  stiffness[(std::size_t(own_batch) * 6 + own_face) * 3 *
                              simd_width +
                            k * simd_width + own_lane] =
                    interfaces.stiffness(b, k)[l];
              }
          }

      // The inverse Jacobian and JxW of each affine cell (J's columns are
      // the edges from vertex 0 along x, y and z), and 1/m per node.
      for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
        {
          if (layout.is_padding(s))
            continue;
          const auto          &cell = layout.cell(s);
          const unsigned int   b = s / simd_width, l = s % simd_width;
          dealii::Tensor<2, 3> J;
          for (unsigned int d = 0; d < 3; ++d)
            for (unsigned int c = 0; c < 3; ++c)
              J[c][d] = cell->vertex(1u << d)[c] - cell->vertex(0)[c];
          const auto    inverse = dealii::invert(J);
          double *const target =
            geometry.data() + std::size_t(b) * 10 * simd_width;
          for (unsigned int k = 0; k < 3; ++k)
            for (unsigned int d = 0; d < 3; ++d)
              target[(k * 3 + d) * simd_width + l] = inverse[k][d];
          target[9 * simd_width + l] = dealii::determinant(J) / 8.;
          for (unsigned int n = 0; n < 8; ++n)
            inverse_node_mass[(std::size_t(b) * 8 + n) * simd_width + l] =
              1. / grains.node_mass(s, n);
        }
    }

    /**
     * One step from @p u_old (owned and ghost values) and @p velocity:
     * writes the advanced velocity and the new displacement @p u_new.
     */
    void
    step(const AlignedDoubles &u_old,
         AlignedDoubles       &u_new,
         AlignedDoubles       &velocity,
         const double          dt) const
    {
      constexpr auto &psi    = InterfaceKernel::FaceShape<false>::psi;
      constexpr auto  stride = DofLayout::component_stride;
      const double   *uo     = u_old.data();
      const V         dt_v   = broadcast(dt);
      for (unsigned int b = 0; b < n_batches; ++b)
        {
          const std::size_t first = std::size_t(b) * DofLayout::dofs_per_batch;
          V                 u[24], force[24];
          for (unsigned int i = 0; i < 24; ++i)
            u[i] = load(uo + first + i * simd_width);
          const V *cell_geometry = reinterpret_cast<const V *>(
            geometry.data() + std::size_t(b) * 10 * simd_width);
          ElasticKernel::apply_batch<true>(u, cell_geometry, lambda, mu, force);

          // Det J = 8 JxW; by Nanson's formula a face of direction d has
          // area det J |row d of J^{-1}| (the reference face has area 1).
          const V det = 8. * cell_geometry[9];
          for (unsigned int f = 0; f < 6; ++f)
            {
              const unsigned int d       = f / 2;
              const double       outward = (f % 2 == 0) ? -1. : 1.;
              const V           *row     = cell_geometry + 3 * d;
              const V            length =
                sqrt(row[0] * row[0] + row[1] * row[1] + row[2] * row[2]);
              const V           normal[3] = {outward * row[0] / length,
                                             outward * row[1] / length,
                                             outward * row[2] / length};
              const V           jxw       = 0.25 * det * length;
              const std::size_t entry = (std::size_t(b) * 6 + f) * simd_width;
              const V           k_t   = load(stiffness.data() + (entry * 3));
              const V k_s = load(stiffness.data() + (entry * 3 + simd_width));
              const V k_penalty =
                load(stiffness.data() + (entry * 3 + 2 * simd_width));

              const std::uint32_t *base = neighbour.data() + entry;
              V                    node_jump[4][3];
              for (unsigned int v = 0; v < 4; ++v)
                {
                  const unsigned int own_node   = face_nodes[f][v];
                  const unsigned int other_node = own_node ^ (1u << d);
                  std::uint32_t      index[simd_width];
                  for (unsigned int l = 0; l < simd_width; ++l)
                    index[l] = base[l] + other_node * simd_width;
                  for (unsigned int c = 0; c < 3; ++c)
                    node_jump[v][c] =
                      gather(uo + c * stride, index) - u[c * 8 + own_node];
                }
              V weighted_traction[4][3];
              for (unsigned int q = 0; q < 4; ++q)
                {
                  V jump[3];
                  for (unsigned int c = 0; c < 3; ++c)
                    jump[c] = psi[q][0] * node_jump[0][c] +
                              psi[q][1] * node_jump[1][c] +
                              psi[q][2] * node_jump[2][c] +
                              psi[q][3] * node_jump[3][c];
                  const V opening =
                    InterfaceKernel::normal_opening(jump, normal);
                  const V k_n = select_non_negative(opening, k_t, k_penalty);
                  const V normal_part = (k_n - k_s) * opening;
                  for (unsigned int c = 0; c < 3; ++c)
                    weighted_traction[q][c] =
                      jxw * (k_s * jump[c] + normal_part * normal[c]);
                }
              for (unsigned int v = 0; v < 4; ++v)
                for (unsigned int c = 0; c < 3; ++c)
                  force[c * 8 + face_nodes[f][v]] +=
                    psi[0][v] * weighted_traction[0][c] +
                    psi[1][v] * weighted_traction[1][c] +
                    psi[2][v] * weighted_traction[2][c] +
                    psi[3][v] * weighted_traction[3][c];
            }

          double *const       vb = velocity.data() + first;
          double *const       un = u_new.data() + first;
          const double *const invm =
            inverse_node_mass.data() + std::size_t(b) * 8 * simd_width;
          for (unsigned int c = 0; c < 3; ++c)
            for (unsigned int n = 0; n < 8; ++n)
              {
                const unsigned int i     = c * 8 + n;
                const V            v_new = load(vb + i * simd_width) +
                                dt_v * load(invm + n * simd_width) * force[i];
                store(vb + i * simd_width, v_new);
                store(un + i * simd_width, u[i] + dt_v * v_new);
              }
        }
    }

    /**
     * The bytes a step streams per owned cell: u read and the new u written,
     * v read and written, 1/m per node, the cell's geometry, and per face
     * the neighbour's offset and three stiffnesses (the gathers of the
     * neighbours' nodes hit cache and are not counted).
     */
    double
    bytes_per_cell() const
    {
      return 4 * DofLayout::dofs_per_cell * sizeof(double) +
             8 * sizeof(double) + 10 * sizeof(double) +
             6 * (sizeof(std::uint32_t) + 3 * sizeof(double));
    }

  private:
    /**
     * The vertices of face f (faces 2d and 2d+1 are those of direction d),
     * in the lexicographic order of the two other directions: with the
     * tensor-product table psi, any consistent order gives the same set of
     * integration points.
     */
    static constexpr unsigned int face_nodes[6][4] = {{0, 2, 4, 6},
                                                      {1, 3, 5, 7},
                                                      {0, 1, 4, 5},
                                                      {2, 3, 6, 7},
                                                      {0, 1, 2, 3},
                                                      {4, 5, 6, 7}};

    static void
    refuse_unless(const bool condition, const std::string &what)
    {
      if (!condition)
        throw std::runtime_error("the fused step needs a simpler mesh: " +
                                 what);
    }

    /** The node (0..7) of a layout offset of component 0. */
    static unsigned int
    node(const std::uint32_t offset)
    {
      return (offset % DofLayout::dofs_per_batch) / simd_width %
             DofLayout::nodes_per_cell;
    }

    /**
     * From the four node offsets of one lane of a face side: the offset of
     * that cell's first value (node 0, component 0) and the number of the
     * face, the direction in which its nodes share a coordinate bit.
     */
    static std::pair<std::uint32_t, unsigned int>
    cell_and_face(const std::uint32_t *offsets, const unsigned int lane)
    {
      const std::uint32_t first      = offsets[lane];
      const std::uint32_t base       = first - node(first) * simd_width;
      unsigned int        common_set = 7, common_clear = 7;
      for (unsigned int v = 0; v < 4; ++v)
        {
          const unsigned int n = node(offsets[v * simd_width + lane]);
          common_set &= n;
          common_clear &= ~n;
        }
      for (unsigned int d = 0; d < 3; ++d)
        {
          if (common_clear & (1u << d))
            return {base, 2 * d};
          if (common_set & (1u << d))
            return {base, 2 * d + 1};
        }
      refuse_unless(false, "a face whose nodes share no coordinate");
      return {0, 0};
    }

    const unsigned int         n_batches;
    AlignedDoubles             geometry;
    const V                    lambda;
    const V                    mu;
    std::vector<std::uint32_t> neighbour;
    AlignedDoubles             stiffness;
    AlignedDoubles             inverse_node_mass;
  };
} // namespace GrainFrac

#endif
