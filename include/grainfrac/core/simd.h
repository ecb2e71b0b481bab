#ifndef grainfrac_core_simd_h
#define grainfrac_core_simd_h

#if defined(__AVX2__) || defined(__AVX512F__)
#  include <immintrin.h>
#endif

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#ifndef GRAINFRAC_SIMD_WIDTH
#  define GRAINFRAC_SIMD_WIDTH 4
#endif

namespace GrainFrac
{
  /**
   * Number of cells (or faces) that the hot kernels process at once, one per
   * SIMD lane. Debian's deal.II is built without vectorisation, so the width
   * is ours: GCC/Clang vector types of this many doubles, which the compiler
   * maps onto AVX2 (4) or AVX-512 (8) registers, or splits on narrower
   * targets.
   */
  constexpr unsigned int simd_width = GRAINFRAC_SIMD_WIDTH;

  static_assert(simd_width == 1 || simd_width == 2 || simd_width == 4 ||
                  simd_width == 8,
                "GRAINFRAC_SIMD_WIDTH must be 1, 2, 4 or 8");

  /** A batch of doubles, one per lane, with element-wise arithmetic. */
  using VectorizedDouble =
    double __attribute__((vector_size(sizeof(double) * simd_width)));

  inline VectorizedDouble
  broadcast(const double value)
  {
    VectorizedDouble result;
    for (unsigned int l = 0; l < simd_width; ++l)
      result[l] = value;
    return result;
  }

  inline VectorizedDouble
  load(const double *aligned_pointer)
  {
    return *reinterpret_cast<const VectorizedDouble *>(aligned_pointer);
  }

  inline void
  store(double *aligned_pointer, const VectorizedDouble value)
  {
    *reinterpret_cast<VectorizedDouble *>(aligned_pointer) = value;
  }

  /**
   * The values base[index[l]] of the lanes. Filling a vector lane by lane
   * through memory stalls on store forwarding; this builds it in registers,
   * with the hardware gather where the target has one.
   */
  inline VectorizedDouble
  gather(const double *base, const std::uint32_t *index)
  {
#if defined(__AVX512F__) && GRAINFRAC_SIMD_WIDTH == 8
    // The masked form with a zero source: the plain intrinsic leaves its
    // source operand undefined, which GCC 12 warns about.
    return _mm512_mask_i32gather_pd(_mm512_setzero_pd(),
                                    0xFF,
                                    _mm256_loadu_si256(
                                      reinterpret_cast<const __m256i *>(index)),
                                    base,
                                    8);
#elif defined(__AVX2__) && GRAINFRAC_SIMD_WIDTH == 4
    return _mm256_mask_i32gather_pd(_mm256_setzero_pd(),
                                    base,
                                    _mm_loadu_si128(
                                      reinterpret_cast<const __m128i *>(index)),
                                    _mm256_castsi256_pd(_mm256_set1_epi64x(-1)),
                                    8);
#else
    VectorizedDouble result;
    for (unsigned int l = 0; l < simd_width; ++l)
      result[l] = base[index[l]];
    return result;
#endif
  }

  inline VectorizedDouble
  select_non_negative(const VectorizedDouble condition,
                      const VectorizedDouble if_true,
                      const VectorizedDouble if_false)
  {
    return condition >= 0. ? if_true : if_false;
  }

  inline VectorizedDouble
  max(const VectorizedDouble a, const VectorizedDouble b)
  {
    return a > b ? a : b;
  }

  inline VectorizedDouble
  min(const VectorizedDouble a, const VectorizedDouble b)
  {
    return a < b ? a : b;
  }

  /** The square root of each lane (the hardware instruction where known). */
  inline VectorizedDouble
  sqrt(const VectorizedDouble value)
  {
#if defined(__AVX512F__) && GRAINFRAC_SIMD_WIDTH == 8
    return _mm512_sqrt_pd(value);
#elif defined(__AVX__) && GRAINFRAC_SIMD_WIDTH == 4
    return _mm256_sqrt_pd(value);
#else
    VectorizedDouble result;
    for (unsigned int l = 0; l < simd_width; ++l)
      result[l] = __builtin_sqrt(value[l]);
    return result;
#endif
  }

  /**
   * Whether the lane-wise comparison @p mask (-1 where true, 0 where false,
   * as vector comparisons give) holds in every lane.
   */
  template <typename Mask>
  inline bool
  all_lanes(const Mask mask)
  {
    bool result = true;
    for (unsigned int l = 0; l < simd_width; ++l)
      result = result && mask[l] != 0;
    return result;
  }

  /**
   * Allocator that aligns to a cache line, so that every batch of
   * simd_width doubles in the state arrays can be loaded as one vector.
   */
  template <typename T>
  struct CacheLineAllocator
  {
    using value_type                       = T;
    static constexpr std::size_t alignment = 64;

    CacheLineAllocator() = default;
    template <typename U>
    CacheLineAllocator(const CacheLineAllocator<U> &)
    {
    }

    T *
    allocate(const std::size_t n)
    {
      const std::size_t bytes =
        ((n * sizeof(T) + alignment - 1) / alignment) * alignment;
      void *pointer =
        std::aligned_alloc(alignment, bytes == 0 ? alignment : bytes);
      if (pointer == nullptr)
        throw std::bad_alloc();
      return static_cast<T *>(pointer);
    }

    void
    deallocate(T *pointer, std::size_t)
    {
      std::free(pointer);
    }

    template <typename U>
    bool
    operator==(const CacheLineAllocator<U> &) const
    {
      return true;
    }
    template <typename U>
    bool
    operator!=(const CacheLineAllocator<U> &) const
    {
      return false;
    }
  };

  /** Contiguous, cache-line aligned storage of doubles. */
  using AlignedDoubles = std::vector<double, CacheLineAllocator<double>>;
} // namespace GrainFrac

#endif
