#include <deal.II/base/geometry_info.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <grainfrac/core/error.h>
#include <grainfrac/core/gauss_points.h>
#include <grainfrac/core/trilinear_geometry.h>
#include <grainfrac/loading/boundary_conditions.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

namespace GrainFrac
{
  namespace
  {
    /** A position for messages: "(x, y, z) m". */
    std::string
    point_text(const dealii::Point<3> &point)
    {
      std::ostringstream text;
      text << std::setprecision(4) << '(' << point[0] << ", " << point[1]
           << ", " << point[2] << ") m";
      return text.str();
    }
  } // namespace

  std::vector<PluginInstance>
  BoundaryConditions::active_loads(const std::string &text,
                                   const std::string &entry)
  {
    return BoundaryLoads::Registry::instance().instances(text,
                                                         entry,
                                                         "boundary load");
  }

  void
  BoundaryConditions::declare_parameters(
    dealii::ParameterHandler          &prm,
    const std::vector<PluginInstance> &instances)
  {
    const auto &registry = BoundaryLoads::Registry::instance();
    prm.enter_subsection("Boundary conditions");
    prm.declare_entry(
      "Active loads",
      "",
      dealii::Patterns::Anything(),
      "The boundary loads that act, separated by commas. Each is a load "
      "below, which reads its boundary ids and values from the subsection "
      "of its name, or `NAME: LOAD', an instance of LOAD with a name of its "
      "own that reads the subsection NAME (`top: velocity, bottom: "
      "velocity' for two velocity loads); NAME also names its history "
      "columns. Boundaries without a load are free (traction-free). "
      "Available:" +
        registry.documentation());
    registry.declare_all_parameters(prm);
    registry.declare_instance_parameters(prm, instances);
    prm.leave_subsection();
  }

  void
  BoundaryConditions::parse_parameters(dealii::ParameterHandler          &prm,
                                       const std::vector<PluginInstance> &held)
  {
    const auto &registry = BoundaryLoads::Registry::instance();
    loads.clear();
    prm.enter_subsection("Boundary conditions");
    const auto dynamic = active_loads(prm.get("Active loads"));
    for (const auto &instance : held)
      {
        for (const auto &other : dynamic)
          require(other.name != instance.name,
                  "Boundary conditions/Active loads and Pre-stress/Active "
                  "loads both list `" +
                    instance.name +
                    "': a load is either held from the static solution on "
                    "or acts from t = 0; name it in one list.");
        ActiveLoad load;
        load.plugin = registry.create_and_parse(instance, "boundary load", prm);
        load.held   = true;
        require(load.plugin->friction_coefficient() == 0,
                "Boundary conditions/" + instance.name +
                  "/Friction coefficient: friction is not modelled in the "
                  "static problem of Pre-stress; set it to 0 for a load of "
                  "Pre-stress/Active loads.");
        loads.push_back(std::move(load));
      }
    for (const auto &instance : dynamic)
      {
        ActiveLoad load;
        load.plugin = registry.create_and_parse(instance, "boundary load", prm);
        require(!load.plugin->static_only(),
                "Boundary conditions/Active loads: `" + instance.name + "' (" +
                  instance.plugin +
                  ") is a static load; list it in Pre-stress/Active loads "
                  "(with Pre-stress/Enabled = true).");
        loads.push_back(std::move(load));
      }
    prm.leave_subsection();
  }

