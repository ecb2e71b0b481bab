#ifndef grainfrac_interfaces_interface_properties_h
#define grainfrac_interfaces_interface_properties_h

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <grainfrac/core/simd.h>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace GrainFrac
{
  class InterfaceSet;

  /**
   * What an interface is, as opposed to how it behaves: the inputs every
   * interface law receives per face and per integration point, whatever law
   * the run uses.
   *
   * - the interface type of each face, chosen by the pair of grain
   *   materials it joins (`Interface types'); a law keeps one set of
   *   strengths per type;
   * - the Weibull strength factor eta / eta_0 of each integration point
   *   (METHOD 4), drawn from the seed and the face's partition-independent
   *   key, so that the field is the same on any number of ranks;
   * - whether the face starts as a crack (`Initial cracks').
   *
   * A second cohesive law reads these and re-implements none of them. The
   * entries are in subsection `Interfaces'.
   */
  class InterfaceProperties
  {
  public:
    struct Parameters
    {
      /** (smaller material id, larger material id) -> interface type. */
      std::map<std::pair<unsigned int, unsigned int>, unsigned int>
        type_of_material_pair;

      /** Material id -> type of the faces inside its grains. */
      std::map<unsigned int, unsigned int> type_inside_material;

      /** The interface type of a face, from its materials. */
      template <typename Face>
      unsigned int
      type_of(const Face &face) const
      {
        if (face.intragranular)
          {
            const auto inside = type_inside_material.find(face.minus_material);
            if (inside != type_inside_material.end())
              return inside->second;
          }
        const auto pair = type_of_material_pair.find(
          {std::min(face.minus_material, face.plus_material),
           std::max(face.minus_material, face.plus_material)});
        return pair == type_of_material_pair.end() ? 0 : pair->second;
      }

      /** Boxes (low and high corner, m) whose faces start broken. */
      std::vector<std::pair<dealii::Point<3>, dealii::Point<3>>>
        initial_crack_boxes;

      /** Whether @p point (a face centre) lies in an initial-crack box. */
      bool
      in_initial_crack(const dealii::Point<3> &point) const
      {
        for (const auto &[low, high] : initial_crack_boxes)
          {
            bool inside = true;
            for (unsigned int d = 0; d < 3; ++d)
              inside = inside && point[d] >= low[d] && point[d] <= high[d];
            if (inside)
              return true;
          }
        return false;
      }

      /** The fraction of grain boundaries that start as cracks. */
      double        initial_crack_fraction = 0;
      std::uint64_t initial_crack_seed     = 1;

      /** lambda of the Weibull law; 0: homogeneous (every factor 1). */
      double        homogeneity_index = 0;
      std::uint64_t seed              = 1;
      /** Factors normalised to mean 1 rather than eta_0 as the scale. */
      bool normalise_to_mean = false;
      /** One factor per integration point rather than one per face. */
      bool draw_per_point = false;

      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /** Reads the entries; the caller has entered `Interfaces'. */
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /** The number of types `Interface types' refers to (at least 1). */
      unsigned int
      n_types_named() const;
    };

    /** Assigns type, crack flag and strength factors to every face. */
    void
    reinit(const InterfaceSet &interfaces, const Parameters &parameters);

    const Parameters &
    parameters() const
    {
      return settings;
    }

    /** The interface type of a face (an index into a law's type lists). */
    unsigned int
    type(const unsigned int batch, const unsigned int lane) const
    {
      return face_types[std::size_t(batch) * simd_width + lane];
    }

    /** Whether a face lies in one of the `Initial cracks' boxes. */
    bool
    initially_cracked(const unsigned int batch, const unsigned int lane) const
    {
      return cracked_faces[std::size_t(batch) * simd_width + lane] != 0;
    }

    /**
     * The Weibull factors of point @p q of the faces of @p batch: simd_width
     * values, 1 where the material is homogeneous.
     */
    const double *
    strength_factors(const unsigned int batch, const unsigned int q) const
    {
      return factors.size() == simd_width
               ? factors.data()
               : factors.data() +
                   (std::size_t(batch) * points_per_face + q) * simd_width;
    }

    double
    strength_factor(const unsigned int batch,
                    const unsigned int q,
                    const unsigned int lane) const
    {
      return strength_factors(batch, q)[lane];
    }

    /**
     * interface_strengths.csv in @p directory: the counts of the realised
     * factors in bins of 0.05 beside the counts the Weibull law expects
     * (rank 0 writes; every rank calls it). Nothing for a homogeneous
     * material.
     */
    void
    write_strength_histogram(const InterfaceSet &interfaces,
                             const std::string  &directory,
                             MPI_Comm            communicator) const;

    /** InterfaceSet::points_per_face (interface_set.h includes this file). */
    static constexpr unsigned int points_per_face = 4;

  private:
    Parameters                settings;
    std::vector<std::uint8_t> face_types;    // [batch * W + lane]
    std::vector<std::uint8_t> cracked_faces; // [batch * W + lane]
    // [(batch * 4 + q) * W + lane], or one batch of ones if homogeneous.
    AlignedDoubles factors;
  };
} // namespace GrainFrac

#endif
