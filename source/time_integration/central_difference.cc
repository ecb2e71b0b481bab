#include <grainfrac/time_integration/central_difference.h>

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
                            AlignedDoubles       &displacement) const
  {
    using V = VectorizedDouble;
    const std::size_t n =
      std::size_t(layout.n_owned_batches()) * DofLayout::dofs_per_batch;
    double *__restrict v          = velocity.data();
    double *__restrict d          = displacement.data();
    const double *__restrict f    = force.data();
    const double *__restrict invm = inverse_mass.data();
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

    const double c_old         = 1 - 0.5 * alpha * velocity_step;
    const double c_new         = 1. / (1 + 0.5 * alpha * velocity_step);
    const V      keep          = broadcast(c_old * c_new),
            kick               = broadcast(velocity_step * c_new);
    const V dt_d               = broadcast(displacement_step);
    const double *__restrict m = mass.data();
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
} // namespace GrainFrac