  void
  BoundaryConditions::setup(const DofLayout                &layout,
                            const ElasticGrainOperator     &grains,
                            const GrainNodeTies            &ties,
                            const dealii::Triangulation<3> &mesh,
                            const AlignedDoubles           &initial_velocity)
  {
    check_boundary_ids(mesh);
    std::vector<bool> taken(layout.vector_size(), false);
    // Per load: the components each node has prescribed, and for loads with
    // friction the sign of the outward normal's prescribed component.
    std::vector<ConstrainedNodes> constrained_by_load(loads.size());
    std::vector<OutwardSigns>     outward_sign_by_load(loads.size());

    // A face that a load cannot act on may be on one rank only: every rank
    // stops with its message rather than waiting in the next collective.
    run_collectively(mesh.get_communicator(), [&]() {
      for (std::size_t l = 0; l < loads.size(); ++l)
        {
          auto &load = loads[l];
          load.dofs.clear();
          load.points.clear();
          load.friction_nodes.clear();
          collect_load_faces(load,
                             layout,
                             grains,
                             constrained_by_load[l],
                             outward_sign_by_load[l]);
          spread_over_ties(ties,
                           constrained_by_load[l],
                           outward_sign_by_load[l]);
          add_prescribed_dofs(load,
                              constrained_by_load[l],
                              layout,
                              grains,
                              initial_velocity,
                              taken);
        }
    });
    add_friction_dofs(constrained_by_load,
                      outward_sign_by_load,
                      taken,
                      layout,
                      grains,
                      initial_velocity);

    restored_dofs.clear();
    for (unsigned int l = 0; l < loads.size(); ++l)
      if (loads[l].plugin->kind() ==
          BoundaryLoads::BoundaryLoad::Kind::kinematic)
        for (unsigned int i = 0; i < loads[l].dofs.size(); ++i)
          if (!loads[l].dofs[i].frictional)
            restored_dofs.push_back({loads[l].dofs[i].offset, l, i});
    std::stable_sort(restored_dofs.begin(),
                     restored_dofs.end(),
                     [](const RestoredDof &a, const RestoredDof &b) {
                       return a.offset < b.offset;
                     });
  }

