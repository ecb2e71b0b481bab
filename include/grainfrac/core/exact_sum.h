#ifndef grainfrac_core_exact_sum_h
#define grainfrac_core_exact_sum_h

#include <grainfrac/core/simd.h>

#include <mpi.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

namespace GrainFrac
{
  /** GCC's 128-bit integer (an extension: -Wpedantic would warn). */
  __extension__ using UnsignedInt128 = unsigned __int128;

  /**
   * A sum of doubles kept exactly, so that its value does not depend on the
   * order in which the terms arrive: not on how the cells are split over the
   * ranks, nor on the order of a rank's loop, nor on a restart.
   *
   * Every finite double is m 2^(p - 1074) with an integer m < 2^53 and
   * 0 <= p < 2046. The sum holds the integer total in 32-bit digits, each in
   * a signed 64-bit bin (a "superaccumulator"): adding a term adds its three
   * 32-bit pieces to three bins, exactly, and the bins have room for 2^30
   * terms before their carries must be propagated. Sums over the ranks add
   * the bins as integers (MPI_SUM is exact on them), and value() rounds the
   * exact total to the nearest double once. A term costs a few integer
   * instructions; GrainFrac adds per-cell or per-face subtotals, formed in a
   * fixed order inside the cell or face, rather than every degree of freedom.
   *
   * Infinite and NaN terms are kept apart and make value() infinite or NaN,
   * as an ordinary sum would, so that the stability checks still see them.
   */
  class ExactSum
  {
  public:
    /** 32-bit digits: 66 cover every finite double, one more the carries. */
    static constexpr unsigned int n_bins = 67;

    void
    add(const double term)
    {
      std::uint64_t bits;
      std::memcpy(&bits, &term, sizeof(bits));
      const unsigned int exponent = (bits >> 52) & 0x7ff;
      if (exponent == 0x7ff)
        {
          non_finite += term;
          return;
        }
      std::uint64_t mantissa = bits & ((std::uint64_t(1) << 52) - 1);
      if (mantissa == 0 && exponent == 0)
        return;
      unsigned int position = 0;
      if (exponent != 0)
        {
          mantissa |= std::uint64_t(1) << 52;
          position = exponent - 1;
        }
      const unsigned int   bin     = position / 32;
      const UnsignedInt128 shifted = static_cast<UnsignedInt128>(mantissa)
                                     << (position % 32);
      // The sign without a branch: dissipation and work terms change sign
      // at random, and a mispredicted branch costs more than the adds.
      // (x ^ s) - s is x for s = 0 and -x for s = -1.
      const std::int64_t sign   = -std::int64_t(bits >> 63);
      const std::int64_t low    = std::uint64_t(shifted) & digit_mask;
      const std::int64_t middle = std::uint64_t(shifted >> 32) & digit_mask;
      const std::int64_t high   = std::uint64_t(shifted >> 64);
      bins[bin] += (low ^ sign) - sign;
      bins[bin + 1] += (middle ^ sign) - sign;
      bins[bin + 2] += (high ^ sign) - sign;
      if (++pending_terms == max_pending_terms)
        propagate_carries();
    }

    ExactSum &
    operator+=(const double term)
    {
      add(term);
      return *this;
    }

    /** Adds every lane of @p terms (one subtotal per cell or face). */
    void
    add_lanes(const VectorizedDouble terms)
    {
      for (unsigned int l = 0; l < simd_width; ++l)
        add(terms[l]);
    }

    ExactSum &
    operator+=(const ExactSum &other);

    /** The exact sum rounded to the nearest double. */
    double
    value() const;

    /**
     * The sum as doubles that hold it exactly (its digits), for a
     * checkpoint; adding the states of several sums entry by entry, in any
     * order, gives the state of their total.
     */
    std::vector<double>
    state() const;

    /** The inverse of state(); an empty vector gives zero. */
    void
    set_state(const std::vector<double> &digits);

    /** Digits per state(). */
    static constexpr unsigned int n_state_values = n_bins + 1;

  private:
    static constexpr std::int64_t  digit_mask        = 0xffffffff;
    static constexpr std::uint32_t max_pending_terms = 1u << 30;

    /** Brings every bin but the last into [0, 2^32); the value is kept. */
    void
    propagate_carries();

    std::array<std::int64_t, n_bins> bins          = {};
    std::uint32_t                    pending_terms = 0;
    double                           non_finite    = 0;

    friend void
    sum_over_ranks(std::vector<ExactSum> &sums, MPI_Comm communicator);
  };

  /** Replaces every sum by its total over the ranks of @p communicator. */
  void
  sum_over_ranks(std::vector<ExactSum> &sums, MPI_Comm communicator);

  /** The total of @p local over the ranks, the same on every rank count. */
  double
  sum_over_ranks(const ExactSum &local, MPI_Comm communicator);

  /** The totals of @p local over the ranks, rounded to doubles. */
  std::vector<double>
  sums_over_ranks(std::vector<ExactSum> local, MPI_Comm communicator);
} // namespace GrainFrac

#endif
