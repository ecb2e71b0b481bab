#include <deal.II/base/mpi.h>

#include <grainfrac/core/voigt.h>
#include <grainfrac/interfaces/extrinsic_insertion.h>

#include <algorithm>
#include <type_traits>

namespace GrainFrac
{
  void
  ExtrinsicInsertion::reinit(const GrainAssembly &grain_assembly,
                             const InterfaceSet::StiffnessParameters &stiffness,
                             const InterfaceProperties::Parameters &properties)
  {
    assembly = &grain_assembly;
    candidate_set.reinit(grain_assembly.layout(),
                         grain_assembly.grains(),
                         grain_assembly.materials(),
                         grain_assembly.grain_map(),
                         stiffness,
                         properties);
    keys.clear();
    inserted.clear();
    decided.clear();
    const auto &layout     = grain_assembly.layout();
    const auto &face_types = candidate_set.properties();
    for (unsigned int b = 0; b < candidate_set.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        {
          const auto &face = candidate_set.face(b, l);
          if (face.area == 0 || layout.is_ghost(face.minus_slot))
            continue;
          const dealii::Tensor<1, 3> n = candidate_set.face_normal(b, l);
          double weakest               = face_types.strength_factor(b, 0, l);
          for (unsigned int q = 1; q < InterfaceSet::points_per_face; ++q)
            weakest = std::min(weakest, face_types.strength_factor(b, q, l));
          decided.push_back(Decided{face.key,
                                    face.minus_slot,
                                    face.plus_slot,
                                    face_types.type(b, l),
                                    {n[0], n[1], n[2]},
                                    weakest,
                                    false});
        }
    std::sort(decided.begin(),
              decided.end(),
              [](const Decided &a, const Decided &b) { return a.key < b.key; });
  }

  std::vector<ExtrinsicInsertion::InsertedFace>
  ExtrinsicInsertion::find_new_faces(
    const AlignedDoubles              &d,
    const double                       time,
    const InterfaceLaws::InterfaceLaw &law) const
  {
    const DofLayout &layout = assembly->layout();
    // The owned cells' mean stresses, six values a cell, carried to the
    // ghost slots in the places of the first six nodal values of a cell.
    const auto stresses = assembly->grains().cell_stresses(d);
    // A scratch kept between checks: a fresh vector each step costs its
    // pages again.
    AlignedDoubles &carried = carried_stresses;
    if (carried.size() != layout.vector_size())
      carried = layout.make_vector();
    const auto place = [&](const unsigned int slot, const unsigned int i) {
      return layout.offset(slot, i / 2, i % 2);
    };
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int i = 0; i < 6; ++i)
          carried[place(s, i)] =
            stresses[s][voigt_pairs[i][0]][voigt_pairs[i][1]];
    layout.exchange_ghosts_start(carried);
    layout.exchange_ghosts_finish(carried);

    std::vector<InsertedFace> found;
    for (const Decided &face : decided)
      {
        if (face.inserted)
          continue;
        double mean[6];
        for (unsigned int i = 0; i < 6; ++i)
          mean[i] = 0.5 * (carried[place(face.minus_slot, i)] +
                           carried[place(face.plus_slot, i)]);
        // t_i = sigma_ij n_j from the six Voigt components.
        double traction[3] = {0., 0., 0.};
        for (unsigned int i = 0; i < 6; ++i)
          {
            const unsigned int r = voigt_pairs[i][0], c = voigt_pairs[i][1];
            traction[r] += mean[i] * face.normal[c];
            if (r != c)
              traction[c] += mean[i] * face.normal[r];
          }
        if (law.insertion_measure(
              face.type, face.weakest_factor, traction, face.normal) >= 1.)
          found.push_back(InsertedFace{face.key,
                                       {traction[0], traction[1], traction[2]},
                                       time});
      }

    // Every rank gets every rank's finds, as bytes of a plain struct.
    static_assert(std::is_trivially_copyable_v<InsertedFace>);
    const MPI_Comm     communicator = layout.get_communicator();
    const int          count        = int(found.size() * sizeof(InsertedFace));
    const unsigned int n_ranks =
      dealii::Utilities::MPI::n_mpi_processes(communicator);
    std::vector<int> counts(n_ranks), offsets(n_ranks + 1, 0);
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, communicator);
    for (unsigned int r = 0; r < n_ranks; ++r)
      offsets[r + 1] = offsets[r] + counts[r];
    std::vector<InsertedFace> all(offsets[n_ranks] / sizeof(InsertedFace));
    if (offsets[n_ranks] > 0)
      MPI_Allgatherv(found.data(),
                     count,
                     MPI_BYTE,
                     all.data(),
                     counts.data(),
                     offsets.data(),
                     MPI_BYTE,
                     communicator);
    std::sort(all.begin(),
              all.end(),
              [](const InsertedFace &a, const InsertedFace &b) {
                return a.key < b.key;
              });
    return all;
  }

  void
  ExtrinsicInsertion::insert(const std::vector<InsertedFace> &faces)
  {
    for (const InsertedFace &face : faces)
      {
        inserted.emplace(face.key, face);
        const auto here =
          std::lower_bound(decided.begin(),
                           decided.end(),
                           face.key,
                           [](const Decided &d, const std::uint64_t key) {
                             return d.key < key;
                           });
        if (here != decided.end() && here->key == face.key)
          here->inserted = true;
      }
    std::vector<std::uint64_t> added;
    for (const InsertedFace &face : faces)
      added.push_back(face.key);
    std::vector<std::uint64_t> merged;
    merged.reserve(keys.size() + added.size());
    std::merge(keys.begin(),
               keys.end(),
               added.begin(),
               added.end(),
               std::back_inserter(merged));
    keys.swap(merged);
  }
} // namespace GrainFrac
