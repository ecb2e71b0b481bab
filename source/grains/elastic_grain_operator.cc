#include <deal.II/base/geometry_info.h>
#include <deal.II/base/mpi.h>

#include <grainfrac/core/error.h>
#include <grainfrac/core/trilinear_geometry.h>
#include <grainfrac/core/voigt.h>
#include <grainfrac/grains/elastic_grain_operator.h>
#include <grainfrac/grains/elastic_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>

namespace GrainFrac
{
  namespace
  {
    using TrilinearGeometry::Vertices;

    constexpr double gauss_points[2] = {ElasticKernel::GaussTable::g0,
                                        ElasticKernel::GaussTable::g1};

    Vertices
    cell_vertices(const DofLayout::CellIterator &cell)
    {
      Vertices x;
      for (unsigned int v = 0; v < 8; ++v)
        x[v] = cell->vertex(v);
      return x;
    }

    dealii::Point<3>
    gauss_point(const unsigned int q)
    {
      return dealii::Point<3>(gauss_points[q & 1],
                              gauss_points[(q >> 1) & 1],
                              gauss_points[(q >> 2) & 1]);
    }

    using GaussJacobians = std::array<dealii::Tensor<2, 3>, 8>;

    GaussJacobians
    gauss_jacobians(const Vertices &x)
    {
      GaussJacobians jacobians;
      for (unsigned int q = 0; q < 8; ++q)
        jacobians[q] = TrilinearGeometry::jacobian(x, gauss_point(q));
      return jacobians;
    }

    /** Whether the Jacobian is the same at every Gauss point (to 1e-12). */
    bool
    is_affine(const GaussJacobians &jacobians)
    {
      const double scale = jacobians[0].norm();
      for (unsigned int q = 1; q < 8; ++q)
        if ((jacobians[q] - jacobians[0]).norm() > 1e-12 * scale)
          return false;
      return true;
    }

    /** N_v at Gauss point q of the unit cell (lexicographic numbering). */
    double
    trilinear_shape_value(const unsigned int v, const unsigned int q)
    {
      double value = 1;
      for (unsigned int k = 0; k < 3; ++k)
        {
          const double xi = gauss_points[(q >> k) & 1];
          value *= ((v >> k) & 1) ? xi : 1 - xi;
        }
      return value;
    }

    std::string
    position(const DofLayout::CellIterator &cell)
    {
      std::ostringstream text;
      text << std::setprecision(4) << cell->center()[0] << ", "
           << cell->center()[1] << ", " << cell->center()[2];
      return text.str();
    }

    /**
     * The scaled Jacobian of a cell at a reference point: det J over the
     * product of the lengths of J's columns, 1 for a cube, 0 for a
     * degenerate cell and negative for an inverted one.
     */
    double
    scaled_jacobian(const Vertices &x, const dealii::Point<3> &xi)
    {
      const auto J       = TrilinearGeometry::jacobian(x, xi);
      double     lengths = 1;
      for (unsigned int d = 0; d < 3; ++d)
        {
          double column = 0;
          for (unsigned int c = 0; c < 3; ++c)
            column += J[c][d] * J[c][d];
          lengths *= std::sqrt(column);
        }
      return lengths > 0 ? dealii::determinant(J) / lengths : 0.;
    }

