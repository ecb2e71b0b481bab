#ifndef grainfrac_interfaces_interface_kernel_h
#define grainfrac_interfaces_interface_kernel_h

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/core/gauss_points.h>
#include <grainfrac/core/simd.h>
#include <grainfrac/interfaces/interface_set.h>

#include <array>

namespace GrainFrac
{
  /**
   * The loop shared by every interface law: gather the displacement jump at
   * the four face nodes of a batch of faces, interpolate it to the four
   * integration points, let the law turn each jump into a traction, and
   * scatter the nodal forces back, +F on the minus side and -F on the plus
   * side (the traction pulls the two faces together). Run the batches pass
   * by pass (InterfaceSet::pass_batches(), add_deferred_forces()) or in the
   * order of the explicit step's sweep (InterfaceSet::sweep_batches()), so
   * that every node sums its forces in an order its cell fixes.
   */
  namespace InterfaceKernel
  {
    using V = VectorizedDouble;

    /** What a law sees at one batch of integration points. */
    struct PointKinematics
    {
      V jump[3];             // [[u]] = u_plus - u_minus (m)
      V normal[3];           // unit normal from minus to plus
      V k_t, k_s, k_penalty; // initial stiffnesses (Pa/m)
    };

    /**
     * The normal opening [[u]].n of a jump, for one point (double) or a
     * batch of them (VectorizedDouble); positive when the faces separate.
     */
    template <typename Number>
    inline Number
    normal_opening(const Number jump[3], const Number normal[3])
    {
      return jump[0] * normal[0] + jump[1] * normal[1] + jump[2] * normal[2];
    }

    /** The tangential part [[u]] - ([[u]].n) n of a jump. */
    template <typename Number>
    inline void
    shear_jump(const Number jump[3],
               const Number normal[3],
               const Number normal_jump,
               Number       shear[3])
    {
      for (unsigned int c = 0; c < 3; ++c)
        shear[c] = jump[c] - normal_jump * normal[c];
    }

    /** psi[q][v]: weight of face node v at integration point q. */
    template <bool nodal>
    struct FaceShape
    {
      static constexpr double b0          = GaussPoints::high;
      static constexpr double b1          = GaussPoints::low;
      static constexpr double gauss[4][4] = {{b0 * b0, b1 *b0, b0 *b1, b1 *b1},
                                             {b1 * b0, b0 *b0, b1 *b1, b0 *b1},
                                             {b0 * b1, b1 *b1, b0 *b0, b1 *b0},
                                             {b1 * b1, b0 *b1, b1 *b0, b0 *b0}};
      static constexpr double identity[4][4]     = {{1, 0, 0, 0},
                                                    {0, 1, 0, 0},
                                                    {0, 0, 1, 0},
                                                    {0, 0, 0, 1}};
      static constexpr const double (&psi)[4][4] = nodal ? identity : gauss;
    };

    /** The jump at integration point @p q from the jumps at the face nodes. */
    template <bool nodal, typename Number>
    inline void
    jump_at_point(const Number       node_jump[4][3],
                  const unsigned int q,
                  Number             jump[3])
    {
      constexpr auto &psi = FaceShape<nodal>::psi;
      for (unsigned int c = 0; c < 3; ++c)
        jump[c] = psi[q][0] * node_jump[0][c] + psi[q][1] * node_jump[1][c] +
                  psi[q][2] * node_jump[2][c] + psi[q][3] * node_jump[3][c];
    }

    /**
     * The nodal forces of a face from its weighted tractions (JxW t at each
     * point): the transpose of jump_at_point().
     */
    template <bool nodal, typename Number>
    inline void
    nodal_forces(const Number weighted_traction[4][3], Number node_force[4][3])
    {
      constexpr auto &psi = FaceShape<nodal>::psi;
      for (unsigned int v = 0; v < 4; ++v)
        for (unsigned int c = 0; c < 3; ++c)
          node_force[v][c] = psi[0][v] * weighted_traction[0][c] +
                             psi[1][v] * weighted_traction[1][c] +
                             psi[2][v] * weighted_traction[2][c] +
                             psi[3][v] * weighted_traction[3][c];
    }