  void
  BoundaryConditions::check_boundary_ids(
    const dealii::Triangulation<3> &mesh) const
  {
    // Every named boundary id must exist somewhere in the mesh: a typo in an
    // id would otherwise leave a surface silently free.
    std::set<dealii::types::boundary_id> local_ids;
    for (const auto &cell : mesh.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            local_ids.insert(face->boundary_id());
    const auto mesh_ids = dealii::Utilities::MPI::compute_set_union(
      std::vector<dealii::types::boundary_id>(local_ids.begin(),
                                              local_ids.end()),
      mesh.get_communicator());
    std::string available;
    for (const auto id : mesh_ids)
      available += (available.empty() ? "" : ", ") + std::to_string(id);
    for (const auto &load : loads)
      for (const auto id : load.plugin->boundary_ids())
        require(std::find(mesh_ids.begin(), mesh_ids.end(), id) !=
                  mesh_ids.end(),
                "Boundary conditions/" + load.plugin->name +
                  "/Boundary ids: the "
                  "mesh has no boundary id " +
                  std::to_string(id) + " (it has " + available + ").");
  }

  void
  BoundaryConditions::collect_load_faces(ActiveLoad                 &load,
                                         const DofLayout            &layout,
                                         const ElasticGrainOperator &grains,
                                         ConstrainedNodes &constrained,
                                         OutwardSigns     &outward_sign)
  {
    const auto &g      = GaussPoints::both;
    auto       &plugin = *load.plugin;
    // (slot, node) -> index of the node's first dof in load.dofs
    std::map<NodeKey, unsigned int> node_index;
    // Kinematic loads look at the ghost cells' faces too: a node tied
    // to a ghost cell's node on the loaded boundary is prescribed.
    const bool kinematic =
      plugin.kind() == BoundaryLoads::BoundaryLoad::Kind::kinematic;
    const unsigned int n_slots =
      kinematic ? layout.n_slots() : layout.n_owned_slots();
    for (unsigned int s = 0; s < n_slots; ++s)
      {
        if (layout.is_padding(s))
          continue;
        const auto &cell = layout.cell(s);
        for (const unsigned int f : cell->face_indices())
          {
            if (!cell->at_boundary(f) ||
                plugin.boundary_ids().count(cell->face(f)->boundary_id()) == 0)
              continue;
            TrilinearGeometry::FaceVertices x;
            unsigned int                    vertex[4];
            for (unsigned int v = 0; v < 4; ++v)
              {
                vertex[v] =
                  dealii::GeometryInfo<3>::face_to_cell_vertices(f, v);
                x[v] = cell->vertex(vertex[v]);
              }
            const dealii::Tensor<1, 3> outward =
              cell->face(f)->center() - cell->center();
            const auto oriented = [&](dealii::Tensor<1, 3> n) {
              n /= n.norm();
              return n * outward < 0 ? -n : n;
            };

            if (plugin.kind() == BoundaryLoads::BoundaryLoad::Kind::kinematic)
              {
                const auto normal =
                  oriented(TrilinearGeometry::face_area_vector(x, 0.5, 0.5));
                const auto components = plugin.constrained_components(normal);
                for (unsigned int v = 0; v < 4; ++v)
                  {
                    auto &node = constrained[{s, vertex[v]}];
                    for (unsigned int c = 0; c < 3; ++c)
                      node[c] = node[c] || components[c];
                  }
                if (plugin.friction_coefficient() > 0)
                  {
                    // Friction splits a force into the normal component
                    // the load holds and the two it leaves free.
                    const unsigned int c =
                      components[0] ? 0 : (components[1] ? 1 : 2);
                    require(std::abs(normal[c]) > 1 - 1e-8,
                            "Boundary conditions/" + plugin.name +
                              "/Friction coefficient: the face at " +
                              point_text(cell->face(f)->center()) +
                              " is not normal to the prescribed "
                              "component; friction needs surfaces that "
                              "are planes normal to it.");
                    for (unsigned int v = 0; v < 4; ++v)
                      outward_sign[{s, vertex[v]}] = normal[c] > 0 ? 1. : -1.;
                  }
              }
            else
              {
                for (unsigned int v = 0; v < 4; ++v)
                  if (node_index.count({s, vertex[v]}) == 0)
                    {
                      node_index[{s, vertex[v]}] = load.dofs.size();
                      for (unsigned int c = 0; c < 3; ++c)
                        load.dofs.push_back(
                          LoadedDof{layout.offset(s, c, vertex[v]),
                                    c,
                                    cell->vertex(vertex[v]),
                                    grains.node_mass(s, vertex[v])});
                    }
                for (unsigned int q = 0; q < 4; ++q)
                  {
                    const double s_q = g[q & 1], t_q = g[q >> 1];
                    const auto   area =
                      TrilinearGeometry::face_area_vector(x, s_q, t_q);
                    TractionPoint point;
                    point.position = TrilinearGeometry::face_point(x, s_q, t_q);
                    point.outward_normal = oriented(area);
                    for (unsigned int v = 0; v < 4; ++v)
                      {
                        point.node[v] = node_index[{s, vertex[v]}];
                        point.weight[v] =
                          TrilinearGeometry::face_shape_value(v, s_q, t_q) *
                          0.25 * area.norm();
                      }
                    point.spatial_traction =
                      plugin.traction(point.position, point.outward_normal, 0.);
                    load.points.push_back(point);
                  }
              }
          }
      }
  }

  void
  BoundaryConditions::spread_over_ties(const GrainNodeTies &ties,
                                       ConstrainedNodes    &constrained,
                                       OutwardSigns        &outward_sign)
  {
    for (unsigned int g = 0; g < ties.n_groups(); ++g)
      {
        const auto [first, end] = ties.members(g);
        std::array<bool, 3> any = {{false, false, false}};
        for (const std::uint32_t *m = first; m != end; ++m)
          if (const auto found =
                constrained.find(GrainNodeTies::slot_and_node(*m));
              found != constrained.end())
            for (unsigned int c = 0; c < 3; ++c)
              any[c] = any[c] || found->second[c];
        if (any[0] || any[1] || any[2])
          for (const std::uint32_t *m = first; m != end; ++m)
            {
              auto &node = constrained[GrainNodeTies::slot_and_node(*m)];
              for (unsigned int c = 0; c < 3; ++c)
                node[c] = node[c] || any[c];
            }
        // A copy of a platen's node that has no face on it (its cell
        // touches the surface at an edge) takes the others' normal.
        double sign = 0;
        for (const std::uint32_t *m = first; m != end; ++m)
          if (const auto found =
                outward_sign.find(GrainNodeTies::slot_and_node(*m));
              found != outward_sign.end())
            sign = found->second;
        if (sign != 0)
          for (const std::uint32_t *m = first; m != end; ++m)
            outward_sign[GrainNodeTies::slot_and_node(*m)] = sign;
      }
  }

  void
  BoundaryConditions::add_prescribed_dofs(
    ActiveLoad                 &load,
    const ConstrainedNodes     &constrained,
    const DofLayout            &layout,
    const ElasticGrainOperator &grains,
    const AlignedDoubles       &initial_velocity,
    std::vector<bool>          &taken)
  {
    const auto &plugin = *load.plugin;
    for (const auto &[node, components] : constrained)
      for (unsigned int c = 0; c < 3; ++c)
        {
          if (layout.is_ghost(node.first))
            continue;
          const std::size_t offset = layout.offset(node.first, c, node.second);
          if (!components[c] || taken[offset])
            continue;
          taken[offset] = true;
          LoadedDof dof{offset,
                        c,
                        layout.cell(node.first)->vertex(node.second),
                        grains.node_mass(node.first, node.second)};
          dof.spatial_value     = load.held
                                    ? plugin.static_displacement(dof.position, c)
                                    : plugin.velocity(dof.position, c, 0.);
          dof.previous_velocity = initial_velocity[offset];
          load.dofs.push_back(dof);
        }
  }

  void
  BoundaryConditions::add_friction_dofs(
    const std::vector<ConstrainedNodes> &constrained_by_load,
    const std::vector<OutwardSigns>     &outward_sign_by_load,
    const std::vector<bool>             &taken,
    const DofLayout                     &layout,
    const ElasticGrainOperator          &grains,
    const AlignedDoubles                &initial_velocity)
  {
    // Friction acts on the free components of the nodes a load prescribes
    // in exactly one component (not on the edges where two of its planes
    // meet), once every load has taken its prescribed components.
    std::vector<bool> frictional(layout.vector_size(), false);
    for (std::size_t l = 0; l < loads.size(); ++l)
      {
        auto &load = loads[l];
        if (load.plugin->friction_coefficient() == 0)
          continue;
        std::map<std::size_t, unsigned int> index_of_offset;
        for (unsigned int i = 0; i < load.dofs.size(); ++i)
          index_of_offset[load.dofs[i].offset] = i;
        for (const auto &[node, components] : constrained_by_load[l])
          {
            if (layout.is_ghost(node.first) ||
                components[0] + components[1] + components[2] != 1)
              continue;
            const unsigned int normal =
              components[0] ? 0 : (components[1] ? 1 : 2);
            const auto found = index_of_offset.find(
              layout.offset(node.first, normal, node.second));
            const auto sign = outward_sign_by_load[l].find(node);
            if (found == index_of_offset.end() ||
                sign == outward_sign_by_load[l].end())
              continue;
            FrictionNode friction{found->second, {{0, 0}}, 0, sign->second};
            for (unsigned int c = 0; c < 3; ++c)
              {
                const std::size_t offset =
                  layout.offset(node.first, c, node.second);
                if (c == normal || taken[offset] || frictional[offset])
                  continue;
                frictional[offset] = true;
                LoadedDof dof{offset,
                              c,
                              layout.cell(node.first)->vertex(node.second),
                              grains.node_mass(node.first, node.second)};
                dof.frictional        = true;
                dof.previous_velocity = initial_velocity[offset];
                friction.tangential[friction.n_tangential++] = load.dofs.size();
                load.dofs.push_back(dof);
              }
            if (friction.n_tangential > 0)
              load.friction_nodes.push_back(friction);
          }
      }
  }

  std::vector<std::pair<std::size_t, double>>
  BoundaryConditions::held_displacements() const
  {
    // For a held kinematic load, spatial_value is the static displacement.
    std::vector<std::pair<std::size_t, double>> prescribed;
    for (const auto &load : loads)
      if (load.held &&
          load.plugin->kind() == BoundaryLoads::BoundaryLoad::Kind::kinematic)
        for (const auto &dof : load.dofs)
          if (!dof.frictional)
            prescribed.emplace_back(dof.offset, dof.spatial_value);
    return prescribed;
  }

  void
  BoundaryConditions::add_held_tractions(AlignedDoubles &force) const
  {
    for (const auto &load : loads)
      {
        if (!load.held ||
            load.plugin->kind() != BoundaryLoads::BoundaryLoad::Kind::traction)
          continue;
        std::vector<double> nodal(load.dofs.size(), 0.);
        for (const auto &point : load.points)
          for (unsigned int v = 0; v < 4; ++v)
            for (unsigned int c = 0; c < 3; ++c)
              nodal[point.node[v] + c] +=
                point.weight[v] * point.spatial_traction[c];
        for (std::size_t i = 0; i < nodal.size(); ++i)
          force[load.dofs[i].offset] += nodal[i];
      }
  }

  std::vector<dealii::Tensor<1, 3>>
  BoundaryConditions::held_reactions(const AlignedDoubles &force,
                                     MPI_Comm              communicator) const
  {
    std::vector<ExactSum> sums(3 * loads.size());
    for (std::size_t l = 0; l < loads.size(); ++l)
      if (loads[l].held && loads[l].plugin->kind() ==
                             BoundaryLoads::BoundaryLoad::Kind::kinematic)
        for (const auto &dof : loads[l].dofs)
          if (!dof.frictional)
            sums[3 * l + dof.component].add(-force[dof.offset]);
    const auto totals = sums_over_ranks(sums, communicator);
    std::vector<dealii::Tensor<1, 3>> reactions(loads.size());
    for (std::size_t l = 0; l < loads.size(); ++l)
      for (unsigned int c = 0; c < 3; ++c)
        reactions[l][c] = totals[3 * l + c];
    return reactions;
  }

  void
  BoundaryConditions::start_from(const AlignedDoubles &displacement)
  {
    for (auto &load : loads)
      for (auto &dof : load.dofs)
        dof.previous_displacement = displacement[dof.offset];
  }

  void
  BoundaryConditions::constrain_inverse_mass(AlignedDoubles &inverse_mass) const
  {
    for (const auto &load : loads)
      if (load.plugin->kind() == BoundaryLoads::BoundaryLoad::Kind::kinematic)
        for (const auto &dof : load.dofs)
          if (!dof.frictional)
            inverse_mass[dof.offset] = 0.;
  }

  void
  BoundaryConditions::add_tractions(const double time, AlignedDoubles &force)
  {
    for (auto &load : loads)
      {
        if (load.plugin->kind() != BoundaryLoads::BoundaryLoad::Kind::traction)
          continue;
        // A held traction keeps its static value, the spatial part at t = 0.
        const bool pointwise =
          !load.held && load.plugin->depends_on_time_pointwise();
        const double factor = load.held ? 1. : load.plugin->time_factor(time);
        for (auto &dof : load.dofs)
          dof.force = 0;
        for (const auto &point : load.points)
          {
            const dealii::Tensor<1, 3> t =
              factor * (pointwise ? load.plugin->traction(point.position,
                                                          point.outward_normal,
                                                          time)
                                  : point.spatial_traction);
            for (unsigned int v = 0; v < 4; ++v)
              for (unsigned int c = 0; c < 3; ++c)
                load.dofs[point.node[v] + c].force += point.weight[v] * t[c];
          }
        for (const auto &dof : load.dofs)
          force[dof.offset] += dof.force;
      }
  }

  void
  BoundaryConditions::advance(const double          half_step_time,
                              const double          velocity_time_step,
                              const AlignedDoubles &force,
                              const AlignedDoubles &displacement,
                              AlignedDoubles       &velocity)
  {
    for (auto &load : loads)
      {
        const bool kinematic =
          load.plugin->kind() == BoundaryLoads::BoundaryLoad::Kind::kinematic;
        const bool   pointwise = load.plugin->depends_on_time_pointwise();
        const double factor    = load.plugin->time_factor(half_step_time);
        for (auto &dof : load.dofs)
          {
            // Friction's force and work follow in apply_friction().
            if (dof.frictional)
              continue;
            if (kinematic)
              {
                // A held kinematic load keeps its nodes at the static
                // solution.
                const double v =
                  load.held
                    ? 0.
                    : factor * (pointwise
                                  ? load.plugin->velocity(dof.position,
                                                          dof.component,
                                                          half_step_time)
                                  : dof.spatial_value);
                velocity[dof.offset] = v;
                dof.velocity_before  = dof.previous_velocity;
                dof.force =
                  dof.mass * (v - dof.previous_velocity) / velocity_time_step -
                  force[dof.offset];
                dof.previous_velocity = v;
              }
            const double d = displacement[dof.offset];
            load.work.add((d - dof.previous_displacement) * 0.5 *
                          (dof.previous_force + dof.force));
            dof.previous_displacement = d;
            dof.previous_force        = dof.force;
          }
      }
  }

  bool
  BoundaryConditions::has_friction() const
  {
    for (const auto &load : loads)
      if (load.plugin->friction_coefficient() > 0)
        return true;
    return false;
  }

  void
  BoundaryConditions::apply_friction(const double          keep,
                                     const double          kick,
                                     const AlignedDoubles &inverse_mass,
                                     const GrainNodeTies  &ties,
                                     const AlignedDoubles &velocity,
                                     const AlignedDoubles &displacement,
                                     AlignedDoubles       &force,
                                     AlignedDoubles       &scratch)
  {
    // The normal pressure force of each copy, -R.n with R the reaction
    // advance() found; a tied node's is its group's sum.
    if (ties.active())
      {
        std::fill(scratch.begin(), scratch.end(), 0.);
        for (const auto &load : loads)
          for (const auto &node : load.friction_nodes)
            {
              const auto &normal     = load.dofs[node.normal];
              scratch[normal.offset] = -node.outward_sign * normal.force;
            }
        ties.sum_over_groups(scratch, GrainNodeTies::Components::all);
      }

    for (auto &load : loads)
      {
        const double coefficient = load.plugin->friction_coefficient();
        for (const auto &node : load.friction_nodes)
          {
            const auto  &normal = load.dofs[node.normal];
            const double pressure =
              std::max(0.,
                       ties.active() ? scratch[normal.offset]
                                     : -node.outward_sign * normal.force);
            const double limit = coefficient * pressure;
            // The force that holds the node at rest in the update.
            double sticking[2] = {0, 0};
            double squared     = 0;
            for (unsigned int t = 0; t < node.n_tangential; ++t)
              {
                const auto &dof = load.dofs[node.tangential[t]];
                sticking[t]     = -keep * velocity[dof.offset] /
                                (kick * inverse_mass[dof.offset]) -
                              force[dof.offset];
                squared += sticking[t] * sticking[t];
              }
            const double scale =
              squared > limit * limit ? limit / std::sqrt(squared) : 1.;
            for (unsigned int t = 0; t < node.n_tangential; ++t)
              {
                auto        &dof      = load.dofs[node.tangential[t]];
                const double friction = scale * sticking[t];
                force[dof.offset] += friction;
                // A tied copy carries its mass's share of the group's force.
                dof.force      = friction * dof.mass * inverse_mass[dof.offset];
                const double d = displacement[dof.offset];
                load.work.add((d - dof.previous_displacement) * 0.5 *
                              (dof.previous_force + dof.force));
                dof.previous_displacement = d;
                dof.previous_force        = dof.force;
              }
          }
      }
  }

  void
  BoundaryConditions::restore_prescribed(const double    time_step,
                                         AlignedDoubles &displacement,
                                         AlignedDoubles &velocity) const
  {
    restore(time_step,
            displacement,
            velocity,
            restored_dofs.begin(),
            restored_dofs.end());
  }

  void
  BoundaryConditions::restore_prescribed(const double       time_step,
                                         AlignedDoubles    &displacement,
                                         AlignedDoubles    &velocity,
                                         const unsigned int first_batch,
                                         const unsigned int end_batch) const
  {
    const auto by_offset = [](const RestoredDof &dof,
                              const std::size_t  offset) {
      return dof.offset < offset;
    };
    restore(time_step,
            displacement,
            velocity,
            std::lower_bound(restored_dofs.begin(),
                             restored_dofs.end(),
                             std::size_t(first_batch) *
                               DofLayout::dofs_per_batch,
                             by_offset),
            std::lower_bound(restored_dofs.begin(),
                             restored_dofs.end(),
                             std::size_t(end_batch) * DofLayout::dofs_per_batch,
                             by_offset));
  }

  void
  BoundaryConditions::restore(
    const double                                   time_step,
    AlignedDoubles                                &displacement,
    AlignedDoubles                                &velocity,
    const std::vector<RestoredDof>::const_iterator begin,
    const std::vector<RestoredDof>::const_iterator end) const
  {
    for (auto restored = begin; restored != end; ++restored)
      {
        const auto &dof = loads[restored->load].dofs[restored->dof];
        displacement[dof.offset] +=
          time_step * (dof.previous_velocity - velocity[dof.offset]);
        velocity[dof.offset] = dof.previous_velocity;
      }
  }

  void
  BoundaryConditions::prescribed_velocity_at_step(
    const bool      first_step,
    AlignedDoubles &velocity) const
  {
    for (const auto &load : loads)
      if (load.plugin->kind() == BoundaryLoads::BoundaryLoad::Kind::kinematic)
        for (const auto &dof : load.dofs)
          if (!dof.frictional)
            velocity[dof.offset] =
              first_step ? dof.velocity_before
                         : 0.5 * (dof.velocity_before + dof.previous_velocity);
  }

  ExactSum
  BoundaryConditions::local_external_work() const
  {
    ExactSum work;
    for (const auto &load : loads)
      work += load.work;
    return work;
  }

  std::vector<ExactSum>
  BoundaryConditions::local_work_by_load() const
  {
    std::vector<ExactSum> works;
    for (const auto &load : loads)
      works.push_back(load.work);
    return works;
  }

  std::vector<std::string>
  BoundaryConditions::load_names() const
  {
    std::vector<std::string> names;
    for (const auto &load : loads)
      names.push_back(load.plugin->name);
    return names;
  }

  std::vector<dealii::Tensor<1, 3>>
  BoundaryConditions::resultant_forces(MPI_Comm communicator) const
  {
    std::vector<ExactSum> sums(3 * loads.size());
    for (std::size_t l = 0; l < loads.size(); ++l)
      for (const auto &dof : loads[l].dofs)
        sums[3 * l + dof.component].add(dof.force);
    const auto totals = sums_over_ranks(sums, communicator);
    std::vector<dealii::Tensor<1, 3>> forces(loads.size());
    for (std::size_t l = 0; l < loads.size(); ++l)
      for (unsigned int c = 0; c < 3; ++c)
        forces[l][c] = totals[3 * l + c];
    return forces;
  }

  namespace
  {
    /** The slot and the (component, node) index of a layout offset. */
    std::pair<unsigned int, unsigned int>
    slot_and_dof(const std::size_t offset)
    {
      const std::size_t batch  = offset / DofLayout::dofs_per_batch;
      const std::size_t within = offset % DofLayout::dofs_per_batch;
      return {static_cast<unsigned int>(batch * simd_width +
                                        within % simd_width),
              static_cast<unsigned int>(within / simd_width)};
    }
  } // namespace

  std::vector<std::uint64_t>
  BoundaryConditions::loaded_cells(
    const ActiveLoad                    &load,
    const DofLayout                     &layout,
    std::map<unsigned int, std::size_t> &record_of_slot)
  {
    std::vector<std::uint64_t> keys;
    for (const auto &dof : load.dofs)
      {
        const unsigned int slot = slot_and_dof(dof.offset).first;
        if (record_of_slot.emplace(slot, record_of_slot.size()).second)
          keys.push_back(layout.cell_key(slot));
      }
    return keys;
  }

  void
  BoundaryConditions::serialize_dof(const CheckpointArchive &archive,
                                    double                  *saved,
                                    LoadedDof               &dof)
  {
    archive.transfer(saved[0], dof.previous_velocity);
    archive.transfer(saved[1], dof.velocity_before);
    archive.transfer(saved[2], dof.previous_displacement);
    archive.transfer(saved[3], dof.previous_force);
    archive.transfer(saved[4], dof.force);
  }

  void
  BoundaryConditions::serialize(CheckpointArchive &archive,
                                const DofLayout   &layout)
  {
    constexpr unsigned int width =
      DofLayout::dofs_per_cell * saved_values_per_dof;
    for (std::size_t i = 0; i < loads.size(); ++i)
      {
        auto &load = loads[i];
        // One record per loaded cell, saved_values_per_dof doubles per dof
        // of the cell; entries of dofs the load does not touch stay zero
        // and are not read back.
        std::map<unsigned int, std::size_t> record_of_slot;
        const auto keys = loaded_cells(load, layout, record_of_slot);
        std::vector<std::vector<std::size_t>> dofs_of_record(keys.size());
        for (std::size_t k = 0; k < load.dofs.size(); ++k)
          dofs_of_record[record_of_slot.at(
                           slot_and_dof(load.dofs[k].offset).first)]
            .push_back(k);
        archive.records("load_" + std::to_string(i),
                        keys,
                        width,
                        [&](const std::size_t record, double *saved) {
                          for (const std::size_t k : dofs_of_record[record])
                            {
                              auto &dof = load.dofs[k];
                              serialize_dof(archive,
                                            saved +
                                              slot_and_dof(dof.offset).second *
                                                saved_values_per_dof,
                                            dof);
                            }
                        });
        archive.rank_sums("load_work_" + std::to_string(i), load.work);
        archive.saved_state(*load.plugin, "load: " + load.plugin->name);
      }
  }

  std::vector<dealii::Tensor<1, 3>>
  BoundaryConditions::mean_displacements(const AlignedDoubles &displacement,
                                         MPI_Comm communicator) const
  {
    // Per load and component: the sums of m u and of m.
    std::vector<ExactSum> sums(6 * loads.size());
    for (std::size_t l = 0; l < loads.size(); ++l)
      for (const auto &dof : loads[l].dofs)
        {
          sums[6 * l + dof.component].add(dof.mass * displacement[dof.offset]);
          sums[6 * l + 3 + dof.component].add(dof.mass);
        }
    const auto totals = sums_over_ranks(sums, communicator);
    std::vector<dealii::Tensor<1, 3>> means(loads.size());
    for (std::size_t l = 0; l < loads.size(); ++l)
      for (unsigned int c = 0; c < 3; ++c)
        if (totals[6 * l + 3 + c] > 0)
          means[l][c] = totals[6 * l + c] / totals[6 * l + 3 + c];
    return means;
  }
} // namespace GrainFrac
