#ifndef grainfrac_core_key_hash_h
#define grainfrac_core_key_hash_h

#include <cstdint>

namespace GrainFrac
{
  /**
   * The finaliser of splitmix64: 64 well-mixed bits from @p x. Random
   * numbers in GrainFrac are this function of a partition-independent key
   * (cell_key.h), never draws from a stream consumed in loop order, so that
   * they do not depend on the partition.
   */
  constexpr std::uint64_t
  mix_bits(std::uint64_t x)
  {
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }

  /** splitmix64's increment, the odd number nearest 2^64 / golden ratio. */
  constexpr std::uint64_t golden_gamma = 0x9e3779b97f4a7c15ULL;

  /** The top 53 bits of @p bits as a double in [0, 1). */
  constexpr double
  unit_interval(const std::uint64_t bits)
  {
    return double(bits >> 11) / double(1ULL << 53);
  }

  /** A number in (0, 1) from a seed and a key: stream @p seed of splitmix64. */
  constexpr double
  uniform_from_key(const std::uint64_t seed, const std::uint64_t key)
  {
    return (double(mix_bits(key + golden_gamma * (seed + 1)) >> 11) + 0.5) /
           double(1ULL << 53);
  }
} // namespace GrainFrac

#endif
