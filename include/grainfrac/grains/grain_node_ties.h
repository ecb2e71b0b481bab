#ifndef grainfrac_grains_grain_node_ties_h
#define grainfrac_grains_grain_node_ties_h

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/core/simd.h>
#include <grainfrac/grains/grain_map.h>

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace GrainFrac
{
  /**
   * Continuity inside a grain of many cells: the coincident nodes of the
   * grain's cells are one node.
   *
   * The DG layout keeps a copy of the node in each cell (DofLayout). Tying
   * makes the copies move as one: every copy gets the group's force, the sum
   * of the copies' forces, and the group's inverse mass, one over the sum of
   * their masses, so that the central difference update gives every copy
   * the same acceleration, bit for bit, and the copies never part. That is
   * the assembly of a conforming Q1 mesh of the grain, done on the force
   * vector instead of in the numbering: the kernels stay those of the
   * one-cell grains, with one pass over the tied nodes added.
   *
   * A group lists its members in the order of their cell keys and node
   * numbers, and is summed in that order, so that its sum is the same on
   * every rank that holds a member and on any partition. Members in ghost
   * cells need the owner's force, which the layout's ghost exchange brings
   * (needs_exchange()).
   */
  class GrainNodeTies
  {
  public:
    /** Which coincident copies are one node. */
    enum class Scope
    {
      /** Those of the cells of one grain of many cells. */
      grains,
      /**
       * All of them: the specimen is one continuous body, as extrinsic
       * insertion starts it (split() then parts the copies where a face
       * has been inserted).
       */
      specimen
    };

    /**
     * Finds the groups among the owned and ghost cells of @p layout, which
     * must hold every ghost cell that shares a node with an owned cell of
     * its grain, or of the specimen with Scope::specimen (DofLayout::reinit
     * with the matching shares_nodes). Collective.
     */
    void
    reinit(const DofLayout &layout,
           const GrainMap  &grains,
           Scope            scope = Scope::grains);

    /**
     * Parts the copies of every group that @p inserted_faces separate: the
     * copies of a vertex stay one node where their cells are joined,
     * directly or through other cells around the vertex, by faces that
     * contain the vertex and are not inserted. @p inserted_faces holds the
     * keys (InterfaceSet::FaceInfo::key) of all faces inserted so far, on
     * every rank, sorted. Each part keeps its members' order, so that its
     * sum is the same on every rank that holds a member. A copy left alone
     * leaves the ties. Returns the number of groups that were parted on this
     * rank. Not collective; mark_prescribed() and tie_inverse_mass() must
     * follow (their results depend on the groups).
     */
    unsigned int
    split(const std::vector<std::uint64_t> &inserted_faces);

    /** Whether any rank has nodes to tie. */
    bool
    active() const
    {
      return any_rank_ties;
    }

    /**
     * Whether the forces must go through the ghost exchange before they are
     * summed (some grain is split between ranks).
     */
    bool
    needs_exchange() const
    {
      return any_rank_shares;
    }

    /**
     * Sets the inverse mass of every tied node to 1 / (group's mass).
     * @p mass holds the owned cells' masses. Collective.
     */
    void
    tie_inverse_mass(const AlignedDoubles &mass,
                     AlignedDoubles       &inverse_mass) const;

    /**
     * Marks the components of a group as prescribed where an owned member's
     * @p inverse_mass is zero (BoundaryConditions prescribes a tied node on
     * all its copies or on none).
     */
    void
    mark_prescribed(const AlignedDoubles &inverse_mass);

    /** Which values sum_over_groups() replaces. */
    enum class Components
    {
      all,
      free_only // prescribed ones keep their own value: their reactions
                // are computed copy by copy
    };

    /**
     * Replaces each component of every member by the sum over its group,
     * of the values of the owned cells: the ghost copies' values come from
     * their owners first (the layout's exchange, when needs_exchange()).
     * Collective then.
     */
    void
    sum_over_groups(AlignedDoubles &values,
                    Components      which = Components::all) const;

    /** The groups the last split() made by parting groups. */
    const std::vector<unsigned int> &
    last_parted_groups() const
    {
      return parted_groups;
    }

    /** The copies (x offsets) the last split() left alone, untied. */
    const std::vector<std::uint32_t> &
    last_released_copies() const
    {
      return released_copies;
    }

    unsigned int
    n_groups() const
    {
      return group_start.empty() ? 0 : group_start.size() - 1;
    }

    /**
     * The members of group @p g as the offsets of their x component in the
     * nodal arrays (the y and z components follow at
     * DofLayout::component_stride).
     */
    std::pair<const std::uint32_t *, const std::uint32_t *>
    members(const unsigned int g) const
    {
      return {member_offsets.data() + group_start[g],
              member_offsets.data() + group_start[g + 1]};
    }

    /** The slot and node of the x component at @p offset. */
    static std::pair<unsigned int, unsigned int>
    slot_and_node(std::size_t offset);

  private:
    /** Fills group_of_copy from the groups. */
    void
    index_groups();

    static constexpr unsigned int no_group = static_cast<unsigned int>(-1);

    const DofLayout           *layout = nullptr;
    std::vector<std::uint32_t> group_start;
    std::vector<std::uint32_t> member_offsets;
    // Bit c set: component c of the group is prescribed.
    std::vector<std::uint8_t> prescribed_components;
    // The group of each copy, [slot * 8 + node]; no_group if untied.
    std::vector<unsigned int> group_of_copy;
    // The cells of the layout by key, for split() (built on first use).
    std::unordered_map<std::uint64_t, unsigned int> slot_of_cell_key;
    // What the last split() changed (last_parted_groups(), ...).
    std::vector<unsigned int>  parted_groups;
    std::vector<std::uint32_t> released_copies;
    // The inserted faces split() has already parted the groups at.
    std::vector<std::uint64_t> parted_faces;
    std::size_t                owned_end       = 0; // offsets below are owned
    bool                       any_rank_ties   = false;
    bool                       any_rank_shares = false;
  };
} // namespace GrainFrac

#endif
