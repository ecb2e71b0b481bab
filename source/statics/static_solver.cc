#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <Epetra_Map.h>
#include <Epetra_MultiVector.h>
#include <Teuchos_ParameterList.hpp>

#include <grainfrac/core/error.h>
#include <grainfrac/interfaces/interface_kernel.h>
#include <grainfrac/statics/static_solver.h>
#include <grainfrac/time_integration/explicit_operator.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>

namespace GrainFrac
{
  void
  StaticSolver::Parameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Pre-stress");
    prm.declare_entry(
      "Enabled",
      "false",
      dealii::Patterns::Bool(),
      "Whether the run starts from the static equilibrium under the loads "
      "of Active loads below (in-situ stress, confinement, a static "
      "pre-load), at rest, instead of from zero displacement.");
    prm.declare_entry(
      "Active loads",
      "",
      dealii::Patterns::Anything(),
      "The loads applied statically and then held through the run, as in "
      "Boundary conditions/Active loads (each reads its subsection of "
      "Boundary conditions; `NAME: LOAD' for a named instance): tractions "
      "at their full value (no pulse), kinematic loads with their nodes "
      "held (`displacement' prescribes them, `fixed', `roller' and "
      "`velocity' hold them at zero). The loads of Boundary "
      "conditions/Active loads start at t = 0 from that state. The held "
      "loads must hold the specimen against rigid motion.");
    prm.declare_entry("Solver tolerance",
                      "1e-10",
                      dealii::Patterns::Double(1e-16, 1e-2),
                      "CG stops at |K u - f| <= tolerance |f| "
                      "(dimensionless).");
    prm.declare_entry("Maximum iterations",
                      "2000",
                      dealii::Patterns::Integer(1),
                      "CG iterations (dimensionless) after which the static "
                      "solve gives up with an error.");
    prm.leave_subsection();
  }

  void
  StaticSolver::Parameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Pre-stress");
    enabled        = prm.get_bool("Enabled");
    active_loads   = prm.get("Active loads");
    tolerance      = prm.get_double("Solver tolerance");
    max_iterations = prm.get_integer("Maximum iterations");
    prm.leave_subsection();
    require(!enabled ||
              !BoundaryConditions::active_loads(active_loads,
                                                "Pre-stress/Active loads")
                 .empty(),
            "Pre-stress/Active loads is empty, but Pre-stress/Enabled is "
            "true: name the loads to apply statically.");
  }

  StaticSolver::StaticSolver(const GrainAssembly         &assembly,
                             const InterfaceSet          &interfaces,
                             const BoundaryConditions    &loads,
                             InterfaceLaws::InterfaceLaw &law)
      : assembly(assembly)
      , dofs(assembly.dof_handler())
      , layout(assembly.layout())
      , grains(assembly.grains())
      , interfaces(interfaces)
      , ties(assembly.ties())
      , loads(loads)
      , law(law)
  {
  }

  namespace
  {
    using Clock = std::chrono::steady_clock;

    double
    seconds_since(const Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    /** The face-node weights psi[q][v] of the interface set's rule. */
    const double (&face_shape(const bool nodal))[4][4]
    {
      return nodal ? InterfaceKernel::FaceShape<true>::psi
                   : InterfaceKernel::FaceShape<false>::psi;
    }

    /** Layout offset of component @p c of a face node given by its x offset. */
    std::size_t
    component_offset(const std::uint32_t x_offset, const unsigned int c)
    {
      return x_offset + c * DofLayout::component_stride;
    }

    /**
     * Eigenvalues (ascending) and eigenvectors (columns) of a symmetric
     * 6 x 6 matrix by cyclic Jacobi rotations.
     */
    void
    symmetric_eigen(std::array<std::array<double, 6>, 6>  a,
                    std::array<double, 6>                &values,
                    std::array<std::array<double, 6>, 6> &vectors)
    {
      for (unsigned int i = 0; i < 6; ++i)
        for (unsigned int j = 0; j < 6; ++j)
          vectors[i][j] = i == j;
      for (unsigned int sweep = 0; sweep < 100; ++sweep)
        {
          double off = 0, scale = 0;
          for (unsigned int i = 0; i < 6; ++i)
            for (unsigned int j = 0; j < 6; ++j)
              (i == j ? scale : off) += a[i][j] * a[i][j];
          if (off <= 1e-30 * scale || off == 0)
            break;
          for (unsigned int p = 0; p < 5; ++p)
            for (unsigned int q = p + 1; q < 6; ++q)
              {
                if (a[p][q] == 0)
                  continue;
                const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
                const double t =
                  (theta >= 0 ? 1. : -1.) /
                  (std::abs(theta) + std::sqrt(theta * theta + 1));
                const double c = 1 / std::sqrt(t * t + 1), sn = t * c;
                for (unsigned int k = 0; k < 6; ++k)
                  {
                    const double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - sn * akq;
                    a[k][q] = sn * akp + c * akq;
                  }
                for (unsigned int k = 0; k < 6; ++k)
                  {
                    const double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - sn * aqk;
                    a[q][k] = sn * apk + c * aqk;
                  }
                for (unsigned int k = 0; k < 6; ++k)
                  {
                    const double vkp = vectors[k][p], vkq = vectors[k][q];
                    vectors[k][p] = c * vkp - sn * vkq;
                    vectors[k][q] = sn * vkp + c * vkq;
                  }
              }
        }
      // Sort ascending.
      std::array<unsigned int, 6> order = {{0, 1, 2, 3, 4, 5}};
      std::sort(order.begin(),
                order.end(),
                [&](unsigned int i, unsigned int j) {
                  return a[i][i] < a[j][j];
                });
      const auto unsorted = vectors;
      for (unsigned int k = 0; k < 6; ++k)
        {
          values[k] = a[order[k]][order[k]];
          for (unsigned int i = 0; i < 6; ++i)
            vectors[i][k] = unsorted[i][order[k]];
        }
    }

    /**
     * Whether the point (d, x, y, z) @p candidate comes before @p best: a
     * larger d, ties broken by the smaller x, y, z, so that the choice does
     * not depend on the order the points are seen in.
     */
    bool
    farther(const std::array<double, 4> &candidate,
            const std::array<double, 4> &best)
    {
      return candidate[0] > best[0] ||
             (candidate[0] == best[0] &&
              std::lexicographical_compare(candidate.begin() + 1,
                                           candidate.end(),
                                           best.begin() + 1,
                                           best.end()));
    }

    /** Of the points (d, x, y, z) of all ranks, the farthest(). Collective. */
    std::array<double, 4>
    farthest_point(const std::array<double, 4> &local, MPI_Comm communicator)
    {
      const auto all = dealii::Utilities::MPI::all_gather(communicator, local);
      std::array<double, 4> best = all[0];
      for (const auto &candidate : all)
        if (farther(candidate, best))
          best = candidate;
      return best;
    }

    /**
     * The six rigid motions at component @p c of a node at @p x: the three
     * translations, then the rotations e_a x (x - centre) / size about the
     * three axes, scaled to be of the order of the translations.
     */
    std::array<double, 6>
    rigid_motions_at(const dealii::Point<3> &x,
                     const unsigned int      c,
                     const dealii::Point<3> &centre,
                     const double            size)
    {
      const dealii::Tensor<1, 3> r = (x - centre) / size;
      std::array<double, 6>      row{};
      row[c] = 1;
      for (unsigned int a = 0; a < 3; ++a)
        {
          dealii::Tensor<1, 3> axis;
          axis[a]    = 1;
          row[3 + a] = dealii::cross_product_3d(axis, r)[c];
        }
      return row;
    }
  } // namespace

  std::pair<dealii::Point<3>, double>
  StaticSolver::specimen_frame() const
  {
    // The bounding box: minima and maxima are exact, so the frame is the
    // same on any partition (a mean of the vertices would not be).
    const MPI_Comm   communicator = layout.get_communicator();
    dealii::Point<3> low, high;
    for (unsigned int c = 0; c < 3; ++c)
      {
        low[c]  = std::numeric_limits<double>::max();
        high[c] = -low[c];
      }
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int n = 0; n < 8; ++n)
          for (unsigned int c = 0; c < 3; ++c)
            {
              low[c]  = std::min(low[c], layout.cell(s)->vertex(n)[c]);
              high[c] = std::max(high[c], layout.cell(s)->vertex(n)[c]);
            }
    for (unsigned int c = 0; c < 3; ++c)
      {
        low[c]  = dealii::Utilities::MPI::min(low[c], communicator);
        high[c] = dealii::Utilities::MPI::max(high[c], communicator);
      }
    return {0.5 * (low + high), std::max(low.distance(high), 1e-300)};
  }

  AlignedDoubles
  StaticSolver::pin_free_rigid_motions(const AlignedDoubles &held,
                                       unsigned int         &n_free) const
  {
    const MPI_Comm communicator = layout.get_communicator();
    AlignedDoubles pinned       = layout.make_vector();
    n_free                      = 0;

    const auto             frame  = specimen_frame();
    const dealii::Point<3> centre = frame.first;
    const auto rigid = [&](const dealii::Point<3> &x, const unsigned int c) {
      return rigid_motions_at(x, c, frame.first, frame.second);
    };

    // G = sum over the held components of their rows: its null space is the
    // rigid motions they leave free.
    std::array<double, 36> g{};
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int n = 0; n < 8; ++n)
            if (held[layout.offset(s, c, n)] != 0)
              {
                const auto row = rigid(layout.cell(s)->vertex(n), c);
                for (unsigned int i = 0; i < 6; ++i)
                  for (unsigned int j = 0; j < 6; ++j)
                    g[i * 6 + j] += row[i] * row[j];
              }
    dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(g.data(), 36),
                                communicator,
                                dealii::ArrayView<double>(g.data(), 36));
    std::array<std::array<double, 6>, 6> matrix, vectors;
    for (unsigned int i = 0; i < 6; ++i)
      for (unsigned int j = 0; j < 6; ++j)
        matrix[i][j] = g[i * 6 + j];
    std::array<double, 6> values;
    symmetric_eigen(matrix, values, vectors);
    std::vector<std::array<double, 6>> free_motions;
    for (unsigned int k = 0; k < 6; ++k)
      if (values[k] <= 1e-9 * std::max(values[5], 0.))
        free_motions.push_back({{vectors[0][k],
                                 vectors[1][k],
                                 vectors[2][k],
                                 vectors[3][k],
                                 vectors[4][k],
                                 vectors[5][k]}});
    n_free = free_motions.size();
    if (n_free == 0)
      return pinned;

    // Three far-apart nodes: the farthest from the centre, the farthest
    // from it, and the farthest from the line through both.
    std::vector<dealii::Point<3>> nodes;
    for (unsigned int which = 0; which < 3; ++which)
      {
        std::array<double, 4> local = {{-1, 0, 0, 0}};
        for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
          if (!layout.is_padding(s))
            for (unsigned int n = 0; n < 8; ++n)
              {
                const auto x = layout.cell(s)->vertex(n);
                double     d = 0;
                if (which == 0)
                  d = x.distance(centre);
                else if (which == 1)
                  d = x.distance(nodes[0]);
                else
                  {
                    const dealii::Tensor<1, 3> axis =
                      (nodes[1] - nodes[0]) / nodes[1].distance(nodes[0]);
                    const dealii::Tensor<1, 3> r = x - nodes[0];
                    d = (r - (r * axis) * axis).norm();
                  }
                const std::array<double, 4> candidate = {{d, x[0], x[1], x[2]}};
                if (farther(candidate, local))
                  local = candidate;
              }
        const auto best = farthest_point(local, communicator);
        nodes.emplace_back(best[1], best[2], best[3]);
      }

    // Of the 9 components of the three nodes, the n_free that hold the free
    // motions best: pivoted Gram-Schmidt on their rows in the free basis.
    std::vector<std::vector<double>> rows;
    for (const auto &x : nodes)
      for (unsigned int c = 0; c < 3; ++c)
        {
          const auto          row = rigid(x, c);
          std::vector<double> projected(n_free, 0.);
          for (unsigned int k = 0; k < n_free; ++k)
            for (unsigned int i = 0; i < 6; ++i)
              projected[k] += free_motions[k][i] * row[i];
          rows.push_back(projected);
        }
    std::vector<unsigned int> chosen;
    for (unsigned int k = 0; k < n_free; ++k)
      {
        unsigned int best      = 0;
        double       best_norm = -1;
        for (unsigned int r = 0; r < rows.size(); ++r)
          {
            double norm = 0;
            for (const double v : rows[r])
              norm += v * v;
            if (std::find(chosen.begin(), chosen.end(), r) == chosen.end() &&
                norm > best_norm * (1 + 1e-12))
              {
                best      = r;
                best_norm = norm;
              }
          }
        require(best_norm > 1e-20,
                "Pre-stress: the held loads leave rigid motions free that "
                "three nodes cannot hold (a degenerate specimen); hold it "
                "with a fixed or roller load.");
        chosen.push_back(best);
        const std::vector<double> pivot = rows[best];
        for (auto &row : rows)
          {
            double dot = 0;
            for (unsigned int i = 0; i < n_free; ++i)
              dot += row[i] * pivot[i];
            for (unsigned int i = 0; i < n_free; ++i)
              row[i] -= dot / best_norm * pivot[i];
          }
      }

    // Each chosen component is held on the node of one grain there: that
    // of the cell with the smallest key at the node, and all its copies.
    for (const unsigned int r : chosen)
      {
        const dealii::Point<3> &x   = nodes[r / 3];
        const unsigned int      c   = r % 3;
        std::uint64_t           key = std::numeric_limits<std::uint64_t>::max();
        for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
          if (!layout.is_padding(s))
            for (unsigned int n = 0; n < 8; ++n)
              if (layout.cell(s)->vertex(n) == x)
                key = std::min(key, layout.cell_key(s));
        // (deal.II 9.4's MPI::min mishandles 64-bit unsigned keys.)
        MPI_Allreduce(
          MPI_IN_PLACE, &key, 1, MPI_UINT64_T, MPI_MIN, communicator);
        for (unsigned int s = 0; s < layout.n_slots(); ++s)
          if (!layout.is_padding(s) && layout.cell_key(s) == key)
            for (unsigned int n = 0; n < 8; ++n)
              if (layout.cell(s)->vertex(n) == x)
                pinned[layout.offset(s, c, n)] = 1;
      }
    // The copies of a pinned node on other ranks learn of it from the
    // ghost copy of the pinned cell, then the ghosts from their owners.
    layout.exchange_ghosts_start(pinned);
    layout.exchange_ghosts_finish(pinned);
    for (unsigned int g = 0; g < ties.n_groups(); ++g)
      {
        const auto [first, end] = ties.members(g);
        for (unsigned int c = 0; c < 3; ++c)
          {
            bool any = false;
            for (const std::uint32_t *m = first; m != end; ++m)
              any = any || pinned[component_offset(*m, c)] != 0;
            if (any)
              for (const std::uint32_t *m = first; m != end; ++m)
                pinned[component_offset(*m, c)] = 1;
          }
      }
    layout.exchange_ghosts_start(pinned);
    layout.exchange_ghosts_finish(pinned);
    return pinned;
  }

  std::vector<char>
  StaticSolver::compressed_points(const AlignedDoubles &displacement) const
  {
    constexpr unsigned int W = simd_width, P = InterfaceSet::points_per_face;
    std::vector<char> compressed(std::size_t(interfaces.n_batches()) * P * W,
                                 0);
    InterfaceKernel::visit_points(
      interfaces,
      displacement,
      [&](const unsigned int                      batch,
          const unsigned int                      q,
          const InterfaceKernel::PointKinematics &point) {
        const auto opening =
          InterfaceKernel::normal_opening(point.jump, point.normal);
        for (unsigned int l = 0; l < W; ++l)
          compressed[(std::size_t(batch) * P + q) * W + l] = opening[l] < 0;
      });
    return compressed;
  }

  StaticSolver::DamageCheck
  StaticSolver::check_damage(const AlignedDoubles &displacement) const
  {
    constexpr unsigned int W = simd_width, P = InterfaceSet::points_per_face;
    DamageCheck            check;
    const auto             damage = law.damage_at(interfaces, displacement);
    // (An empty set, as extrinsic insertion starts, has nothing to say.)
    require(!law.has_damage() || !damage.empty() || interfaces.n_batches() == 0,
            "Pre-stress: the interface law `" + law.name +
              "' damages interfaces but does not say how much a state would "
              "(InterfaceLaw::damage_at()), which the static solve needs to "
              "check that the pre-load leaves them intact.");
    if (damage.empty())
      return check;
    for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
      for (unsigned int l = 0; l < W; ++l)
        if (interfaces.count_weight(b)[l] > 0)
          for (unsigned int q = 0; q < P; ++q)
            {
              const double d = damage[(std::size_t(b) * P + q) * W + l];
              if (d > 0)
                ++check.points;
              if (d > check.largest)
                {
                  check.largest        = d;
                  check.where          = interfaces.face_centre(b, l);
                  check.interface_type = interfaces.properties().type(b, l);
                }
            }
    check.local_largest = check.largest;
    check.largest =
      dealii::Utilities::MPI::max(check.largest, layout.get_communicator());
    return check;
  }

  /**
   * The linear static problem: its constraints, the grain blocks, the
   * matrix and the vectors, and which interface points are in compression.
   */
  struct StaticSolver::LinearProblem
  {
    dealii::IndexSet                  relevant;
    dealii::AffineConstraints<double> constraints;
    /** 1 at a held component (ghosts included), in the layout. */
    AlignedDoubles held;
    /** Per owned slot the 24 x 24 grain stiffness, row-major. */
    std::vector<double> cell_matrices;
    /** The held tractions' nodal forces: the right-hand side. */
    AlignedDoubles                         traction_force;
    dealii::TrilinosWrappers::SparseMatrix matrix;
    dealii::TrilinosWrappers::MPI::Vector  rhs, solution, ghosted;
    std::unique_ptr<Epetra_MultiVector>    rigid_motions;
    /** compressed_points() of the last solution. */
    std::vector<char> compressed;
  };

  void
  StaticSolver::slot_dof_indices(
    const unsigned int                            slot,
    std::vector<dealii::types::global_dof_index> &indices) const
  {
    for (unsigned int i = 0; i < DofLayout::dofs_per_cell; ++i)
      indices[i] = layout.dof_index(slot, i / 8, i % 8);
  }

  void
  StaticSolver::face_dof_indices(
    const unsigned int                            batch,
    const unsigned int                            lane,
    std::vector<dealii::types::global_dof_index> &indices) const
  {
    for (unsigned int side = 0; side < 2; ++side)
      {
        const std::uint32_t *nodes = side == 0 ? interfaces.minus_offsets(batch)
                                               : interfaces.plus_offsets(batch);
        for (unsigned int v = 0; v < 4; ++v)
          {
            const auto [slot, node] =
              GrainNodeTies::slot_and_node(nodes[v * simd_width + lane]);
            for (unsigned int c = 0; c < 3; ++c)
              indices[side * 12 + v * 3 + c] = layout.dof_index(slot, c, node);
          }
      }
  }

  void
  StaticSolver::make_constraints(LinearProblem &problem, Report &report) const
  {
    const MPI_Comm communicator = layout.get_communicator();
    // The owner of a cell sees every copy of its nodes (the layout holds
    // the ghost cells of their grains), so it names the master of each
    // node and the ghost exchange carries that choice to the other ranks.
    AlignedDoubles  master = layout.make_vector();
    AlignedDoubles &held   = problem.held;
    held                   = layout.make_vector();
    AlignedDoubles value   = layout.make_vector();
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int n = 0; n < 8; ++n)
            master[layout.offset(s, c, n)] = layout.dof_index(s, c, n);
    for (unsigned int g = 0; g < ties.n_groups(); ++g)
      {
        const auto [first, end] = ties.members(g);
        const auto [master_slot, master_node] =
          GrainNodeTies::slot_and_node(*first);
        for (const std::uint32_t *m = first; m != end; ++m)
          {
            const auto [slot, node] = GrainNodeTies::slot_and_node(*m);
            if (!layout.is_ghost(slot))
              for (unsigned int c = 0; c < 3; ++c)
                master[component_offset(*m, c)] =
                  layout.dof_index(master_slot, c, master_node);
          }
      }
    for (const auto &[offset, u] : loads.held_displacements())
      {
        held[offset]  = 1;
        value[offset] = u;
      }
    for (AlignedDoubles *field : {&master, &held, &value})
      {
        layout.exchange_ghosts_start(*field);
        layout.exchange_ghosts_finish(*field);
      }

    const AlignedDoubles pinned =
      pin_free_rigid_motions(held, report.free_rigid_motions);

    auto &constraints = problem.constraints;
    constraints.reinit(problem.relevant);
    unsigned long long local_unknowns = 0;
    for (unsigned int s = 0; s < layout.n_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int n = 0; n < 8; ++n)
            {
              const std::size_t o   = layout.offset(s, c, n);
              const auto        dof = layout.dof_index(s, c, n);
              const auto        root =
                static_cast<dealii::types::global_dof_index>(master[o]);
              if (held[o] != 0)
                {
                  constraints.add_line(dof);
                  constraints.set_inhomogeneity(dof, value[o]);
                }
              else if (pinned[o] != 0)
                constraints.add_line(dof);
              else if (root != dof)
                {
                  constraints.add_line(dof);
                  constraints.add_entry(dof, root, 1.);
                }
              else if (!layout.is_ghost(s))
                ++local_unknowns;
            }
    constraints.close();
    report.n_unknowns =
      dealii::Utilities::MPI::sum(local_unknowns, communicator);
  }

  void
  StaticSolver::compute_grain_blocks(LinearProblem &problem) const
  {
    // The cells are independent in the grain operator, so one application
    // to the unit vector of local DoF j in every cell gives column j of
    // every cell's stiffness.
    constexpr unsigned int n_cell_dofs = DofLayout::dofs_per_cell;
    const unsigned int     n_owned     = layout.n_owned_slots();
    problem.cell_matrices.assign(std::size_t(n_owned) * n_cell_dofs *
                                   n_cell_dofs,
                                 0.);
    AlignedDoubles unit  = layout.make_vector();
    AlignedDoubles force = layout.make_vector();
    for (unsigned int j = 0; j < n_cell_dofs; ++j)
      {
        const unsigned int cj = j / 8, nj = j % 8;
        std::fill(unit.begin(), unit.end(), 0.);
        std::fill(force.begin(), force.end(), 0.);
        for (unsigned int s = 0; s < n_owned; ++s)
          if (!layout.is_padding(s))
            unit[layout.offset(s, cj, nj)] = 1.;
        grains.apply(unit, force);
        for (unsigned int s = 0; s < n_owned; ++s)
          if (!layout.is_padding(s))
            for (unsigned int i = 0; i < n_cell_dofs; ++i)
              problem.cell_matrices[(std::size_t(s) * n_cell_dofs + i) *
                                      n_cell_dofs +
                                    j] = -force[layout.offset(s, i / 8, i % 8)];
      }
  }

  void
  StaticSolver::make_matrix(LinearProblem &problem, Report &report) const
  {
    const MPI_Comm                 communicator = layout.get_communicator();
    const dealii::IndexSet        &owned        = dofs.locally_owned_dofs();
    dealii::DynamicSparsityPattern pattern(problem.relevant);
    std::vector<dealii::types::global_dof_index> cell_indices(
      DofLayout::dofs_per_cell);
    std::vector<dealii::types::global_dof_index> face_indices(24);
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        {
          slot_dof_indices(s, cell_indices);
          problem.constraints.add_entries_local_to_global(cell_indices,
                                                          pattern,
                                                          false);
        }
    for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        if (interfaces.count_weight(b)[l] > 0)
          {
            face_dof_indices(b, l, face_indices);
            problem.constraints.add_entries_local_to_global(face_indices,
                                                            pattern,
                                                            false);
          }
    dealii::SparsityTools::distribute_sparsity_pattern(pattern,
                                                       owned,
                                                       communicator,
                                                       problem.relevant);
    problem.matrix.reinit(owned, owned, pattern, communicator);
    report.matrix_nonzeros = problem.matrix.n_nonzero_elements();
    report.matrix_bytes =
      dealii::Utilities::MPI::sum(double(problem.matrix.memory_consumption()),
                                  communicator);

    problem.rhs.reinit(owned, communicator);
    problem.solution.reinit(owned, communicator);
    problem.ghosted.reinit(owned, problem.relevant, communicator);
    problem.compressed.assign(std::size_t(interfaces.n_batches()) *
                                InterfaceSet::points_per_face * simd_width,
                              0);

    // The near-null space of the multigrid: the six rigid motions (three
    // translations, three rotations about the centre), without which ML
    // coarsens the rotations badly (slow or stalled CG once only a few
    // nodes hold them).
    const Epetra_Map &row_map = problem.matrix.trilinos_matrix().RowMap();
    problem.rigid_motions = std::make_unique<Epetra_MultiVector>(row_map, 6);
    const auto [centre, size] = specimen_frame();
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int n = 0; n < 8; ++n)
          for (unsigned int c = 0; c < 3; ++c)
            {
              const int local =
                row_map.LID(static_cast<int>(layout.dof_index(s, c, n)));
              const auto row =
                rigid_motions_at(layout.cell(s)->vertex(n), c, centre, size);
              for (unsigned int k = 0; k < 6; ++k)
                (*problem.rigid_motions)[k][local] = row[k];
            }
  }

  void
  StaticSolver::assemble(LinearProblem &problem) const
  {
    constexpr unsigned int W = simd_width, P = InterfaceSet::points_per_face;
    constexpr unsigned int n_cell_dofs = DofLayout::dofs_per_cell;
    const auto            &psi    = face_shape(interfaces.nodal_integration());
    auto                  &matrix = problem.matrix;
    auto                  &rhs    = problem.rhs;
    matrix                        = 0;
    rhs                           = 0;
    std::vector<dealii::types::global_dof_index> cell_indices(n_cell_dofs);
    std::vector<dealii::types::global_dof_index> face_indices(24);
    dealii::FullMatrix<double> cell_matrix(n_cell_dofs, n_cell_dofs);
    dealii::Vector<double>     cell_rhs(n_cell_dofs);
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        {
          for (unsigned int i = 0; i < n_cell_dofs; ++i)
            {
              for (unsigned int j = 0; j < n_cell_dofs; ++j)
                cell_matrix(i, j) =
                  problem.cell_matrices[(std::size_t(s) * n_cell_dofs + i) *
                                          n_cell_dofs +
                                        j];
              cell_rhs(i) =
                problem.traction_force[layout.offset(s, i / 8, i % 8)];
            }
          slot_dof_indices(s, cell_indices);
          problem.constraints.distribute_local_to_global(
            cell_matrix, cell_rhs, cell_indices, matrix, rhs);
        }
    dealii::FullMatrix<double> face_matrix(24, 24);
    dealii::Vector<double>     face_rhs(24);
    for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
      for (unsigned int l = 0; l < W; ++l)
        {
          if (interfaces.count_weight(b)[l] == 0)
            continue;
          // T = D [[u]], D = k_s I + (k_n - k_s) n n, with [[u]] =
          // sum_v psi_qv (u_plus,v - u_minus,v).
          face_matrix      = 0;
          const double k_s = interfaces.stiffness(b, 1)[l];
          for (unsigned int q = 0; q < P; ++q)
            {
              const double k_n =
                problem.compressed[(std::size_t(b) * P + q) * W + l]
                  ? interfaces.stiffness(b, 2)[l]
                  : interfaces.stiffness(b, 0)[l];
              const double w = interfaces.jxw(b, q)[l];
              double       n[3];
              for (unsigned int c = 0; c < 3; ++c)
                n[c] = interfaces.normal(b, q)[c * W + l];
              double D[3][3];
              for (unsigned int c = 0; c < 3; ++c)
                for (unsigned int e = 0; e < 3; ++e)
                  D[c][e] = (c == e ? k_s : 0.) + (k_n - k_s) * n[c] * n[e];
              for (unsigned int v = 0; v < 4; ++v)
                for (unsigned int u = 0; u < 4; ++u)
                  {
                    const double a = psi[q][v] * psi[q][u] * w;
                    if (a == 0)
                      continue;
                    for (unsigned int c = 0; c < 3; ++c)
                      for (unsigned int e = 0; e < 3; ++e)
                        for (unsigned int side = 0; side < 2; ++side)
                          for (unsigned int other = 0; other < 2; ++other)
                            face_matrix(side * 12 + v * 3 + c,
                                        other * 12 + u * 3 + e) +=
                              (side == other ? a : -a) * D[c][e];
                  }
            }
          face_dof_indices(b, l, face_indices);
          problem.constraints.distribute_local_to_global(
            face_matrix, face_rhs, face_indices, matrix, rhs);
        }
    matrix.compress(dealii::VectorOperation::add);
    rhs.compress(dealii::VectorOperation::add);
  }

  void
  StaticSolver::solve_linear_system(const Parameters &parameters,
                                    LinearProblem    &problem,
                                    AlignedDoubles   &displacement,
                                    Report           &report) const
  {
    auto                                      phase = Clock::now();
    dealii::TrilinosWrappers::PreconditionAMG amg;
    dealii::TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
    amg_data.elliptic              = true;
    amg_data.higher_order_elements = false;
    amg_data.smoother_sweeps       = 2;
    amg_data.aggregation_threshold = 1e-4;
    Teuchos::ParameterList              ml_parameters;
    std::unique_ptr<Epetra_MultiVector> unused_modes;
    amg_data.set_parameters(ml_parameters, unused_modes, problem.matrix);
    ml_parameters.set("null space: type", "pre-computed");
    ml_parameters.set("null space: dimension", 6);
    ml_parameters.set("null space: vectors", problem.rigid_motions->Values());
    amg.initialize(problem.matrix, ml_parameters);
    report.preconditioner_seconds += seconds_since(phase);

    phase             = Clock::now();
    const double norm = problem.rhs.l2_norm();
    require(std::isfinite(norm),
            "Pre-stress: the held loads are not finite at some node (an "
            "expression of Traction or Displacement in their subsections "
            "of Boundary conditions evaluates to inf or nan there).");
    problem.solution = 0;
    if (norm > 0)
      {
        dealii::SolverControl control(parameters.max_iterations,
                                      parameters.tolerance * norm,
                                      false,
                                      false);
        dealii::SolverCG<dealii::TrilinosWrappers::MPI::Vector> cg(control);
        try
          {
            cg.solve(problem.matrix, problem.solution, problem.rhs, amg);
          }
        catch (const dealii::SolverControl::NoConvergence &failure)
          {
            std::ostringstream message;
            message << std::scientific << std::setprecision(3)
                    << "Pre-stress: CG did not reach Solver tolerance = "
                    << parameters.tolerance << " in " << failure.last_step
                    << " iterations (relative residual "
                    << failure.last_residual / norm
                    << "). Raise Pre-stress/Maximum iterations or the "
                       "tolerance, and check that the held loads hold "
                       "the specimen against rigid motion (a roller or "
                       "fixed boundary in each direction).";
            throw InputError(message.str());
          }
        report.iterations      = control.last_step();
        report.solver_residual = control.last_value() / norm;
      }
    else
      report.iterations = 0;
    report.total_iterations += report.iterations;
    ++report.solves;
    problem.constraints.distribute(problem.solution);
    problem.ghosted = problem.solution;
    for (unsigned int s = 0; s < layout.n_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int n = 0; n < 8; ++n)
            displacement[layout.offset(s, c, n)] =
              problem.ghosted(layout.dof_index(s, c, n));
    report.solve_seconds += seconds_since(phase);
  }

  bool
  StaticSolver::has_penalty() const
  {
    bool differs = false;
    for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
      for (unsigned int l = 0; l < simd_width; ++l)
        differs = differs || (interfaces.count_weight(b)[l] > 0 &&
                              interfaces.stiffness(b, 0)[l] !=
                                interfaces.stiffness(b, 2)[l]);
    return dealii::Utilities::MPI::logical_or(differs,
                                              layout.get_communicator());
  }

  unsigned int
  StaticSolver::update_compressed_points(
    LinearProblem        &problem,
    const AlignedDoubles &displacement) const
  {
    constexpr unsigned int W = simd_width, P = InterfaceSet::points_per_face;
    const auto             sides   = compressed_points(displacement);
    unsigned int           changes = 0;
    for (std::size_t i = 0; i < sides.size(); ++i)
      changes += sides[i] != problem.compressed[i] &&
                 interfaces.count_weight(i / (P * W))[i % W] > 0;
    problem.compressed = sides;
    return dealii::Utilities::MPI::sum(changes, layout.get_communicator());
  }

  StaticSolver::Report
  StaticSolver::solve(const Parameters &parameters,
                      AlignedDoubles   &displacement)
  {
    const auto    start = Clock::now();
    Report        report;
    LinearProblem problem;
    dealii::DoFTools::extract_locally_relevant_dofs(dofs, problem.relevant);

    make_constraints(problem, report);
    compute_grain_blocks(problem);
    problem.traction_force = layout.make_vector();
    loads.add_held_tractions(problem.traction_force);
    make_matrix(problem, report);
    report.assembly_seconds += seconds_since(start);

    // With a penalty stiffness in compression the problem is piecewise
    // linear: solve again until no point changes side.
    const bool             piecewise      = has_penalty();
    constexpr unsigned int maximum_solves = 30;
    for (;;)
      {
        const auto phase = Clock::now();
        assemble(problem);
        report.assembly_seconds += seconds_since(phase);
        solve_linear_system(parameters, problem, displacement, report);
        if (!piecewise)
          break;
        const unsigned int changes =
          update_compressed_points(problem, displacement);
        if (changes == 0)
          break;
        require(report.solves < maximum_solves,
                "Pre-stress: the interface points still change between "
                "tension (k_t) and compression (k_penalty) after " +
                  std::to_string(maximum_solves) + " solves (" +
                  std::to_string(changes) +
                  " changed in the last); set Interfaces/Penalty factor = 1.");
      }

    check_interfaces_intact(displacement, report);
    check_equilibrium(parameters, displacement, problem.held, report);
    return report;
  }

  void
  StaticSolver::check_interfaces_intact(const AlignedDoubles &displacement,
                                        Report               &report) const
  {
    const MPI_Comm communicator = layout.get_communicator();
    // The static response is linear in the loads, so scaling the solution
    // scales them: bisection on the factor finds where damage starts.
    AlignedDoubles scaled     = displacement;
    const auto     damaged_at = [&](const double factor) {
      for (std::size_t i = 0; i < scaled.size(); ++i)
        scaled[i] = factor * displacement[i];
      return check_damage(scaled).largest > 0;
    };
    const auto onset_between = [&](double below, double above) {
      for (unsigned int i = 0; i < 60 && above - below > 1e-4 * below; ++i)
        {
          const double middle                  = std::sqrt(below * above);
          (damaged_at(middle) ? above : below) = middle;
        }
      return below;
    };
    const auto damage = check_damage(displacement);
    if (damage.largest > 0)
      {
        // The worst point's rank names it.
        const unsigned int rank =
          dealii::Utilities::MPI::this_mpi_process(communicator);
        const unsigned int worst_rank = dealii::Utilities::MPI::min(
          damage.local_largest == damage.largest
            ? rank
            : std::numeric_limits<unsigned int>::max(),
          communicator);
        std::vector<double> where = {damage.where[0],
                                     damage.where[1],
                                     damage.where[2],
                                     double(damage.interface_type)};
        MPI_Bcast(where.data(), 4, MPI_DOUBLE, worst_rank, communicator);
        const auto points =
          dealii::Utilities::MPI::sum(damage.points, communicator);
        const double       onset = onset_between(1e-6, 1.);
        std::ostringstream message;
        message << std::setprecision(4) << "Pre-stress: the static solution "
                << "damages " << points
                << " interface integration points (largest damage "
                << damage.largest << ", at the face near (" << where[0] << ", "
                << where[1] << ", " << where[2] << ") m, interface type "
                << where[3] << "); damage starts at " << 100 * onset
                << " % of the held loads, which exceed the strength of the "
                   "intact interfaces. Lower the pre-load, or raise the "
                   "interface strengths.";
        throw InputError(message.str());
      }
    report.damage_load_factor       = std::numeric_limits<double>::infinity();
    constexpr double largest_factor = 1e3;
    if (law.has_damage() && damaged_at(largest_factor))
      report.damage_load_factor = onset_between(1., largest_factor);
  }

  void
  StaticSolver::check_equilibrium(const Parameters     &parameters,
                                  AlignedDoubles       &displacement,
                                  const AlignedDoubles &held,
                                  Report               &report) const
  {
    const MPI_Comm communicator = layout.get_communicator();
    // The forces of the explicit step at the solution (this also brings
    // the law's history to it): the free components must balance.
    AlignedDoubles force = layout.make_vector();
    grains.apply(displacement, force);
    double largest_grain_force = 0;
    for (std::size_t i = 0;
         i < std::size_t(layout.n_owned_batches()) * DofLayout::dofs_per_batch;
         ++i)
      largest_grain_force = std::max(largest_grain_force, std::abs(force[i]));
    ExplicitOperator(assembly, interfaces, law, nullptr, nullptr)
      .internal_forces(displacement, force);
    loads.add_held_tractions(force);
    // A held node's reaction balances the forces on all its copies: their
    // sum, taken before the copies are tied.
    report.reactions = loads.held_reactions(force, communicator);
    if (ties.active())
      ties.sum_over_groups(force, GrainNodeTies::Components::all);
    double largest_free_force = 0;
    for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
      if (!layout.is_padding(s))
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int n = 0; n < 8; ++n)
            {
              const std::size_t o = layout.offset(s, c, n);
              if (held[o] == 0)
                largest_free_force =
                  std::max(largest_free_force, std::abs(force[o]));
            }
    largest_grain_force =
      dealii::Utilities::MPI::max(largest_grain_force, communicator);
    largest_free_force =
      dealii::Utilities::MPI::max(largest_free_force, communicator);
    report.equilibrium_residual =
      largest_grain_force > 0 ? largest_free_force / largest_grain_force : 0.;
    // A looser solver tolerance is the user's choice of a looser balance.
    const double balance_limit = std::max(1e-6, 1e2 * parameters.tolerance);
    require(report.equilibrium_residual < balance_limit,
            "Pre-stress: the static solution is out of equilibrium in the "
            "explicit step (largest free nodal force " +
              to_text(report.equilibrium_residual) +
              " of the largest grain force, limit " + to_text(balance_limit) +
              "): " +
              (report.free_rigid_motions > 0
                 ? "the held loads leave " +
                     std::to_string(report.free_rigid_motions) +
                     " rigid motions free and are not in balance along them "
                     "(the nodes that held them in the static solve carry a "
                     "force); balance the held tractions, or hold the "
                     "specimen with a fixed or roller load. Or "
                 : std::string()) +
              "the interface law `" + law.name +
              "' is not linear with the initial stiffnesses k_t, k_s, "
              "k_penalty up to damage, which the static problem assumes.");
  }
} // namespace GrainFrac
