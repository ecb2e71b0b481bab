#include <grainfrac/core/error.h>
#include <grainfrac/core/key_hash.h>
#include <grainfrac/grains/voronoi_seeds.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace GrainFrac
{
  namespace
  {
    /** Bucket coordinates of @p p in a grid of spacing @p h from @p origin. */
    std::array<long, 3>
    bucket_of(const dealii::Point<3> &p,
              const dealii::Point<3> &origin,
              const double            h)
    {
      // Clamped as doubles first: a point far outside must not overflow.
      const auto coordinate = [&](const unsigned int c) {
        return long(std::clamp(std::floor((p[c] - origin[c]) / h), -1e9, 1e9));
      };
      return {{coordinate(0), coordinate(1), coordinate(2)}};
    }

    std::uint64_t
    packed(const std::array<long, 3> &b)
    {
      // 21 bits a coordinate: enough for 2 million buckets along an edge.
      constexpr std::uint64_t mask = (1u << 21) - 1;
      return (std::uint64_t(b[0]) & mask) | (std::uint64_t(b[1]) & mask) << 21 |
             (std::uint64_t(b[2]) & mask) << 42;
    }
  } // namespace

  void
  VoronoiSeeds::generate(const unsigned int            n_seeds,
                         const dealii::BoundingBox<3> &box,
                         const double                  specimen_volume,
                         const double                  minimum_distance,
                         const std::uint64_t           seed,
                         const InsideTest             &inside)
  {
    seeds.clear();
    const dealii::Point<3> low         = box.get_boundary_points().first;
    const dealii::Point<3> high        = box.get_boundary_points().second;
    const double           box_volume  = box.volume();
    const double           min_squared = minimum_distance * minimum_distance;

    // The seeds kept so far, by bucket of the minimum distance, for the
    // distance test of random sequential addition.
    std::unordered_map<std::uint64_t, std::vector<unsigned int>> near;
    const auto far_enough = [&](const dealii::Point<3> &p) {
      if (minimum_distance <= 0)
        return true;
      const auto b = bucket_of(p, low, minimum_distance);
      for (long i = -1; i <= 1; ++i)
        for (long j = -1; j <= 1; ++j)
          for (long k = -1; k <= 1; ++k)
            {
              const auto found =
                near.find(packed({{b[0] + i, b[1] + j, b[2] + k}}));
              if (found != near.end())
                for (const unsigned int s : found->second)
                  if (seeds[s].distance_square(p) < min_squared)
                    return false;
            }
      return true;
    };

    // Candidates in rounds, each tested collectively for being inside; the
    // decisions follow the candidates' order, so the rounds' sizes do not
    // change the result. With the minimum distance, candidates are refused
    // ever more often as the specimen fills: give up after many.
    const double inside_share = std::min(1., specimen_volume / box_volume);
    const std::uint64_t candidate_limit =
      std::uint64_t(200. * n_seeds / inside_share) + 100000;
    std::uint64_t next = 0;
    while (seeds.size() < n_seeds && next < candidate_limit)
      {
        const std::uint64_t wanted = n_seeds - seeds.size();
        const std::uint64_t round  = std::min<std::uint64_t>(
          candidate_limit - next,
          std::max<std::uint64_t>(1024, 1.2 * wanted / inside_share));
        std::vector<dealii::Point<3>> candidates(round);
        for (std::uint64_t r = 0; r < round; ++r)
          for (unsigned int c = 0; c < 3; ++c)
            candidates[r][c] =
              low[c] +
              (high[c] - low[c]) * uniform_from_key(seed, 3 * (next + r) + c);
        const std::vector<char> is_inside = inside(candidates);
        for (std::uint64_t r = 0; r < round && seeds.size() < n_seeds; ++r)
          if (is_inside[r] && far_enough(candidates[r]))
            {
              if (minimum_distance > 0)
                near[packed(bucket_of(candidates[r], low, minimum_distance))]
                  .push_back(seeds.size());
              seeds.push_back(candidates[r]);
            }
        next += round;
      }
    require(seeds.size() == n_seeds,
            "Grains: only " + std::to_string(seeds.size()) + " of " +
              std::to_string(n_seeds) +
              " Voronoi seeds fit into the specimen "
              "at the minimum distance " +
              to_text(minimum_distance) + " m after " + std::to_string(next) +
              " candidates; lower Grains/Regularity (random sequential "
              "addition jams near 0.7).");
    build_buckets(box);
  }

  void
  VoronoiSeeds::build_buckets(const dealii::BoundingBox<3> &box)
  {
    // About one seed a bucket over the box the seeds were drawn in.
    const dealii::Point<3> low  = box.get_boundary_points().first;
    const dealii::Point<3> high = box.get_boundary_points().second;
    const double           extent =
      std::max({high[0] - low[0], high[1] - low[1], high[2] - low[2]});
    require(extent > 0 && std::isfinite(extent),
            "Grains: the specimen has no extent to place Voronoi seeds in.");
    bucket_size =
      std::max(std::cbrt(box.volume() / seeds.size()), 1e-3 * extent);
    origin            = low;
    std::size_t total = 1;
    for (unsigned int c = 0; c < 3; ++c)
      {
        n_buckets[c] =
          unsigned(std::floor((high[c] - low[c]) / bucket_size)) + 1;
        total *= n_buckets[c];
      }
    require(total < (std::size_t(1) << 32),
            "Grains: the Voronoi seeds span too many search buckets.");
    const auto index_of = [&](const dealii::Point<3> &p) {
      const auto  b     = bucket_of(p, origin, bucket_size);
      std::size_t index = 0;
      for (int c = 2; c >= 0; --c)
        index = index * n_buckets[c] +
                std::clamp<long>(b[c], 0, long(n_buckets[c]) - 1);
      return index;
    };
    bucket_start.assign(total + 1, 0);
    for (const auto &p : seeds)
      ++bucket_start[index_of(p) + 1];
    for (std::size_t b = 0; b < total; ++b)
      bucket_start[b + 1] += bucket_start[b];
    bucket_seeds.resize(seeds.size());
    std::vector<unsigned int> fill(bucket_start.begin(),
                                   bucket_start.end() - 1);
    for (unsigned int s = 0; s < seeds.size(); ++s)
      bucket_seeds[fill[index_of(seeds[s])]++] = s;
  }

  unsigned int
  VoronoiSeeds::nearest(const dealii::Point<3> &point) const
  {
    // Search shells of buckets around the bucket of the point's projection
    // q onto the grid (clamped coordinates). Every seed lies in the grid,
    // where |point - s| >= |q - s|; a seed beyond shell r is at least r
    // bucket widths from q. So once the best distance is below r widths, no
    // unsearched seed can be nearer or as near.
    std::array<long, 3> centre = bucket_of(point, origin, bucket_size);
    for (unsigned int c = 0; c < 3; ++c)
      centre[c] = std::clamp<long>(centre[c], 0, long(n_buckets[c]) - 1);

    unsigned int best      = 0;
    double       best_dist = std::numeric_limits<double>::infinity();
    const long   max_shell =
      long(std::max({n_buckets[0], n_buckets[1], n_buckets[2]}));
    for (long r = 0; r <= max_shell; ++r)
      {
        for (long i = centre[0] - r; i <= centre[0] + r; ++i)
          for (long j = centre[1] - r; j <= centre[1] + r; ++j)
            for (long k = centre[2] - r; k <= centre[2] + r; ++k)
              {
                // Only the shell's surface: the inside was searched before.
                if (std::max({std::abs(i - centre[0]),
                              std::abs(j - centre[1]),
                              std::abs(k - centre[2])}) != r)
                  continue;
                if (i < 0 || j < 0 || k < 0 || i >= long(n_buckets[0]) ||
                    j >= long(n_buckets[1]) || k >= long(n_buckets[2]))
                  continue;
                const std::size_t b =
                  (std::size_t(k) * n_buckets[1] + j) * n_buckets[0] + i;
                for (unsigned int n = bucket_start[b]; n < bucket_start[b + 1];
                     ++n)
                  {
                    const unsigned int s = bucket_seeds[n];
                    const double       d = seeds[s].distance_square(point);
                    if (d < best_dist || (d == best_dist && s < best))
                      {
                        best_dist = d;
                        best      = s;
                      }
                  }
              }
        if (std::sqrt(best_dist) < r * bucket_size)
          break;
      }
    return best;
  }
} // namespace GrainFrac
