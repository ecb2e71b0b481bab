#include <deal.II/base/geometry_info.h>

#include <grainfrac/core/error.h>
#include <grainfrac/core/gauss_points.h>
#include <grainfrac/core/key_hash.h>
#include <grainfrac/core/trilinear_geometry.h>
#include <grainfrac/interfaces/interface_kernel.h>
#include <grainfrac/interfaces/interface_set.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace GrainFrac
{
  void
  InterfaceSet::StiffnessParameters::declare_parameters(
    dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Integration",
                      "gauss",
                      dealii::Patterns::Selection("gauss|nodal"),
                      "Integration of the interface tractions: `gauss' uses "
                      "2x2 Gauss points per face (the paper's four-point "
                      "cohesive element); `nodal' uses the face vertices, "
                      "which makes each interface a set of node-pair springs.");
    prm.declare_entry("Normal stiffness factor",
                      "20",
                      dealii::Patterns::Double(0),
                      "k_t = factor * E / h_e (dimensionless factor), with E "
                      "the Young's modulus of the two grains (harmonic mean) "
                      "and h_e the smaller of their volumes over the face area "
                      "(m). Used unless Normal stiffness is positive.");
    prm.declare_entry(
      "Shear stiffness factor",
      "20",
      dealii::Patterns::Double(0),
      "k_s = factor * mu / h_e (dimensionless factor), mu the "
      "shear modulus of the grains. Used unless Shear stiffness "
      "is positive.");
    prm.declare_entry(
      "Penalty factor",
      "1",
      dealii::Patterns::Double(0),
      "k_penalty = factor * k_t (dimensionless): the normal "
      "stiffness in compression, which stops interpenetration.");
    prm.declare_entry("Normal stiffness",
                      "0",
                      dealii::Patterns::Double(0),
                      "Initial normal stiffness k_t in tension (Pa/m); 0 means "
                      "use the Normal stiffness factor.");
    prm.declare_entry("Shear stiffness",
                      "0",
                      dealii::Patterns::Double(0),
                      "Initial shear stiffness k_s (Pa/m); 0 means use the "
                      "Shear stiffness factor.");
  }

  void
  InterfaceSet::StiffnessParameters::parse_parameters(
    dealii::ParameterHandler &prm)
  {
    nodal_integration       = prm.get("Integration") == "nodal";
    normal_stiffness_factor = prm.get_double("Normal stiffness factor");
    shear_stiffness_factor  = prm.get_double("Shear stiffness factor");
    penalty_factor          = prm.get_double("Penalty factor");
    normal_stiffness        = prm.get_double("Normal stiffness");
    shear_stiffness         = prm.get_double("Shear stiffness");
    require(normal_stiffness > 0 || normal_stiffness_factor > 0,
            "Interfaces: Normal stiffness factor or Normal stiffness must be "
            "positive.");
    require(shear_stiffness > 0 || shear_stiffness_factor > 0,
            "Interfaces: Shear stiffness factor or Shear stiffness must be "
            "positive.");
    require(penalty_factor > 0, "Interfaces/Penalty factor must be positive.");
  }

  void
  InterfaceSet::reinit(const DofLayout                       &layout,
                       const ElasticGrainOperator            &grains,
                       const GrainMaterials                  &materials,
                       const GrainMap                        &grain_map,
                       const StiffnessParameters             &parameters,
                       const InterfaceProperties::Parameters &properties,
                       const FaceFilter                      &present)
  {
    this->layout = &layout;
    nodal        = parameters.nodal_integration;

    build(find_faces(grain_map, present),
          grains,
          materials,
          grain_map,
          parameters,
          properties);
  }

  void
  InterfaceSet::reinit_subset(const InterfaceSet                    &all,
                              const ElasticGrainOperator            &grains,
                              const GrainMaterials                  &materials,
                              const GrainMap                        &grain_map,
                              const StiffnessParameters             &parameters,
                              const InterfaceProperties::Parameters &properties,
                              const FaceFilter                      &present)
  {
    layout = all.layout;
    nodal  = parameters.nodal_integration;
    // find_faces() meets each face from an owned cell in the order of the
    // slots and face numbers: from the minus cell if it is owned, else from
    // the plus cell. The same order here gives the same batches.
    std::vector<std::pair<std::pair<unsigned int, unsigned int>, FaceCandidate>>
      found;
    for (unsigned int b = 0; b < all.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        {
          const FaceInfo &face = all.face(b, l);
          if (face.area == 0 || !present(face.key))
            continue;
          const unsigned int plus_face =
            layout->cell(face.minus_slot)
              ->neighbor_of_neighbor(face.minus_face_no);
          const bool minus_owned = !layout->is_ghost(face.minus_slot),
                     plus_owned  = !layout->is_ghost(face.plus_slot);
          const FaceCandidate candidate{face.minus_slot,
                                        face.plus_slot,
                                        face.minus_face_no,
                                        plus_face,
                                        minus_owned && plus_owned};
          found.emplace_back(minus_owned
                               ? std::make_pair(face.minus_slot,
                                                face.minus_face_no)
                               : std::make_pair(face.plus_slot, plus_face),
                             candidate);
        }
    std::sort(found.begin(), found.end(), [](const auto &a, const auto &b) {
      return a.first < b.first;
    });
    std::vector<FaceCandidate> candidates;
    candidates.reserve(found.size());
    for (const auto &entry : found)
      candidates.push_back(entry.second);
    build(std::move(candidates),
          grains,
          materials,
          grain_map,
          parameters,
          properties);
  }

  void
  InterfaceSet::build(std::vector<FaceCandidate>             candidates,
                      const ElasticGrainOperator            &grains,
                      const GrainMaterials                  &materials,
                      const GrainMap                        &grain_map,
                      const StiffnessParameters             &parameters,
                      const InterfaceProperties::Parameters &properties)
  {
    const std::vector<std::size_t> index_of_candidate =
      arrange_batches(candidates);
    allocate_batches();
    // Padding lanes keep zero weight: they read and add zeros at offset 0,
    // which every rank has.
    for (std::size_t i = 0; i < candidates.size(); ++i)
      place_face(candidates[i],
                 index_of_candidate[i],
                 grains,
                 materials,
                 grain_map,
                 parameters);

    find_packed_sides();
    face_properties.reinit(*this, properties);
  }

  std::vector<InterfaceSet::FaceCandidate>
  InterfaceSet::find_faces(const GrainMap   &grain_map,
                           const FaceFilter &present) const
  {
    // The faces with the reference direction of each side.
    const DofLayout           &layout = *this->layout;
    std::vector<FaceCandidate> candidates;
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      {
        if (layout.is_padding(s))
          continue;
        const auto &cell = layout.cell(s);
        for (const unsigned int f : cell->face_indices())
          {
            if (cell->at_boundary(f))
              continue;
            const auto neighbor = cell->neighbor(f);
            if (grain_map.shares_nodes(cell, neighbor))
              continue;
            const unsigned int neighbor_slot = layout.slot(neighbor);
            const bool         this_is_minus =
              layout.cell_key(s) < layout.cell_key(neighbor_slot);
            const bool inner = neighbor->is_locally_owned();
            // An inner face is found from both sides; take it once.
            if (inner && !this_is_minus)
              continue;
            const unsigned int neighbor_face = cell->neighbor_of_neighbor(f);
            if (present &&
                !present(this_is_minus ? layout.cell_key(s) * 8 + f
                                       : layout.cell_key(neighbor_slot) * 8 +
                                           neighbor_face))
              continue;
            if (this_is_minus)
              candidates.push_back(
                FaceCandidate{s, neighbor_slot, f, neighbor_face, inner});
            else
              candidates.push_back(
                FaceCandidate{neighbor_slot, s, neighbor_face, f, inner});
          }
      }

    return candidates;
  }

  std::vector<std::size_t>
  InterfaceSet::arrange_batches(std::vector<FaceCandidate> &candidates)
  {
    constexpr unsigned int W = simd_width;
    // Group them: by pass, in pass 0 the inner faces first (they run while
    // the ghost values are in flight), and by the two directions, so that
    // every face of a batch is added in the same passes. Each group fills
    // whole batches.
    const auto group_of = [](const FaceCandidate &c) {
      return ((c.pass() * 2 + (c.inner ? 0 : 1)) * 3 + c.minus_face / 2) * 3 +
             c.plus_face / 2;
    };
    std::stable_sort(candidates.begin(),
                     candidates.end(),
                     [&](const FaceCandidate &a, const FaceCandidate &b) {
                       return group_of(a) < group_of(b);
                     });
    // Within a group, the faces of one cell batch with the same face number
    // and minus side, one per lane, come first as whole batches: their
    // minus values are one aligned load and one store (side_is_packed());
    // the rest follow. The order of the batches within a pass changes no
    // sum (each node gets one force per pass).
    for (std::size_t i = 0; i < candidates.size();)
      {
        std::size_t end = i;
        while (end < candidates.size() &&
               group_of(candidates[end]) == group_of(candidates[i]))
          ++end;
        pack_group(candidates.begin() + i, candidates.begin() + end);
        i = end;
      }
    std::vector<std::size_t> index_of_candidate(candidates.size());
    face_count        = candidates.size();
    inner_batch_count = 0;
    batch_count       = 0;
    pass_first        = {{0, 0, 0, 0}};
    batch_deferred_side.clear();
    batch_deferred_index.clear();
    for (auto &list : deferred_batches)
      list.clear();
    unsigned int n_deferred = 0;
    for (std::size_t i = 0; i < candidates.size();)
      {
        const FaceCandidate &first = candidates[i];
        const unsigned int   group = group_of(first);
        std::size_t          end   = i;
        while (end < candidates.size() && group_of(candidates[end]) == group)
          ++end;
        const unsigned int minus_direction = first.minus_face / 2,
                           plus_direction  = first.plus_face / 2;
        const auto side = minus_direction == plus_direction ? DeferredSide::none
                          : minus_direction > plus_direction
                            ? DeferredSide::minus
                            : DeferredSide::plus;
        const unsigned int n_batches = (end - i + W - 1) / W;
        for (unsigned int k = 0; k < n_batches; ++k)
          {
            batch_deferred_side.push_back(side);
            batch_deferred_index.push_back(
              side == DeferredSide::none ? 0 : n_deferred);
            if (side != DeferredSide::none)
              {
                deferred_batches[std::max(minus_direction, plus_direction)]
                  .push_back(batch_count + k);
                ++n_deferred;
              }
          }
        for (std::size_t j = i; j < end; ++j)
          index_of_candidate[j] = std::size_t(batch_count) * W + (j - i);
        batch_count += n_batches;
        if (first.pass() == 0 && first.inner)
          inner_batch_count = batch_count;
        for (unsigned int p = first.pass() + 1; p < 4; ++p)
          pass_first[p] = batch_count;
        i = end;
      }
    deferred_stash.assign(std::size_t(n_deferred) * 4 * 3 * W, 0.);
    order_for_sweep(candidates, index_of_candidate);
    return index_of_candidate;
  }

  void
  InterfaceSet::order_for_sweep(const std::vector<FaceCandidate> &candidates,
                                std::vector<std::size_t> &index_of_candidate)
  {
    constexpr unsigned int W = simd_width, K = sweep_block_cell_batches;
    const unsigned int     n_owned_slots  = layout->n_owned_slots();
    const unsigned int     n_cell_batches = layout->n_owned_batches();
    const unsigned int     ghost_block    = (n_cell_batches + K - 1) / K;

    std::vector<int> candidate_at(std::size_t(batch_count) * W, -1);
    for (std::size_t i = 0; i < candidates.size(); ++i)
      candidate_at[index_of_candidate[i]] = int(i);
    // The cell batches whose rows a side of @p batch adds to (owned ones),
    // and whether the batch reads a ghost slot at all.
    const auto visit_sides = [&](const unsigned int batch,
                                 const bool         deferred_sides,
                                 const auto        &visit) {
      bool reads_ghost = false;
      for (unsigned int lane = 0; lane < W; ++lane)
        {
          const int i = candidate_at[std::size_t(batch) * W + lane];
          if (i < 0)
            continue;
          for (const DeferredSide side :
               {DeferredSide::minus, DeferredSide::plus})
            {
              const unsigned int slot = side == DeferredSide::minus
                                          ? candidates[i].minus_slot
                                          : candidates[i].plus_slot;
              reads_ghost             = reads_ghost || slot >= n_owned_slots;
              const bool deferred     = batch_deferred_side[batch] == side;
              if (slot < n_owned_slots && deferred == deferred_sides)
                visit(slot / W);
            }
        }
      return reads_ghost;
    };

    // finished[c]: the block after which cell batch c has all its forces of
    // the passes done so far; its grain force comes in block c / K.
    std::vector<unsigned int> finished(n_cell_batches);
    for (unsigned int c = 0; c < n_cell_batches; ++c)
      finished[c] = c / K;
    std::vector<unsigned int>                batch_block(batch_count, 0);
    std::array<std::vector<unsigned int>, 3> deferred_block;
    for (unsigned int direction = 0; direction < 3; ++direction)
      {
        std::vector<unsigned int> next  = finished;
        const auto                ready = [&](unsigned int       block,
                               const unsigned int batch,
                               const bool         deferred_sides) {
          const bool reads_ghost =
            visit_sides(batch, deferred_sides, [&](const unsigned int c) {
              block = std::max(block, finished[c]);
            });
          return reads_ghost ? ghost_block : block;
        };
        const auto mark = [&](const unsigned int block,
                              const unsigned int batch,
                              const bool         deferred_sides) {
          visit_sides(batch, deferred_sides, [&](const unsigned int c) {
            next[c] = std::max(next[c], block);
          });
        };
        for (unsigned int b = pass_first[direction];
             b < pass_first[direction + 1];
             ++b)
          {
            batch_block[b] = ready(0, b, false);
            mark(batch_block[b], b, false);
          }
        // A deferred side is added once its batch has run (an earlier pass)
        // and its own cells are ready.
        for (const unsigned int b : deferred_batches[direction])
          {
            const unsigned int block = ready(batch_block[b], b, true);
            deferred_block[direction].push_back(block);
            mark(block, b, true);
          }
        finished = std::move(next);
      }

    // The cells a face batch reads before their own block (its deferred
    // sides: the other side's cells set its block), as ranges.
    std::vector<bool> read_early(n_cell_batches, false);
    for (unsigned int b = 0; b < batch_count; ++b)
      if (batch_block[b] < ghost_block)
        visit_sides(b, true, [&](const unsigned int c) {
          if (c / K > batch_block[b])
            read_early[c] = true;
        });
    early_read_batches.clear();
    for (unsigned int c = 0; c < n_cell_batches; ++c)
      if (read_early[c])
        {
          if (!early_read_batches.empty() &&
              early_read_batches.back().second == c)
            ++early_read_batches.back().second;
          else
            early_read_batches.emplace_back(c, c + 1);
        }

    // Each pass in the order of the blocks, stable within a block; the
    // blocks' ranges.
    const unsigned int n_blocks = ghost_block + 1;
    sweep_face_first.assign(n_blocks + 1, {{0, 0, 0}});
    sweep_deferred_first.assign(n_blocks + 1, {{0, 0, 0}});
    std::vector<unsigned int> new_index(batch_count);
    for (unsigned int direction = 0; direction < 3; ++direction)
      {
        std::vector<unsigned int> order;
        for (unsigned int b = pass_first[direction];
             b < pass_first[direction + 1];
             ++b)
          order.push_back(b);
        std::stable_sort(order.begin(),
                         order.end(),
                         [&](const unsigned int a, const unsigned int b) {
                           return batch_block[a] < batch_block[b];
                         });
        for (unsigned int k = 0; k < order.size(); ++k)
          new_index[order[k]] = pass_first[direction] + k;
        for (unsigned int block = 0, k = 0; block <= n_blocks; ++block)
          {
            while (k < order.size() && batch_block[order[k]] < block)
              ++k;
            sweep_face_first[block][direction] = pass_first[direction] + k;
          }
      }
    for (auto &index : index_of_candidate)
      index = std::size_t(new_index[index / W]) * W + index % W;
    const auto permuted = [&](const auto &per_batch) {
      auto result = per_batch;
      for (unsigned int b = 0; b < batch_count; ++b)
        result[new_index[b]] = per_batch[b];
      return result;
    };
    batch_deferred_side  = permuted(batch_deferred_side);
    batch_deferred_index = permuted(batch_deferred_index);
    for (unsigned int direction = 0; direction < 3; ++direction)
      {
        auto                     &list = deferred_batches[direction];
        const auto               &when = deferred_block[direction];
        std::vector<unsigned int> order(list.size());
        for (unsigned int k = 0; k < order.size(); ++k)
          order[k] = k;
        std::stable_sort(order.begin(),
                         order.end(),
                         [&](const unsigned int a, const unsigned int b) {
                           return when[a] < when[b];
                         });
        std::vector<unsigned int> sorted(list.size());
        for (unsigned int k = 0; k < order.size(); ++k)
          sorted[k] = new_index[list[order[k]]];
        for (unsigned int block = 0, k = 0; block <= n_blocks; ++block)
          {
            while (k < order.size() && when[order[k]] < block)
              ++k;
            sweep_deferred_first[block][direction] = k;
          }
        list = std::move(sorted);
      }
  }

  std::pair<unsigned int, unsigned int>
  InterfaceSet::sweep_cell_batches(const unsigned int block) const
  {
    const unsigned int n = layout->n_owned_batches();
    return {std::min(block * sweep_block_cell_batches, n),
            std::min((block + 1) * sweep_block_cell_batches, n)};
  }

  void
  InterfaceSet::pack_group(const std::vector<FaceCandidate>::iterator begin,
                           const std::vector<FaceCandidate>::iterator end)
  {
    constexpr unsigned int W = simd_width;
    const auto same_run = [](const FaceCandidate &a, const FaceCandidate &b) {
      return a.minus_slot / W == b.minus_slot / W &&
             a.minus_face == b.minus_face;
    };
    std::stable_sort(begin,
                     end,
                     [](const FaceCandidate &a, const FaceCandidate &b) {
                       return std::make_tuple(a.minus_slot / W,
                                              a.minus_face,
                                              a.minus_slot % W) <
                              std::make_tuple(b.minus_slot / W,
                                              b.minus_face,
                                              b.minus_slot % W);
                     });
    // A run of W faces of one cell batch has every lane once, in order.
    std::vector<FaceCandidate> packed, rest;
    for (auto run = begin; run != end;)
      {
        auto run_end = run;
        while (run_end != end && same_run(*run, *run_end))
          ++run_end;
        auto &target = (run_end - run == W) ? packed : rest;
        target.insert(target.end(), run, run_end);
        run = run_end;
      }
    std::copy(rest.begin(),
              rest.end(),
              std::copy(packed.begin(), packed.end(), begin));
  }

  void
  InterfaceSet::find_packed_sides()
  {
    constexpr unsigned int W = simd_width;
    side_packing.assign(batch_count, 0);
    for (unsigned int b = 0; b < batch_count; ++b)
      for (unsigned int side = 0; side < 2; ++side)
        {
          const std::uint32_t *nodes =
            side == 0 ? minus_offsets(b) : plus_offsets(b);
          bool packed = true;
          for (unsigned int v = 0; v < 4; ++v)
            for (unsigned int l = 0; l < W; ++l)
              packed = packed && face(b, l).area > 0 && nodes[v * W] % W == 0 &&
                       nodes[v * W + l] == nodes[v * W] + l;
          if (packed)
            side_packing[b] |= (1u << side);
        }
  }

  void
  InterfaceSet::allocate_batches()
  {
    constexpr unsigned int W = simd_width;
    minus_nodes.assign(std::size_t(batch_count) * 4 * W, 0);
    plus_nodes.assign(std::size_t(batch_count) * 4 * W, 0);
    normals.assign(std::size_t(batch_count) * 4 * 3 * W, 0.);
    weights.assign(std::size_t(batch_count) * 4 * W, 0.);
    stiffnesses.assign(std::size_t(batch_count) * 3 * W, 0.);
    counted.assign(std::size_t(batch_count) * W, 0.);
    faces.assign(std::size_t(batch_count) * W,
                 FaceInfo{0, 0, 0, 0., 0., 0, 0, 0, 0, false});
    // Lanes without a face get zero weight but a unit normal and unit
    // stiffness, so that a law sees finite input there and its (zero-
    // weighted) traction cannot be NaN.
    for (std::size_t i = 0; i < std::size_t(batch_count) * 4; ++i)
      for (unsigned int l = 0; l < W; ++l)
        normals[(i * 3) * W + l] = 1.;
    std::fill(stiffnesses.begin(), stiffnesses.end(), 1.);
    // The kernel gathers with 32-bit offsets.
    require(
      layout->vector_size() < (std::size_t(1) << 31),
      "InterfaceSet: more than 2^31 values per rank; use more MPI ranks.");
    time_step_limit = std::numeric_limits<double>::max();
  }

  void
  InterfaceSet::place_face(const FaceCandidate        &candidate,
                           const std::size_t           index,
                           const ElasticGrainOperator &grains,
                           const GrainMaterials       &materials,
                           const GrainMap             &grain_map,
                           const StiffnessParameters  &parameters)
  {
    constexpr unsigned int W      = simd_width;
    const DofLayout       &layout = *this->layout;
    const auto            &g      = GaussPoints::both;
    const unsigned int     b = index / W, lane = index % W;
    const auto            &minus_cell = layout.cell(candidate.minus_slot);
    const auto            &plus_cell  = layout.cell(candidate.plus_slot);

    TrilinearGeometry::FaceVertices x;
    unsigned int                    minus_vertex[4], plus_vertex[4];
    for (unsigned int v = 0; v < 4; ++v)
      {
        minus_vertex[v] =
          dealii::GeometryInfo<3>::face_to_cell_vertices(candidate.minus_face,
                                                         v);
        x[v]                     = minus_cell->vertex(minus_vertex[v]);
        const auto global_vertex = minus_cell->vertex_index(minus_vertex[v]);
        plus_vertex[v]           = 8;
        for (unsigned int k = 0; k < 8; ++k)
          if (plus_cell->vertex_index(k) == global_vertex)
            plus_vertex[v] = k;
        require(plus_vertex[v] < 8,
                "InterfaceSet: the two cells of a face do not share its "
                "vertices (non-conforming mesh).");
        minus_nodes[(std::size_t(b) * 4 + v) * W + lane] =
          layout.offset(candidate.minus_slot, 0, minus_vertex[v]);
        plus_nodes[(std::size_t(b) * 4 + v) * W + lane] =
          layout.offset(candidate.plus_slot, 0, plus_vertex[v]);
      }

    const dealii::Tensor<1, 3> minus_to_plus =
      plus_cell->center() - minus_cell->center();
    // On a planar grain boundary (a Voronoi plane drawn as a staircase of
    // cell faces) the law works in the plane's frame and each point
    // carries its area projected on the plane: a uniform jump then gives
    // the plane's traction over the plane's area, and slip along the
    // plane meets no steps.
    // A face inside a breakable grain is no part of a plane.
    const bool intragranular = grain_map.has_intragranular_interfaces() &&
                               grain_map.same_grain(minus_cell, plus_cell);
    const bool planar = grain_map.has_boundary_planes() && !intragranular;
    const dealii::Tensor<1, 3> plane_normal =
      planar ? grain_map.boundary_plane_normal(grain_map.grain_id(minus_cell),
                                               grain_map.grain_id(plus_cell))
             : dealii::Tensor<1, 3>();
    // A cell belongs to the seed nearest its centre, so the centres of
    // the two cells lie on either side of the bisector plane.
    Assert(!planar || plane_normal * minus_to_plus > 0,
           dealii::ExcInternalError());
    double area = 0, carried_area = 0;
    double nodal_area[4] = {0, 0, 0, 0};
    for (unsigned int q = 0; q < 4; ++q)
      {
        const double         s = nodal ? double(q & 1) : g[q & 1];
        const double         t = nodal ? double(q >> 1) : g[q >> 1];
        dealii::Tensor<1, 3> area_vector =
          TrilinearGeometry::face_area_vector(x, s, t);
        const double jacobian = area_vector.norm();
        require(jacobian > 0, "InterfaceSet: a face has zero area.");
        if (area_vector * minus_to_plus < 0)
          area_vector *= -1.;
        const double carried_jacobian =
          planar ? std::abs(area_vector * plane_normal) : jacobian;
        const double weight = 0.25 * carried_jacobian;
        for (unsigned int c = 0; c < 3; ++c)
          normals[((std::size_t(b) * 4 + q) * 3 + c) * W + lane] =
            planar ? plane_normal[c] : area_vector[c] / jacobian;
        weights[(std::size_t(b) * 4 + q) * W + lane] = weight;
        area += 0.25 * jacobian;
        carried_area += weight;
        // Tributary area of each node, for the spring estimate of the step.
        for (unsigned int v = 0; v < 4; ++v)
          nodal_area[v] += TrilinearGeometry::face_shape_value(v, s, t) * 0.25 *
                           carried_jacobian;
      }

    const auto &minus_material = materials.material(minus_cell->material_id());
    const auto &plus_material  = materials.material(plus_cell->material_id());
    const auto  harmonic_mean  = [](const double a, const double b) {
      return 2 * a * b / (a + b);
    };
    // The moduli of the two grains as they are, heterogeneous stiffness
    // included, so that the penalty keeps its ratio to the grains.
    const double minus_factor = grains.modulus_factor(candidate.minus_slot),
                 plus_factor  = grains.modulus_factor(candidate.plus_slot);
    const double youngs_modulus =
      harmonic_mean(minus_factor * minus_material.youngs_modulus,
                    plus_factor * plus_material.youngs_modulus);
    const double shear_modulus =
      harmonic_mean(minus_factor * minus_material.shear_modulus(),
                    plus_factor * plus_material.shear_modulus());
    const double h = std::min(grains.cell_volume(candidate.minus_slot),
                              grains.cell_volume(candidate.plus_slot)) /
                     area;
    const double k_t =
      parameters.normal_stiffness > 0
        ? parameters.normal_stiffness
        : parameters.normal_stiffness_factor * youngs_modulus / h;
    const double k_s =
      parameters.shear_stiffness > 0
        ? parameters.shear_stiffness
        : parameters.shear_stiffness_factor * shear_modulus / h;
    const double k_p = parameters.penalty_factor * k_t;
    stiffnesses[(std::size_t(b) * 3 + 0) * W + lane] = k_t;
    stiffnesses[(std::size_t(b) * 3 + 1) * W + lane] = k_s;
    stiffnesses[(std::size_t(b) * 3 + 2) * W + lane] = k_p;

    const bool counts                  = !layout.is_ghost(candidate.minus_slot);
    counted[std::size_t(b) * W + lane] = counts ? 1. : 0.;

    const double k_max = std::max({k_t, k_p, k_s});
    for (unsigned int v = 0; v < 4; ++v)
      {
        const double omega_squared =
          k_max * nodal_area[v] *
          (1. / grains.node_mass(candidate.minus_slot, minus_vertex[v]) +
           1. / grains.node_mass(candidate.plus_slot, plus_vertex[v]));
        time_step_limit =
          std::min(time_step_limit, 2. / std::sqrt(omega_squared));
      }

    // One key for all faces of a boundary between two grains of many
    // cells (the order of the grains does not matter), so that what is
    // drawn per boundary holds for the whole of it; a face of its own
    // otherwise.
    const std::uint64_t face_key =
      8 * layout.cell_key(candidate.minus_slot) + candidate.minus_face;
    const std::uint64_t minus_grain = grain_map.grain_id(minus_cell),
                        plus_grain  = grain_map.grain_id(plus_cell);
    const std::uint64_t boundary_key =
      grain_map.one_cell_per_grain() || intragranular
        ? face_key
        : mix_bits(mix_bits(std::min(minus_grain, plus_grain)) +
                   std::max(minus_grain, plus_grain));
    faces[index] = FaceInfo{candidate.minus_slot,
                            candidate.plus_slot,
                            candidate.minus_face,
                            area,
                            carried_area,
                            face_key,
                            boundary_key,
                            minus_cell->material_id(),
                            plus_cell->material_id(),
                            intragranular};
  }

  namespace
  {
    /** The vertices of face @p face_no of @p cell, in its face order. */
    TrilinearGeometry::FaceVertices
    face_vertices(const DofLayout::CellIterator &cell,
                  const unsigned int             face_no)
    {
      TrilinearGeometry::FaceVertices x;
      for (unsigned int v = 0; v < 4; ++v)
        x[v] = cell->vertex(
          dealii::GeometryInfo<3>::face_to_cell_vertices(face_no, v));
      return x;
    }
  } // namespace

  dealii::Point<3>
  InterfaceSet::face_centre(const unsigned int batch,
                            const unsigned int lane) const
  {
    const FaceInfo &info = face(batch, lane);
    return TrilinearGeometry::face_point(
      face_vertices(layout->cell(info.minus_slot), info.minus_face_no),
      0.5,
      0.5);
  }

  dealii::Tensor<1, 3>
  InterfaceSet::face_normal(const unsigned int batch,
                            const unsigned int lane) const
  {
    const FaceInfo      &info       = face(batch, lane);
    const auto          &minus_cell = layout->cell(info.minus_slot);
    dealii::Tensor<1, 3> normal     = TrilinearGeometry::face_area_vector(
      face_vertices(minus_cell, info.minus_face_no), 0.5, 0.5);
    normal /= normal.norm();
    if (normal *
          (layout->cell(info.plus_slot)->center() - minus_cell->center()) <
        0)
      normal *= -1.;
    return normal;
  }

  void
  InterfaceSet::add_deferred_forces(const unsigned int direction,
                                    AlignedDoubles    &force) const
  {
    const auto &list = deferred_batches[direction];
    add_deferred_forces(list.data(), list.data() + list.size(), force);
  }

  void
  InterfaceSet::add_deferred_forces(const unsigned int direction,
                                    const unsigned int block,
                                    AlignedDoubles    &force) const
  {
    const unsigned int *list = deferred_batches[direction].data();
    add_deferred_forces(list + sweep_deferred_first[block][direction],
                        list + sweep_deferred_first[block + 1][direction],
                        force);
  }

  void
  InterfaceSet::add_deferred_forces(const unsigned int *const begin,
                                    const unsigned int *const end,
                                    AlignedDoubles           &force) const
  {
    constexpr unsigned int W      = simd_width;
    constexpr auto         stride = DofLayout::component_stride;
    double *const          fd     = force.data();
    for (const unsigned int *entry = begin; entry != end; ++entry)
      {
        const unsigned int   b     = *entry;
        const std::uint32_t *nodes = deferred_side(b) == DeferredSide::minus
                                       ? minus_offsets(b)
                                       : plus_offsets(b);
        const double        *stash = deferred_forces(b);
        for (unsigned int v = 0; v < 4; ++v)
          for (unsigned int c = 0; c < 3; ++c)
            for (unsigned int l = 0; l < W; ++l)
              fd[nodes[v * W + l] + c * stride] += stash[(v * 3 + c) * W + l];
      }
  }

  void
  InterfaceSet::add_initial_stiffness_forces(const AlignedDoubles &u,
                                             AlignedDoubles       &force) const
  {
    using V               = VectorizedDouble;
    const auto spring_law = [](const unsigned int,
                               const unsigned int,
                               const InterfaceKernel::PointKinematics &p,
                               V traction[3]) {
      const V k_n         = max(p.k_t, p.k_penalty);
      const V normal_jump = InterfaceKernel::normal_opening(p.jump, p.normal);
      for (unsigned int c = 0; c < 3; ++c)
        traction[c] =
          p.k_s * p.jump[c] + (k_n - p.k_s) * normal_jump * p.normal[c];
    };
    for (unsigned int direction = 0; direction < 3; ++direction)
      {
        const auto [first, end] = pass_batches(direction);
        InterfaceKernel::dispatch(*this, u, &force, first, end, spring_law);
        add_deferred_forces(direction, force);
      }
  }
} // namespace GrainFrac