    /**
     * Why a cell whose Jacobian is not positive at a Gauss point (its
     * stiffness and mass cannot be integrated) is refused: where it is, how
     * bad, and what to change.
     */
    std::string
    unusable_cell_message(const Vertices &x, const std::string &where)
    {
      double at_gauss_points = 1, at_corners = 1;
      for (unsigned int q = 0; q < 8; ++q)
        at_gauss_points =
          std::min(at_gauss_points, scaled_jacobian(x, gauss_point(q)));
      for (unsigned int v = 0; v < 8; ++v)
        at_corners = std::min(
          at_corners,
          scaled_jacobian(x, dealii::GeometryInfo<3>::unit_cell_vertex(v)));
      std::ostringstream text;
      text << std::setprecision(3) << "A cell of the mesh near " << where
           << " m is inverted or degenerate: its scaled Jacobian (det J over "
              "the product of its edge lengths, 1 for a cube) is "
           << at_gauss_points << " at a Gauss point and " << at_corners
           << " at a corner; it must be positive at the Gauss points. Check "
              "the vertex order of that cell, or remesh: with Gmsh, split "
              "tetrahedra into hexahedra (Mesh.SubdivisionAlgorithm = 2 "
              "without Mesh.RecombineAll, as parameter_files/ucs_cylinder.geo "
              "does), use smaller elements near curved surfaces, or a "
              "structured (transfinite) hexahedral mesh.";
      return text.str();
    }

    /** LS-DYNA's characteristic length of a solid: volume over largest face. */
    double
    characteristic_length(const Vertices &x, const double volume)
    {
      double largest_face = 0;
      for (unsigned int f = 0; f < 6; ++f)
        {
          TrilinearGeometry::FaceVertices face;
          for (unsigned int v = 0; v < 4; ++v)
            face[v] = x[dealii::GeometryInfo<3>::face_to_cell_vertices(f, v)];
          largest_face =
            std::max(largest_face, TrilinearGeometry::face_area(face));
        }
      return volume / largest_face;
    }
  } // namespace

  std::vector<unsigned int>
  ElasticGrainOperator::classify_cells(const dealii::DoFHandler<3> &dof_handler)
  {
    std::vector<unsigned int> category(
      dof_handler.get_triangulation().n_active_cells(), general_cells);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        category[cell->active_cell_index()] =
          is_affine(gauss_jacobians(cell_vertices(cell))) ? affine_cells
                                                          : general_cells;
    return category;
  }

