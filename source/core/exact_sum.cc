#include <grainfrac/core/error.h>
#include <grainfrac/core/exact_sum.h>

#include <cmath>

namespace GrainFrac
{
  void
  ExactSum::propagate_carries()
  {
    // An arithmetic shift is floor division by 2^32, so every bin below the
    // last ends in [0, 2^32) and the total is unchanged. The representation
    // is then unique for each value, which value() relies on.
    for (unsigned int i = 0; i + 1 < n_bins; ++i)
      {
        const std::int64_t carry = bins[i] >> 32;
        bins[i] &= digit_mask;
        bins[i + 1] += carry;
      }
    pending_terms = 0;
  }

  ExactSum &
  ExactSum::operator+=(const ExactSum &other)
  {
    // Two sums with carries propagated have bins below 2^33 in magnitude.
    propagate_carries();
    ExactSum addend = other;
    addend.propagate_carries();
    for (unsigned int i = 0; i < n_bins; ++i)
      bins[i] += addend.bins[i];
    non_finite += other.non_finite;
    pending_terms = 2;
    return *this;
  }

  double
  ExactSum::value() const
  {
    if (non_finite != 0 || std::isnan(non_finite))
      return non_finite;
    ExactSum magnitude = *this;
    magnitude.propagate_carries();
    const bool negative = magnitude.bins[n_bins - 1] < 0;
    if (negative)
      {
        for (auto &bin : magnitude.bins)
          bin = -bin;
        magnitude.propagate_carries();
      }
    int top = n_bins - 1;
    while (top >= 0 && magnitude.bins[top] == 0)
      --top;
    if (top < 0)
      return 0.;
    // The three leading digits hold at least 65 significant bits; a sticky
    // bit for anything below them makes the one conversion to double round
    // to nearest like the exact total would.
    const auto digit = [&](const int i) -> UnsignedInt128 {
      return i >= 0 ? static_cast<std::uint64_t>(magnitude.bins[i]) : 0;
    };
    UnsignedInt128 leading =
      (digit(top) << 64) | (digit(top - 1) << 32) | digit(top - 2);
    for (int i = top - 3; i >= 0; --i)
      if (magnitude.bins[i] != 0)
        {
          leading |= 1;
          break;
        }
    const double rounded =
      std::ldexp(static_cast<double>(leading), 32 * (top - 2) - 1074);
    return negative ? -rounded : rounded;
  }

  std::vector<double>
  ExactSum::state() const
  {
    ExactSum normalised = *this;
    normalised.propagate_carries();
    std::vector<double> digits(n_state_values);
    for (unsigned int i = 0; i < n_bins; ++i)
      digits[i] = double(normalised.bins[i]);
    digits[n_bins] = non_finite;
    return digits;
  }

  void
  ExactSum::set_state(const std::vector<double> &digits)
  {
    *this = ExactSum();
    if (digits.empty())
      return;
    require(digits.size() == n_state_values,
            "checkpoint: an exact sum has " + std::to_string(digits.size()) +
              " digits instead of " + std::to_string(n_state_values) + ".");
    for (unsigned int i = 0; i < n_bins; ++i)
      {
        // Each digit is an integer below 2^53 (a sum of digits below 2^32
        // over the writing ranks), so the conversion is exact.
        require(digits[i] == std::trunc(digits[i]) &&
                  std::abs(digits[i]) < 9007199254740992.,
                "checkpoint: an exact sum's digit is not an integer.");
        bins[i] = static_cast<std::int64_t>(digits[i]);
      }
    non_finite = digits[n_bins];
    propagate_carries();
  }

  void
  sum_over_ranks(std::vector<ExactSum> &sums, MPI_Comm communicator)
  {
    // On one rank the sums are their totals: a history row of a small run
    // reduces a few dozen sums, and the copies through the buffers were a
    // tenth of the row.
    int ranks = 1;
    MPI_Comm_size(communicator, &ranks);
    if (ranks == 1)
      {
        for (auto &sum : sums)
          sum.propagate_carries();
        return;
      }
    // Digits below 2^32 from each rank: their integer sum is exact for any
    // number of ranks below 2^31.
    std::vector<std::int64_t> digits;
    std::vector<double>       non_finite;
    digits.reserve(sums.size() * ExactSum::n_bins);
    for (auto &sum : sums)
      {
        sum.propagate_carries();
        digits.insert(digits.end(), sum.bins.begin(), sum.bins.end());
        non_finite.push_back(sum.non_finite);
      }
    MPI_Allreduce(MPI_IN_PLACE,
                  digits.data(),
                  digits.size(),
                  MPI_INT64_T,
                  MPI_SUM,
                  communicator);
    MPI_Allreduce(MPI_IN_PLACE,
                  non_finite.data(),
                  non_finite.size(),
                  MPI_DOUBLE,
                  MPI_SUM,
                  communicator);
    for (std::size_t s = 0; s < sums.size(); ++s)
      {
        std::copy(digits.begin() + s * ExactSum::n_bins,
                  digits.begin() + (s + 1) * ExactSum::n_bins,
                  sums[s].bins.begin());
        sums[s].non_finite = non_finite[s];
        sums[s].propagate_carries();
      }
  }

  double
  sum_over_ranks(const ExactSum &local, MPI_Comm communicator)
  {
    return sums_over_ranks({local}, communicator)[0];
  }

  std::vector<double>
  sums_over_ranks(std::vector<ExactSum> local, MPI_Comm communicator)
  {
    sum_over_ranks(local, communicator);
    std::vector<double> values;
    values.reserve(local.size());
    for (const auto &sum : local)
      values.push_back(sum.value());
    return values;
  }
} // namespace GrainFrac
