#ifndef grainfrac_grains_voronoi_seeds_h
#define grainfrac_grains_voronoi_seeds_h

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/point.h>

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace GrainFrac
{
  /**
   * The seeds of a Voronoi grain structure and the search for the seed
   * nearest to a point, which names the Voronoi region the point lies in.
   *
   * Seeds are drawn by random sequential addition: candidate k is a point
   * of the bounding box whose coordinates are uniform_from_key(seed, 3k + c),
   * kept if it lies inside the specimen and no nearer than the minimum
   * distance to a seed kept before it. The candidates and the order of the
   * decisions depend only on the seed, so the seeds are the same on every
   * rank and on any partition; only the test "inside the specimen" is
   * collective (each rank knows its own cells).
   */
  class VoronoiSeeds
  {
  public:
    /**
     * For a list of points (the same on every rank), whether each lies in
     * the specimen: the same answer on every rank. Collective.
     */
    using InsideTest =
      std::function<std::vector<char>(const std::vector<dealii::Point<3>> &)>;

    /**
     * Draws @p n_seeds seeds inside the specimen of volume
     * @p specimen_volume (m^3) within @p box, at least @p minimum_distance
     * (m) apart; stops with a message naming Grains/Regularity if that many
     * cannot be placed.
     */
    void
    generate(unsigned int                  n_seeds,
             const dealii::BoundingBox<3> &box,
             double                        specimen_volume,
             double                        minimum_distance,
             std::uint64_t                 seed,
             const InsideTest             &inside);

    /**
     * The index of the seed nearest to @p point; of two at the same
     * distance, the lower index.
     */
    unsigned int
    nearest(const dealii::Point<3> &point) const;

    const std::vector<dealii::Point<3>> &
    points() const
    {
      return seeds;
    }

  private:
    /**
     * Sorts the seeds into the buckets of the nearest-seed search, over
     * @p box, which holds them.
     */
    void
    build_buckets(const dealii::BoundingBox<3> &box);

    std::vector<dealii::Point<3>> seeds;
    dealii::Point<3>              origin;
    double                        bucket_size = 1;
    std::array<unsigned int, 3>   n_buckets   = {{1, 1, 1}};
    // Seeds of bucket b: bucket_seeds[bucket_start[b] .. bucket_start[b+1]).
    std::vector<unsigned int> bucket_start;
    std::vector<unsigned int> bucket_seeds;
  };
} // namespace GrainFrac

#endif