    /**
     * The values of one face node on one side of a batch: one aligned load
     * where the side is packed (InterfaceSet::side_is_packed()), else one
     * per lane.
     */
    inline V
    side_values(const double        *values,
                const std::uint32_t *offsets,
                const bool           packed)
    {
      return packed ? load(values + offsets[0]) : gather(values, offsets);
    }

    /** values[offsets[l]] += add[l], as one vector where the side is packed. */
    inline void
    add_to_side(double              *values,
                const std::uint32_t *offsets,
                const bool           packed,
                const V              add)
    {
      if (packed)
        store(values + offsets[0], load(values + offsets[0]) + add);
      else
        for (unsigned int l = 0; l < simd_width; ++l)
          values[offsets[l]] += add[l];
    }

    /** values[offsets[l]] -= subtract[l], as add_to_side(). */
    inline void
    subtract_from_side(double              *values,
                       const std::uint32_t *offsets,
                       const bool           packed,
                       const V              subtract)
    {
      if (packed)
        store(values + offsets[0], load(values + offsets[0]) - subtract);
      else
        for (unsigned int l = 0; l < simd_width; ++l)
          values[offsets[l]] -= subtract[l];
    }

    /**
     * How many batches ahead the face loop asks for the nodal rows it will
     * read and add. Out of cache (64,000 cells and more) the loop otherwise
     * waits for them: they follow the faces, not one stream the hardware
     * prefetcher would see (doc/benchmark.md).
     */
    constexpr unsigned int prefetch_distance = 4;

    /**
     * Prefetches the displacement (and, with @p force, the force) rows of
     * both sides of batch @p ahead, if it is below @p end: one row per face
     * node and component of a packed side, one per lane otherwise.
     */
    inline void
    prefetch_sides(const InterfaceSet &interfaces,
                   const double       *u,
                   AlignedDoubles     *force,
                   const unsigned int  ahead,
                   const unsigned int  end)
    {
      if (ahead >= end)
        return;
      constexpr auto stride = DofLayout::component_stride;
      for (unsigned int side = 0; side < 2; ++side)
        {
          const std::uint32_t *offsets = side == 0
                                           ? interfaces.minus_offsets(ahead)
                                           : interfaces.plus_offsets(ahead);
          const unsigned int   lanes =
            interfaces.side_is_packed(ahead, side) ? 1 : simd_width;
          for (unsigned int v = 0; v < 4; ++v)
            for (unsigned int l = 0; l < lanes; ++l)
              for (unsigned int c = 0; c < 3; ++c)
                {
                  const std::size_t row =
                    offsets[v * simd_width + l] + c * stride;
                  __builtin_prefetch(u + row);
                  if (force != nullptr)
                    __builtin_prefetch(force->data() + row, 1);
                }
        }
    }

