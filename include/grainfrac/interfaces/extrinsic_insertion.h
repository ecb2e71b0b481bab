#ifndef grainfrac_interfaces_extrinsic_insertion_h
#define grainfrac_interfaces_extrinsic_insertion_h

#include <grainfrac/grains/grain_assembly.h>
#include <grainfrac/interfaces/interface_law.h>
#include <grainfrac/interfaces/interface_set.h>

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace GrainFrac
{
  /**
   * Where a continuous specimen breaks (Interfaces/Insertion = extrinsic):
   * the faces that start tied (the candidates: the faces intrinsic
   * insertion would make interfaces), and which of them the stress has
   * reached the law's onset at.
   *
   * The traction on a candidate face is sigma n, sigma the mean of its two
   * cells' volume-averaged stresses (the face-centre stress to second order
   * in the cell size), n its normal from minus to plus. A face is inserted
   * when the law's onset measure (InterfaceLaw::insertion_measure()) at that
   * traction reaches 1 at one of its points, each with its own Weibull
   * factor. Each face is decided by the rank that owns its minus cell, from
   * the two cells' stresses (the ghost's comes with the ghost exchange), and
   * the decisions are gathered on every rank: the same faces, at the same
   * step, on every partition.
   */
  class ExtrinsicInsertion
  {
  public:
    /** A face just inserted. */
    struct InsertedFace
    {
      std::uint64_t key;         // InterfaceSet::FaceInfo::key
      double        traction[3]; // the traction it carried (Pa)
      double        time;        // the time of the step it was found at (s)
    };

    /** Finds the candidate faces of @p assembly. Collective. */
    void
    reinit(const GrainAssembly                     &assembly,
           const InterfaceSet::StiffnessParameters &stiffness,
           const InterfaceProperties::Parameters   &properties);

    /** The faces that start tied, with their geometry and properties. */
    const InterfaceSet &
    candidates() const
    {
      return candidate_set;
    }

    /**
     * The candidate faces not inserted yet whose traction at @p d meets
     * the onset of @p law, found at time @p time; the same list, sorted by
     * key, on every rank. Collective.
     */
    std::vector<InsertedFace>
    find_new_faces(const AlignedDoubles              &d,
                   double                             time,
                   const InterfaceLaws::InterfaceLaw &law) const;

    /** Records @p faces (from find_new_faces()) as inserted. */
    void
    insert(const std::vector<InsertedFace> &faces);

    /** Keys of all faces inserted so far, sorted; the same on every rank. */
    const std::vector<std::uint64_t> &
    inserted_keys() const
    {
      return keys;
    }

    bool
    is_inserted(const std::uint64_t key) const
    {
      return std::binary_search(keys.begin(), keys.end(), key);
    }

    /** What face @p key was inserted with; it must be inserted. */
    const InsertedFace &
    insertion_of(const std::uint64_t key) const
    {
      return inserted.at(key);
    }

  private:
    /**
     * A candidate face this rank decides (its minus cell is owned), with
     * what the criterion reads, gathered once: the set's face normals are
     * computed from the cells on demand, far too slowly for every step.
     */
    struct Decided
    {
      std::uint64_t key;
      unsigned int  minus_slot, plus_slot, type;
      double        normal[3];
      // The smallest Weibull factor of the face's points: the traction is
      // one for the face, so the weakest point reaches the onset first.
      double weakest_factor;
      bool   inserted;
    };

    std::vector<Decided> decided;
    // The cells' mean stresses, carried to the ghosts (a scratch).
    mutable AlignedDoubles                          carried_stresses;
    const GrainAssembly                            *assembly = nullptr;
    InterfaceSet                                    candidate_set;
    std::vector<std::uint64_t>                      keys;
    std::unordered_map<std::uint64_t, InsertedFace> inserted;
  };
} // namespace GrainFrac

#endif