  void
  ElasticGrainOperator::reinit(const DofLayout      &dof_layout,
                               const GrainMaterials &materials,
                               const ModulusFactor  &modulus_factor)
  {
    layout                                = &dof_layout;
    const unsigned int W                  = simd_width;
    const auto [affine_begin, affine_end] = layout->batch_range(affine_cells);
    const unsigned int n_batches          = layout->n_owned_batches();

    geometry_offset.assign(n_batches + 1, 0);
    for (unsigned int b = 0; b < n_batches; ++b)
      {
        const bool affine      = (b >= affine_begin && b < affine_end);
        geometry_offset[b + 1] = geometry_offset[b] + (affine ? 10 : 80) * W;
      }
    geometry.assign(geometry_offset[n_batches], 0.);
    lambda.assign(n_batches * W, 0.);
    mu.assign(n_batches * W, 0.);
    mass = layout->make_vector();
    node_masses.assign(std::size_t(layout->n_slots()) * 8, 0.);
    volumes.assign(layout->n_slots(), 0.);
    modulus_factors.clear();
    if (modulus_factor)
      modulus_factors.assign(layout->n_slots(), 1.);
    bulk_time_step_limit = std::numeric_limits<double>::max();

    // The first unusable cell this rank sees; every rank learns of it below,
    // so that all of them stop together rather than one of them leaving the
    // others waiting in a collective call.
    std::string problem;
    for (unsigned int s = 0; s < layout->n_slots(); ++s)
      {
        if (layout->is_padding(s))
          continue;
        const auto        &cell     = layout->cell(s);
        const auto         x        = cell_vertices(cell);
        const auto        &material = materials.material(cell->material_id());
        const unsigned int b = s / W, lane = s % W;
        if (modulus_factor)
          modulus_factors[s] = modulus_factor(cell);

        double     volume    = 0;
        const auto jacobians = gauss_jacobians(x);
        double     gauss_determinants[8];
        for (unsigned int q = 0; q < 8; ++q)
          gauss_determinants[q] = dealii::determinant(jacobians[q]);
        if (*std::min_element(gauss_determinants, gauss_determinants + 8) <= 0)
          {
            if (problem.empty())
              problem = unusable_cell_message(x, position(cell));
            continue;
          }
        for (unsigned int q = 0; q < 8; ++q)
          {
            const auto  &J   = jacobians[q];
            const double det = gauss_determinants[q];
            volume += det / 8.;
            if (s < layout->n_owned_slots())
              {
                const bool affine = (b >= affine_begin && b < affine_end);
                if (affine && q > 0)
                  continue;
                const auto inverse = dealii::invert(J);
                double    *target  = geometry.data() + geometry_offset[b] +
                                 (affine ? 0 : 10 * W * q);
                // Row k of J^{-1} is d xhat_k / d x.
                for (unsigned int k = 0; k < 3; ++k)
                  for (unsigned int d = 0; d < 3; ++d)
                    target[(k * 3 + d) * W + lane] = inverse[k][d];
                target[9 * W + lane] = det / 8.;
              }
          }
        volumes[s] = volume;

        // Row-sum lumping with the Gauss points of the stiffness: node v
        // gets rho sum_q N_v(x_q) det J(x_q) / 8, positive because every N_v
        // is positive at the interior points and det J was checked there;
        // it keeps the mass and its first moment (sum_v N_v = 1, sum_v N_v
        // x_v = x). Vertex quadrature, rho det J(x_v) / 8, would turn
        // negative at a corner folded by a curved boundary. On an affine
        // cell both are rho V / 8, kept in that closed form.
        const bool cell_is_affine = is_affine(jacobians);
        for (unsigned int v = 0; v < 8; ++v)
          {
            double m = 0;
            if (cell_is_affine)
              m = material.density * volume / 8.;
            else
              for (unsigned int q = 0; q < 8; ++q)
                m += material.density * trilinear_shape_value(v, q) *
                     gauss_determinants[q] / 8.;
            node_masses[std::size_t(s) * 8 + v] = m;
            if (s < layout->n_owned_slots())
              for (unsigned int c = 0; c < 3; ++c)
                mass[layout->offset(s, c, v)] = m;
          }

        if (s < layout->n_owned_slots())
          {
            const double factor  = this->modulus_factor(s);
            lambda[b * W + lane] = factor * material.lame_lambda();
            mu[b * W + lane]     = factor * material.shear_modulus();
            bulk_time_step_limit =
              std::min(bulk_time_step_limit,
                       characteristic_length(x, volume) /
                         (std::sqrt(factor) * material.p_wave_speed()));
          }
      }
    for (const auto &message :
         dealii::Utilities::MPI::all_gather(layout->get_communicator(),
                                            problem))
      require(message.empty(), message);
  }

  std::array<double, 64>
  ElasticGrainOperator::consistent_mass(const unsigned int slot) const
  {
    std::array<double, 64> block{};
    if (layout->is_padding(slot))
      return block;
    const auto jacobians = gauss_jacobians(cell_vertices(layout->cell(slot)));
    // The cell's density from its lumped masses, which integrate it exactly
    // (reinit() checked the volume positive).
    double cell_mass = 0;
    for (unsigned int v = 0; v < 8; ++v)
      cell_mass += node_mass(slot, v);
    const double density = cell_mass / volumes[slot];
    for (unsigned int q = 0; q < 8; ++q)
      {
        const double weight = density * dealii::determinant(jacobians[q]) / 8.;
        for (unsigned int i = 0; i < 8; ++i)
          for (unsigned int j = 0; j < 8; ++j)
            block[8 * i + j] += weight * trilinear_shape_value(i, q) *
                                trilinear_shape_value(j, q);
      }
    return block;
  }

  double
  ElasticGrainOperator::largest_modulus_factor() const
  {
    return modulus_factors.empty() ? 1.
                                   : *std::max_element(modulus_factors.begin(),
                                                       modulus_factors.end());
  }