    /**
     * Runs @p traction_at(batch, q, kinematics, traction) for the batches
     * [begin, end); when @p force is not null, adds the nodal forces to it.
     */
    template <bool nodal, typename TractionFunction>
    inline void
    loop(const InterfaceSet   &interfaces,
         const AlignedDoubles &u,
         AlignedDoubles       *force,
         const unsigned int    begin,
         const unsigned int    end,
         TractionFunction    &&traction_at)
    {
      constexpr auto stride = DofLayout::component_stride;
      const double  *ud     = u.data();
      for (unsigned int b = begin; b < end; ++b)
        {
          const std::uint32_t *minus = interfaces.minus_offsets(b);
          const std::uint32_t *plus  = interfaces.plus_offsets(b);

          const bool minus_packed = interfaces.side_is_packed(b, 0);
          const bool plus_packed  = interfaces.side_is_packed(b, 1);
          prefetch_sides(interfaces, ud, force, b + prefetch_distance, end);

          V node_jump[4][3];
          for (unsigned int v = 0; v < 4; ++v)
            for (unsigned int c = 0; c < 3; ++c)
              node_jump[v][c] = side_values(ud + c * stride,
                                            plus + v * simd_width,
                                            plus_packed) -
                                side_values(ud + c * stride,
                                            minus + v * simd_width,
                                            minus_packed);

          PointKinematics point;
          point.k_t       = load(interfaces.stiffness(b, 0));
          point.k_s       = load(interfaces.stiffness(b, 1));
          point.k_penalty = load(interfaces.stiffness(b, 2));

          V weighted_traction[4][3];
          for (unsigned int q = 0; q < 4; ++q)
            {
              jump_at_point<nodal>(node_jump, q, point.jump);
              for (unsigned int c = 0; c < 3; ++c)
                point.normal[c] =
                  load(interfaces.normal(b, q) + c * simd_width);
              V traction[3];
              traction_at(b, q, point, traction);
              const V jxw = load(interfaces.jxw(b, q));
              for (unsigned int c = 0; c < 3; ++c)
                weighted_traction[q][c] = jxw * traction[c];
            }
          V node_force[4][3];
          nodal_forces<nodal>(weighted_traction, node_force);

          if (force != nullptr)
            {
              // One side of a face whose cells see it in different reference
              // directions waits in the stash for its pass (InterfaceSet).
              double *const fd       = force->data();
              const auto    deferred = interfaces.deferred_side(b);
              double *const stash    = interfaces.deferred_forces(b);
              for (unsigned int v = 0; v < 4; ++v)
                for (unsigned int c = 0; c < 3; ++c)
                  {
                    if (deferred == InterfaceSet::DeferredSide::minus)
                      store(stash + (v * 3 + c) * simd_width, node_force[v][c]);
                    else
                      add_to_side(fd + c * stride,
                                  minus + v * simd_width,
                                  minus_packed,
                                  node_force[v][c]);
                    if (deferred == InterfaceSet::DeferredSide::plus)
                      store(stash + (v * 3 + c) * simd_width,
                            -node_force[v][c]);
                    else
                      subtract_from_side(fd + c * stride,
                                         plus + v * simd_width,
                                         plus_packed,
                                         node_force[v][c]);
                  }
            }
        }
    }

    /**
     * Calls @p visitor(batch, q, kinematics) at every integration point of
     * every batch, without forces: for energies and output, which read the
     * laws' state but must not advance it.
     */
    template <typename Visitor>
    inline void
    visit_points(const InterfaceSet   &interfaces,
                 const AlignedDoubles &u,
                 Visitor             &&visitor);

    /**
     * visit_points() on the batches b with @p selected[b] only (all of them
     * if @p selected is empty), run by run of consecutive batches: a
     * postprocessor that measures a few planes of faces pays for those.
     */
    template <typename Visitor>
    inline void
    visit_selected_points(const InterfaceSet      &interfaces,
                          const AlignedDoubles    &u,
                          const std::vector<bool> &selected,
                          Visitor                &&visitor);

    /**
     * Integrals over the faces this rank counts: @p term(batch, q,
     * kinematics, values) gives @p n_values densities per area at every
     * integration point, which are weighted, summed over the four points of
     * each face in order, and then summed exactly over the faces (ExactSum),
     * so that with sum_over_ranks() the totals do not depend on the
     * partition. Reads the laws' state without advancing it.
     */
    template <unsigned int n_values, typename Term>
    inline std::array<ExactSum, n_values>
    integrate_over_faces(const InterfaceSet   &interfaces,
                         const AlignedDoubles &u,
                         Term                &&term);

    /** loop() with the integration rule chosen at run time. */
    template <typename TractionFunction>
    inline void
    dispatch(const InterfaceSet   &interfaces,
             const AlignedDoubles &u,
             AlignedDoubles       *force,
             const unsigned int    begin,
             const unsigned int    end,
             TractionFunction    &&traction_at)
    {
      if (interfaces.nodal_integration())
        loop<true>(interfaces, u, force, begin, end, traction_at);
      else
        loop<false>(interfaces, u, force, begin, end, traction_at);
    }

    /** visit_points() on the batches [begin, end). */
    template <typename Visitor>
    inline void
    visit_points_of_batches(const InterfaceSet   &interfaces,
                            const AlignedDoubles &u,
                            const unsigned int    begin,
                            const unsigned int    end,
                            Visitor             &&visitor)
    {
      dispatch(interfaces,
               u,
               nullptr,
               begin,
               end,
               [&](const unsigned int     batch,
                   const unsigned int     q,
                   const PointKinematics &point,
                   V                      traction[3]) {
                 visitor(batch, q, point);
                 for (unsigned int c = 0; c < 3; ++c)
                   traction[c] = V{};
               });
    }

