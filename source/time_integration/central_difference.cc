#include <grainfrac/time_integration/central_difference.h>

#include <algorithm>

namespace GrainFrac
{
  CentralDifference::UpdateResult
  CentralDifference::update(const DofLayout      &layout,
                            const AlignedDoubles &force,
                            const AlignedDoubles &inverse_mass,
                            const AlignedDoubles &mass,
                            const double          velocity_step,
                            const double          displacement_step,
                            AlignedDoubles       &velocity,
                            AlignedDoubles       &displacement,
                            const unsigned int    first_batch,
                            const unsigned int    end_batch) const
  {
    using V = VectorizedDouble;
    // The range's entries, from the start of the range on.
    const std::size_t first =
      std::size_t(first_batch) * DofLayout::dofs_per_batch;
    const std::size_t n =
      std::size_t(std::min(end_batch, layout.n_owned_batches()) - first_batch) *
      DofLayout::dofs_per_batch;
    double *__restrict v          = velocity.data() + first;
    double *__restrict d          = displacement.data() + first;
    const double *__restrict f    = force.data() + first;
    const double *__restrict invm = inverse_mass.data() + first;
    UpdateResult result;

    if (alpha == 0)
      {
        const V dt_v = broadcast(velocity_step),
                dt_d = broadcast(displacement_step);
        for (std::size_t i = 0; i < n; i += simd_width)
          {
            const V v_new = load(v + i) + dt_v * load(invm + i) * load(f + i);
            store(v + i, v_new);
            store(d + i, load(d + i) + dt_d * v_new);
          }
        return result;
      }

    const auto factors = update_factors(velocity_step);
    const V    keep = broadcast(factors.keep), kick = broadcast(factors.kick);
    const V    dt_d            = broadcast(displacement_step);
    const double *__restrict m = mass.data() + first;
    const V work_factor        = broadcast(alpha * velocity_step);
    // One subtotal per cell (lane), summed over its degrees of freedom in a
    // fixed order and then exactly over the cells.
    for (std::size_t batch = 0; batch < n; batch += DofLayout::dofs_per_batch)
      {
        V dissipated = {};
        for (std::size_t i = batch; i < batch + DofLayout::dofs_per_batch;
             i += simd_width)
          {
            const V v_old = load(v + i);
            const V v_new = keep * v_old + kick * load(invm + i) * load(f + i);
            const V v_mid = 0.5 * (v_old + v_new);
            // Power of the damping force alpha m v at the midpoint, on the
            // free components only: prescribed ones are restored after the
            // update.
            const V free_mass =
              load(invm + i) > 0. ? load(m + i) : broadcast(0.);
            dissipated += free_mass * v_mid * v_mid;
            store(v + i, v_new);
            store(d + i, load(d + i) + dt_d * v_new);
          }
        result.damping_dissipation.add_lanes(work_factor * dissipated);
      }
    return result;
  }

  CentralDifference::UpdateResult
  CentralDifference::update(const DofLayout      &layout,
                            const AlignedDoubles &force,
                            const BlendedMass    &mass,
                            const double          velocity_step,
                            const double          displacement_step,
                            AlignedDoubles       &velocity,
                            AlignedDoubles       &displacement,
                            const unsigned int    first_batch,
                            const unsigned int    end_batch) const
  {
    using V                        = VectorizedDouble;
    constexpr unsigned int W       = simd_width;
    constexpr std::size_t  stride  = DofLayout::component_stride;
    const auto             factors = update_factors(velocity_step);
    const V keep = broadcast(factors.keep), kick = broadcast(factors.kick),
            dt_d        = broadcast(displacement_step),
            work_factor = broadcast(alpha * velocity_step);
    UpdateResult result;
    for (unsigned int b = first_batch;
         b < std::min(end_batch, layout.n_owned_batches());
         ++b)
      {
        const std::size_t first    = std::size_t(b) * DofLayout::dofs_per_batch;
        double *__restrict v       = velocity.data() + first;
        double *__restrict d       = displacement.data() + first;
        const double *__restrict f = force.data() + first;
        // Components that share a block (all three, unless one has a
        // prescribed node in the batch) read it once: the blocks, not the
        // nodal fields, are most of the memory traffic.
        const bool shared =
          mass.inverse_block(b, 0) == mass.inverse_block(b, 1) &&
          mass.inverse_block(b, 0) == mass.inverse_block(b, 2);
        V acceleration[3][8] = {};
        for (unsigned int c = 0; c < 3; ++c)
          {
            if (shared && c > 0)
              break;
            const double *__restrict invm = mass.inverse_block(b, c);
            for (unsigned int i = 0; i < 8; ++i)
              for (unsigned int j = 0; j < 8; ++j)
                {
                  const V entry = load(invm + (8 * i + j) * W);
                  if (shared)
                    for (unsigned int k = 0; k < 3; ++k)
                      acceleration[k][i] +=
                        entry * load(f + k * stride + j * W);
                  else
                    acceleration[c][i] += entry * load(f + c * stride + j * W);
                }
          }
        V v_mid[3][8];
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int i = 0; i < 8; ++i)
            {
              const std::size_t k     = c * stride + i * W;
              const V           v_old = load(v + k);
              const V v_new = keep * v_old + kick * acceleration[c][i];
              v_mid[c][i]   = 0.5 * (v_old + v_new);
              store(v + k, v_new);
              store(d + k, load(d + k) + dt_d * v_new);
            }
        if (alpha == 0)
          continue;
        // The damping's power on the free components, v^T M v: their
        // blocks do not couple them to prescribed ones, whose inverse
        // diagonal is 0.
        V dissipated = {};
        for (unsigned int c = 0; c < 3; ++c)
          {
            const double *__restrict m    = mass.block(b, c);
            const double *__restrict invm = mass.inverse_block(b, c);
            for (unsigned int i = 0; i < 8; ++i)
              {
                V momentum = {};
                for (unsigned int j = 0; j < 8; ++j)
                  momentum += load(m + (8 * i + j) * W) * v_mid[c][j];
                const V free =
                  load(invm + 9 * i * W) > 0. ? broadcast(1.) : broadcast(0.);
                dissipated += free * v_mid[c][i] * momentum;
              }
          }
        result.damping_dissipation.add_lanes(work_factor * dissipated);
      }
    return result;
  }
} // namespace GrainFrac
