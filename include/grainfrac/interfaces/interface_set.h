#ifndef grainfrac_interfaces_interface_set_h
#define grainfrac_interfaces_interface_set_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <grainfrac/core/dof_layout.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/grains/grain_map.h>
#include <grainfrac/interfaces/interface_properties.h>

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace GrainFrac
{
  /**
   * The zero-thickness cohesive interfaces: one on every interior face between
   * two different grains, with four integration points (2x2 Gauss, or the
   * face vertices for nodal integration), in batches of simd_width faces.
   *
   * Orientation does not depend on the partition: the "minus" side is the
   * cell with the smaller partition-independent key (cell_key.h), and the
   * normal points from minus to plus. A face between an owned and a ghost cell
   * is evaluated on both ranks with the same data, so both get the same
   * tractions.
   *
   * The set holds what every interface law needs: geometry per point, the
   * nodes of both sides, the initial elastic stiffnesses k_t, k_s and
   * k_penalty per face, and the interface properties (type, Weibull factor,
   * initial crack; InterfaceProperties); laws add their own parameters and
   * state.
   */
  class InterfaceSet
  {
  public:
    static constexpr unsigned int points_per_face = 4;

    /** Where the stiffnesses come from: explicit values or E/h, mu/h. */
    struct StiffnessParameters
    {
      double normal_stiffness_factor;
      double shear_stiffness_factor;
      double penalty_factor;
      double normal_stiffness;
      double shear_stiffness;
      bool   nodal_integration;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);
    };

    /**
     * Per real face: what output and postprocessors need (its centre and
     * normal are computed when asked for, face_centre() and face_normal(),
     * rather than stored for every face).
     */
    struct FaceInfo
    {
      unsigned int minus_slot;
      unsigned int plus_slot;
      unsigned int minus_face_no;
      /** The face's area (m^2); 0 marks a padding lane. */
      double area;
      /**
       * The area the face carries in the interface law (m^2): its area,
       * or on a planar grain boundary its area projected on the plane.
       */
      double carried_area;
      /** Partition-independent key: minus cell key * 8 + its face number. */
      std::uint64_t key;
      /**
       * Partition-independent key of the grain boundary the face is part
       * of (the same for all its faces); the face's key where grains are
       * cells and inside grains.
       */
      std::uint64_t boundary_key;
      /** Material ids of the two grains. */
      unsigned int minus_material;
      unsigned int plus_material;
      /** Whether the face lies inside a grain (Intragranular cracks). */
      bool intragranular;
    };

    /** Whether the face of a key (FaceInfo::key) belongs to the set. */
    using FaceFilter = std::function<bool(std::uint64_t face_key)>;

    /**
     * Finds the faces between grains on this rank and assigns them their
     * stiffnesses and @p properties (by default: one type, homogeneous, no
     * initial cracks). With @p present, only the faces it accepts (with
     * extrinsic insertion, the inserted ones).
     */
    void
    reinit(const DofLayout                       &layout,
           const ElasticGrainOperator            &grains,
           const GrainMaterials                  &materials,
           const GrainMap                        &grain_map,
           const StiffnessParameters             &parameters,
           const InterfaceProperties::Parameters &properties = {},
           const FaceFilter                      &present    = {});

    /**
     * reinit() with @p present on the faces of @p all, a set built on the
     * same layout without a filter: the same set, in the same order, found
     * from @p all's faces instead of the mesh's cells (extrinsic insertion
     * rebuilds its set this way at every step that inserts).
     */
    void
    reinit_subset(const InterfaceSet                    &all,
                  const ElasticGrainOperator            &grains,
                  const GrainMaterials                  &materials,
                  const GrainMap                        &grain_map,
                  const StiffnessParameters             &parameters,
                  const InterfaceProperties::Parameters &properties,
                  const FaceFilter                      &present);

    /** Type, Weibull factor and initial-crack flag of every face and point. */
    const InterfaceProperties &
    properties() const
    {
      return face_properties;
    }

    unsigned int
    n_batches() const
    {
      return batch_count;
    }

    /**
     * Batches [0, n_inner_batches) have both sides owned by this rank: the
     * first batches of pass 0, which can run while the ghost values are in
     * flight.
     */
    unsigned int
    n_inner_batches() const
    {
      return inner_batch_count;
    }

    /** Real faces on this rank (both sides owned or one side ghost). */
    unsigned int
    n_faces() const
    {
      return face_count;
    }

    bool
    nodal_integration() const
    {
      return nodal;
    }

    /** Layout offsets of the 4 face nodes per lane: [v * W + lane]. */
    const std::uint32_t *
    minus_offsets(const unsigned int batch) const
    {
      return minus_nodes.data() + std::size_t(batch) * 4 * simd_width;
    }
    const std::uint32_t *
    plus_offsets(const unsigned int batch) const
    {
      return plus_nodes.data() + std::size_t(batch) * 4 * simd_width;
    }

    /**
     * Whether the nodes of one side (0: minus, 1: plus) of @p batch are
     * those of one cell batch, lane for lane: the offsets of face node v
     * are o_v, o_v + 1, ..., with o_v a multiple of simd_width. The kernel
     * then loads and adds that side's values as whole vectors instead of
     * gathering and scattering them lane by lane; the values are the same.
     */
    bool
    side_is_packed(const unsigned int batch, const unsigned int side) const
    {
      return (side_packing[batch] >> side) & 1u;
    }

    /**
     * The unit normal of the law at point q, 3 batches of W values: the
     * face's, or on a planar grain boundary the plane's (GrainMap).
     */
    const double *
    normal(const unsigned int batch, const unsigned int q) const
    {
      return normals.data() + (std::size_t(batch) * 4 + q) * 3 * simd_width;
    }

    /** Area weight of point q (m^2; they add up to the carried area). */
    const double *
    jxw(const unsigned int batch, const unsigned int q) const
    {
      return weights.data() + (std::size_t(batch) * 4 + q) * simd_width;
    }

    /** Initial stiffness k_t, k_s, k_penalty (Pa/m): index 0, 1, 2. */
    const double *
    stiffness(const unsigned int batch, const unsigned int which) const
    {
      return stiffnesses.data() + (std::size_t(batch) * 3 + which) * simd_width;
    }

    /** 1 where this rank counts the face in global sums, else 0. */
    const double *
    count_weight(const unsigned int batch) const
    {
      return counted.data() + std::size_t(batch) * simd_width;
    }

    /** Information per lane; padding lanes have area 0. */
    const FaceInfo &
    face(const unsigned int batch, const unsigned int lane) const
    {
      return faces[std::size_t(batch) * simd_width + lane];
    }

    /** The centre of a real face (m): its parametric midpoint. */
    dealii::Point<3>
    face_centre(unsigned int batch, unsigned int lane) const;

    /**
     * The unit normal of the face itself at its centre, from minus to plus
     * (its geometry, not the plane of a planar grain boundary).
     */
    dealii::Tensor<1, 3>
    face_normal(unsigned int batch, unsigned int lane) const;

    // --- the order of the nodal sums -----------------------------------------
    //
    // A node of a hexahedron lies on one face of its cell per reference
    // direction (faces 0-1: x, 2-3: y, 4-5: z). The batches are grouped in
    // three passes, and pass d adds to every node at most one force: that of
    // its cell's face in direction d. A node's force is therefore the grain
    // force plus its x, y and z face forces in this order, whichever rank owns
    // the cell and in whichever order the batches of a pass run: the result
    // does not depend on the partition. A face that is x for one cell and y
    // for the other (the cells of a general mesh are oriented differently)
    // is evaluated in the earlier pass, which adds one side; the other side's
    // forces wait in a stash for their pass (add_deferred_forces()).

    /** The batches of pass @p direction (0, 1, 2): [first, second). */
    std::pair<unsigned int, unsigned int>
    pass_batches(const unsigned int direction) const
    {
      return {pass_first[direction], pass_first[direction + 1]};
    }

    /** Which side of the faces of @p batch waits for a later pass. */
    enum class DeferredSide : std::uint8_t
    {
      none,
      minus,
      plus
    };

    DeferredSide
    deferred_side(const unsigned int batch) const
    {
      return batch_deferred_side[batch];
    }

    /**
     * Where the face loop stores the forces of the deferred side of
     * @p batch: [face node][component][lane], the force on that side's node.
     * Scratch that carries them from one pass to a later one.
     */
    double *
    deferred_forces(const unsigned int batch) const
    {
      return deferred_stash.data() +
             std::size_t(batch_deferred_index[batch]) * 4 * 3 * simd_width;
    }

    /**
     * Adds the stashed forces of the deferred sides that belong to pass
     * @p direction to @p force; call it after the batches of that pass.
     */
    void
    add_deferred_forces(unsigned int direction, AlignedDoubles &force) const;

    // --- the sweep -----------------------------------------------------------
    //
    // The explicit step evaluates the forces in one sweep over the cell
    // batches (InterfaceLaw::add_forces_in_sweep()): block by block, the grain
    // forces of sweep_block_cell_batches cell batches, then the face batches
    // of each pass that have become ready. A batch of pass d is ready once the
    // cells whose forces it adds to have their grain force and all their
    // forces of the passes before d: the nodal sums are those of the three
    // passes, bit for bit, but the rows of a block are still in cache when
    // their faces add to them. Within each pass the batches are stored in the
    // order of the block that makes them ready; the faces that read a ghost
    // slot, and the faces waiting for them, make up the last block, which
    // runs once the ghost exchange has finished.

    /**
     * Cell batches per block of the sweep: 128 batches of 4 cells (the
     * default SIMD width) are 98 KB of displacement and as much of force,
     * which with the block's faces stay in a core's L2 cache. At 64,000
     * grains blocks of 64 to 1,024 batches measured within the run-to-run
     * spread, 4 batches slower; at 512,000 grains 155 to 179 ns between
     * 16 and 1,024 batches (doc/benchmark.md, "One sweep"). The forces do
     * not depend on it, but the order of the face batches does, and with
     * it the round-off of the static solver's assembled matrix (the
     * pre-stressed runs' baselines).
     */
    static constexpr unsigned int sweep_block_cell_batches = 128;

    /**
     * The owned cell batches that a face batch reads before the block of
     * the batch itself: the deferred sides of faces that run in their other
     * side's block (their forces wait in the stash). Sorted ranges [first,
     * end) of consecutive batches: a step that updates each block of cells
     * just before its forces updates these first
     * (ExplicitOperator::advance_and_compute_forces()).
     */
    const std::vector<std::pair<unsigned int, unsigned int>> &
    cell_batches_read_early() const
    {
      return early_read_batches;
    }

    /**
     * Blocks of the sweep, the last (ghost) block included; 0 before
     * reinit().
     */
    unsigned int
    n_sweep_blocks() const
    {
      return sweep_face_first.empty() ? 0 : sweep_face_first.size() - 1;
    }

    /**
     * The face batches of pass @p direction that block @p block evaluates:
     * [first, second), within pass_batches(direction).
     */
    std::pair<unsigned int, unsigned int>
    sweep_batches(const unsigned int block, const unsigned int direction) const
    {
      return {sweep_face_first[block][direction],
              sweep_face_first[block + 1][direction]};
    }

    /** The owned cell batches of block @p block: [first, second). */
    std::pair<unsigned int, unsigned int>
    sweep_cell_batches(unsigned int block) const;

    /**
     * Adds the stashed forces of the deferred sides of pass @p direction
     * that block @p block adds (after its batches of that pass).
     */
    void
    add_deferred_forces(unsigned int    direction,
                        unsigned int    block,
                        AlignedDoubles &force) const;

    /**
     * Adds the forces of linear springs with the initial stiffness (the
     * larger of k_t and k_penalty normal, k_s tangential): the interface part
     * of the operator whose largest eigenvalue bounds the time step.
     */
    void
    add_initial_stiffness_forces(const AlignedDoubles &u,
                                 AlignedDoubles       &force) const;

    /**
     * The interface stable-step estimate of METHOD 2 on this rank: min over
     * face node pairs of 2 / sqrt(k A (1/m_minus + 1/m_plus)) (s).
     */
    double
    local_time_step_limit() const
    {
      return time_step_limit;
    }

  private:
    /** A face between grains, with the reference direction of each side. */
    struct FaceCandidate
    {
      unsigned int minus_slot, plus_slot, minus_face, plus_face;
      bool         inner; // both sides owned by this rank

      /** The pass of the grain operator after which the face is added. */
      unsigned int
      pass() const
      {
        return std::min(minus_face, plus_face) / 2;
      }
    };

    /** The faces between grains this rank evaluates, each once. */
    std::vector<FaceCandidate>
    find_faces(const GrainMap &grain_map, const FaceFilter &present) const;

    /** Builds the set from @p candidates, as found by find_faces(). */
    void
    build(std::vector<FaceCandidate>             candidates,
          const ElasticGrainOperator            &grains,
          const GrainMaterials                  &materials,
          const GrainMap                        &grain_map,
          const StiffnessParameters             &parameters,
          const InterfaceProperties::Parameters &properties);

    /**
     * Orders @p candidates into whole batches of like faces and sets the
     * batch counts, passes and deferred sides; returns each candidate's
     * place (batch * simd_width + lane).
     */
    std::vector<std::size_t>
    arrange_batches(std::vector<FaceCandidate> &candidates);

    /**
     * Orders the faces of one group so that those of one cell batch, face
     * number and minus side, one per lane, fill whole batches first.
     */
    static void
    pack_group(std::vector<FaceCandidate>::iterator begin,
               std::vector<FaceCandidate>::iterator end);

    /**
     * Orders the batches of each pass (and the deferred sides) by the block
     * of the sweep in which they become ready, keeping the order of those of
     * one block, and sets the blocks' ranges; updates @p index_of_candidate.
     */
    void
    order_for_sweep(const std::vector<FaceCandidate> &candidates,
                    std::vector<std::size_t>         &index_of_candidate);

    /** Adds the stashed forces of the deferred batches [begin, end). */
    void
    add_deferred_forces(const unsigned int *begin,
                        const unsigned int *end,
                        AlignedDoubles     &force) const;

    /** Sets side_is_packed() from the node offsets of every batch. */
    void
    find_packed_sides();

    /** Sizes the per-batch arrays, with safe values in unused lanes. */
    void
    allocate_batches();

    /**
     * Node offsets, normals, weights, stiffnesses, the spring limit of the
     * step and the FaceInfo of @p candidate, at place @p index.
     */
    void
    place_face(const FaceCandidate        &candidate,
               std::size_t                 index,
               const ElasticGrainOperator &grains,
               const GrainMaterials       &materials,
               const GrainMap             &grain_map,
               const StiffnessParameters  &parameters);

    unsigned int                batch_count       = 0;
    unsigned int                inner_batch_count = 0;
    unsigned int                face_count        = 0;
    bool                        nodal             = false;
    std::vector<std::uint32_t>  minus_nodes;
    std::vector<std::uint32_t>  plus_nodes;
    AlignedDoubles              normals;
    AlignedDoubles              weights;
    AlignedDoubles              stiffnesses;
    AlignedDoubles              counted;
    std::vector<FaceInfo>       faces;
    const DofLayout            *layout     = nullptr;
    std::array<unsigned int, 4> pass_first = {{0, 0, 0, 0}};
    std::vector<std::uint8_t>   side_packing;
    std::vector<DeferredSide>   batch_deferred_side;
    std::vector<unsigned int>   batch_deferred_index;
    std::vector<unsigned int>   deferred_batches[3];
    mutable AlignedDoubles      deferred_stash;
    // Per block of the sweep (and one past the last): the first face batch
    // and the first entry of deferred_batches of each pass.
    std::vector<std::array<unsigned int, 3>>           sweep_face_first;
    std::vector<std::array<unsigned int, 3>>           sweep_deferred_first;
    std::vector<std::pair<unsigned int, unsigned int>> early_read_batches;
    InterfaceProperties                                face_properties;
    double                                             time_step_limit = 0;
  };
} // namespace GrainFrac

#endif