    template <typename Visitor>
    inline void
    visit_points(const InterfaceSet   &interfaces,
                 const AlignedDoubles &u,
                 Visitor             &&visitor)
    {
      visit_points_of_batches(
        interfaces, u, 0, interfaces.n_batches(), visitor);
    }

    template <typename Visitor>
    inline void
    visit_selected_points(const InterfaceSet      &interfaces,
                          const AlignedDoubles    &u,
                          const std::vector<bool> &selected,
                          Visitor                &&visitor)
    {
      if (selected.empty())
        {
          visit_points(interfaces, u, visitor);
          return;
        }
      const unsigned int n = interfaces.n_batches();
      for (unsigned int begin = 0; begin < n;)
        {
          if (!selected[begin])
            {
              ++begin;
              continue;
            }
          unsigned int end = begin + 1;
          while (end < n && selected[end])
            ++end;
          visit_points_of_batches(interfaces, u, begin, end, visitor);
          begin = end;
        }
    }

    /**
     * The sum behind integrate_over_faces(): densities per area arrive
     * point by point, q = 0 .. 3 of a batch in order; each face's four are
     * weighted and summed in that order, and the face sums are added
     * exactly to @p totals. The step's face pass uses it too when it
     * records the law's energies, so that both give the same bits, and the
     * cohesive law for its dissipation. A point that adds zeros adds
     * nothing to the face sum (x + 0 = x), so skipping it gives the same
     * totals.
     */
    template <unsigned int n_values>
    struct FaceIntegral
    {
      V    face_sums[n_values];
      bool face_has_terms = false;

      /** Densities per area at point @p q, weighted here by its area. */
      void
      add(const InterfaceSet &interfaces,
          const unsigned int  batch,
          const unsigned int  q,
          const V             values[n_values],
          ExactSum           *totals)
      {
        const V weight =
          load(interfaces.jxw(batch, q)) * load(interfaces.count_weight(batch));
        if (q == 0)
          face_has_terms = false;
        // One expression, as the sum was first written: GCC fuses it into
        // a multiply-add, and a run's energies keep their bits.
        for (unsigned int k = 0; k < n_values; ++k)
          face_sums[k] =
            (face_has_terms ? face_sums[k] : V{}) + values[k] * weight;
        face_has_terms = true;
        close_face(q, totals);
      }

      /** Values at point @p q that are already weighted (J). */
      void
      add_weighted(const unsigned int q,
                   const V            weighted[n_values],
                   ExactSum          *totals)
      {
        if (q == 0)
          face_has_terms = false;
        for (unsigned int k = 0; k < n_values; ++k)
          face_sums[k] = (face_has_terms ? face_sums[k] : V{}) + weighted[k];
        face_has_terms = true;
        close_face(q, totals);
      }

      /**
       * Point @p q adds exact zeros: a law that integrates only where
       * something happens (dissipation) says so, and a face where nothing
       * did touches no total.
       */
      void
      add_nothing(const unsigned int q, ExactSum *totals)
      {
        if (q == 0)
          face_has_terms = false;
        close_face(q, totals);
      }

    private:
      void
      close_face(const unsigned int q, ExactSum *totals)
      {
        if (q + 1 == InterfaceSet::points_per_face && face_has_terms)
          for (unsigned int k = 0; k < n_values; ++k)
            totals[k].add_lanes(face_sums[k]);
      }
    };

    template <unsigned int n_values, typename Term>
    inline std::array<ExactSum, n_values>
    integrate_over_faces(const InterfaceSet   &interfaces,
                         const AlignedDoubles &u,
                         Term                &&term)
    {
      std::array<ExactSum, n_values> totals;
      FaceIntegral<n_values>         integral;
      visit_points(interfaces,
                   u,
                   [&](const unsigned int     batch,
                       const unsigned int     q,
                       const PointKinematics &point) {
                     V values[n_values];
                     term(batch, q, point, values);
                     integral.add(interfaces, batch, q, values, totals.data());
                   });
      return totals;
    }
  } // namespace InterfaceKernel
} // namespace GrainFrac

#endif