  template <bool affine, bool with_stress, bool with_energy>
  void
  ElasticGrainOperator::loop(const AlignedDoubles &u,
                             AlignedDoubles       *force,
                             VectorizedDouble     *stresses,
                             ExactSum             *energy,
                             const unsigned int    first,
                             const unsigned int    end) const
  {
    using V = VectorizedDouble;
    const auto [kind_first, kind_end] =
      layout->batch_range(affine ? affine_cells : general_cells);
    const unsigned int loop_end = std::min(kind_end, end);
    for (unsigned int b = std::max(kind_first, first); b < loop_end; ++b)
      {
        V             energy_sum = {}; // per cell (lane), summed exactly below
        const double *ub =
          u.data() + std::size_t(b) * DofLayout::dofs_per_batch;
        V u_batch[24], f_batch[24];
        for (unsigned int i = 0; i < 24; ++i)
          u_batch[i] = load(ub + i * simd_width);
        const V *geometry_batch =
          reinterpret_cast<const V *>(geometry.data() + geometry_offset[b]);
        ElasticKernel::apply_batch<affine>(u_batch,
                                           geometry_batch,
                                           load(lambda.data() + b * simd_width),
                                           load(mu.data() + b * simd_width),
                                           f_batch,
                                           with_stress ? stresses + 6 * b
                                                       : nullptr,
                                           with_energy ? &energy_sum : nullptr);
        if (force != nullptr)
          {
            double *fb =
              force->data() + std::size_t(b) * DofLayout::dofs_per_batch;
            for (unsigned int i = 0; i < 24; ++i)
              store(fb + i * simd_width, f_batch[i]);
          }
        if (with_energy)
          energy->add_lanes(energy_sum);
      }
  }

  void
  ElasticGrainOperator::apply(const AlignedDoubles &u,
                              AlignedDoubles       &force,
                              ExactSum *const       strain_energy) const
  {
    apply(u, force, strain_energy, 0, layout->n_owned_batches());
  }

  void
  ElasticGrainOperator::apply(const AlignedDoubles &u,
                              AlignedDoubles       &force,
                              ExactSum *const       strain_energy,
                              const unsigned int    first,
                              const unsigned int    end) const
  {
    if (strain_energy != nullptr)
      {
        loop<true, false, true>(u, &force, nullptr, strain_energy, first, end);
        loop<false, false, true>(u, &force, nullptr, strain_energy, first, end);
        return;
      }
    loop<true, false, false>(u, &force, nullptr, nullptr, first, end);
    loop<false, false, false>(u, &force, nullptr, nullptr, first, end);
  }

  ExactSum
  ElasticGrainOperator::strain_energy(const AlignedDoubles &u) const
  {
    ExactSum energy;
    loop<true, false, true>(u, nullptr, nullptr, &energy);
    loop<false, false, true>(u, nullptr, nullptr, &energy);
    return energy;
  }

  std::vector<dealii::SymmetricTensor<2, 3>>
  ElasticGrainOperator::cell_stresses(const AlignedDoubles &u) const
  {
    std::vector<VectorizedDouble> sums(6 * layout->n_owned_batches(),
                                       VectorizedDouble{});
    loop<true, true, false>(u, nullptr, sums.data(), nullptr);
    loop<false, true, false>(u, nullptr, sums.data(), nullptr);
    std::vector<dealii::SymmetricTensor<2, 3>> stresses(
      layout->n_owned_slots());
    for (unsigned int s = 0; s < layout->n_owned_slots(); ++s)
      if (!layout->is_padding(s))
        for (unsigned int i = 0; i < 6; ++i)
          stresses[s][voigt_pairs[i][0]][voigt_pairs[i][1]] =
            sums[6 * (s / simd_width) + i][s % simd_width] / volumes[s];
    return stresses;
  }
} // namespace GrainFrac
