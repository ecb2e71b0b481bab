#include <deal.II/base/mpi.h>

#include <grainfrac/core/key_hash.h>
#include <grainfrac/time_integration/stable_time_step.h>

#include <cmath>
#include <cstdint>

namespace GrainFrac
{
  namespace
  {
    /** A reproducible number in [-1, 1) from a key (splitmix64). */
    double
    hashed_unit_value(const std::uint64_t key)
    {
      return 2. * unit_interval(mix_bits(key + golden_gamma)) - 1.;
    }
  } // namespace

  const double eigenvalue_margin = 0.05;

  TimeStepLimits
  estimate_stable_time_step(const DofLayout            &layout,
                            const ElasticGrainOperator &grains,
                            const InterfaceSet         &interfaces,
                            const GrainNodeTies        &ties,
                            const BlendedMass          &blended_mass,
                            MPI_Comm                    communicator,
                            const unsigned int          iterations)
  {
    TimeStepLimits limits;
    limits.bulk =
      dealii::Utilities::MPI::min(grains.local_bulk_time_step_limit(),
                                  communicator);
    limits.interface =
      dealii::Utilities::MPI::min(interfaces.local_time_step_limit(),
                                  communicator);

    const AlignedDoubles &mass = grains.lumped_mass();
    AlignedDoubles        x    = layout.make_vector();
    AlignedDoubles        kx   = layout.make_vector();
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int n = 0; n < 8; ++n)
            x[layout.offset(s, c, n)] =
              hashed_unit_value(24 * layout.cell_key(s) + 8 * c + n);

    const std::size_t n_owned =
      std::size_t(layout.n_owned_batches()) * DofLayout::dofs_per_batch;
    // A tied node's copies share one value and the mass of the node, the
    // sum of theirs: start from the mass-weighted mean of the copies, and
    // divide by the node's mass after each product.
    AlignedDoubles node_mass = mass;
    if (ties.active())
      {
        ties.sum_over_groups(node_mass);
        for (std::size_t i = 0; i < n_owned; ++i)
          x[i] *= mass[i];
        ties.sum_over_groups(x);
        for (std::size_t i = 0; i < n_owned; ++i)
          x[i] = node_mass[i] > 0 ? x[i] / node_mass[i] : 0.;
      }
    // M x, for the mass norm.
    AlignedDoubles mx;
    if (blended_mass.active())
      mx = layout.make_vector();
    double lambda = 0;
    for (unsigned int iteration = 0; iteration < iterations; ++iteration)
      {
        // Normalise in the mass norm: x^T M x = 1. The sums are exact over
        // the cells, so that the step does not depend on the partition.
        if (blended_mass.active())
          blended_mass.apply(x, mx);
        const double norm = std::sqrt(
          sum_over_ranks(layout.sum_over_owned_cells([&](const std::size_t i) {
            const auto xi = load(x.data() + i);
            return blended_mass.active() ? load(mx.data() + i) * xi
                                         : load(mass.data() + i) * xi * xi;
          }),
                         communicator));
        for (std::size_t i = 0; i < n_owned; ++i)
          x[i] /= norm;

        layout.exchange_ghosts_start(x);
        layout.exchange_ghosts_finish(x);
        grains.apply(x, kx);
        interfaces.add_initial_stiffness_forces(x, kx);

        // kx holds -K x; the Rayleigh quotient is x^T K x / x^T M x.
        const double new_lambda =
          -sum_over_ranks(layout.sum_over_owned_cells([&](const std::size_t i) {
            return load(x.data() + i) * load(kx.data() + i);
          }),
                          communicator);
        limits.iterations  = iteration + 1;
        limits.last_change = std::abs(new_lambda - lambda) / new_lambda;
        lambda             = new_lambda;

        if (ties.active())
          {
            for (std::size_t i = n_owned; i < kx.size(); ++i)
              kx[i] = 0.;
            ties.sum_over_groups(kx);
          }
        if (blended_mass.active())
          {
            blended_mass.apply_inverse(kx, x);
            for (std::size_t i = 0; i < n_owned; ++i)
              x[i] = -x[i];
          }
        else
          for (std::size_t i = 0; i < n_owned; ++i)
            x[i] = node_mass[i] > 0 ? -kx[i] / node_mass[i] : 0.;
        // Ghost and padding entries of kx collected forces of other cells;
        // clear them so that the next product starts clean.
        for (std::size_t i = n_owned; i < kx.size(); ++i)
          kx[i] = 0.;
      }
    // The Rayleigh quotient approaches lambda_max from below; raise it by a
    // margin so that the step it gives errs on the stable side.
    limits.max_eigenvalue  = lambda * (1 + eigenvalue_margin);
    limits.eigenvalue_step = 2. / std::sqrt(limits.max_eigenvalue);
    return limits;
  }
} // namespace GrainFrac
