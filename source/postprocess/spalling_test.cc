#include <deal.II/base/geometry_info.h>
#include <deal.II/base/mpi.h>

#include <grainfrac/core/axis.h>
#include <grainfrac/core/error.h>
#include <grainfrac/core/exact_sum.h>
#include <grainfrac/postprocess/spalling_test.h>
#include <grainfrac/simulator/simulator_access.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace GrainFrac
{
  namespace Postprocessors
  {
    void
    SpallingTest::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Free end boundary id",
                        "1",
                        dealii::Patterns::Integer(0, 255),
                        "Boundary id of the free end of the bar; its "
                        "velocity counts positive outward.");
      prm.declare_entry("Axis",
                        "x",
                        dealii::Patterns::Selection("x|y|z"),
                        "The bar axis.");
      prm.declare_entry("Wave speed",
                        "0",
                        dealii::Patterns::Double(0),
                        "S_w, the speed of the longitudinal wave in the bar of "
                        "grains and interfaces (m/s), for f_td by pull-back; "
                        "for a slender bar with k_t = k E / h, "
                        "sqrt(E / (rho (1 + 1/k))). Required.");
      prm.declare_entry("Spall plane broken fraction",
                        "0.5",
                        dealii::Patterns::Double(0, 1),
                        "A cross-section of interfaces normal to the axis "
                        "counts as a spall plane once this share of its "
                        "area is broken (dimensionless, 0 < share <= 1).");
      prm.declare_entry("Number of reported spall planes",
                        "3",
                        dealii::Patterns::Integer(1, 100),
                        "How many spall planes get a column "
                        "spall_distance_<k> (the first k to form).");
    }

    void
    SpallingTest::parse_parameters(dealii::ParameterHandler &prm)
    {
      free_end_id = prm.get_integer("Free end boundary id");
      axis        = axis_index(prm.get("Axis"));
      wave_speed  = prm.get_double("Wave speed");
      require(wave_speed > 0,
              "Postprocess/" + name +
                "/Wave speed must be set to the "
                "speed of the bar wave (m/s).");
      spall_threshold = prm.get_double("Spall plane broken fraction");
      require(spall_threshold > 0,
              "Postprocess/" + name +
                "/Spall plane broken fraction must be "
                "positive.");
      n_reported_planes = prm.get_integer("Number of reported spall planes");
    }

    void
    SpallingTest::initialize(const SimulatorAccess &simulator)
    {
      // It keeps per-face data of the interface set as it is at the start.
      require_interfaces_from_the_start(simulator, name);
      density                      = simulator.materials().material(0).density;
      const auto           &layout = simulator.dof_layout();
      std::set<std::size_t> offsets;
      for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
        {
          if (layout.is_padding(s))
            continue;
          const auto &cell = layout.cell(s);
          for (const unsigned int f : cell->face_indices())
            if (cell->at_boundary(f) &&
                cell->face(f)->boundary_id() == free_end_id)
              {
                // Outward along the axis counts positive, whichever end
                // of the bar is free.
                outward_sign =
                  cell->face(f)->center()[axis] > cell->center()[axis] ? 1.
                                                                       : -1.;
                free_end_position = cell->face(f)->center()[axis];
                for (unsigned int v = 0; v < 4; ++v)
                  offsets.insert(layout.offset(
                    s,
                    axis,
                    dealii::GeometryInfo<3>::face_to_cell_vertices(f, v)));
              }
        }
      outward_sign =
        dealii::Utilities::MPI::min(outward_sign, simulator.communicator()) < 0
          ? -1.
          : 1.;
      free_end_offsets.assign(offsets.begin(), offsets.end());
      find_sections(simulator);
      require(dealii::Utilities::MPI::sum(free_end_offsets.size(),
                                          simulator.communicator()) > 0,
              "Postprocess/" + name +
                "/Free end boundary id: no boundary "
                "face has id " +
                std::to_string(free_end_id) + ".");
    }

    void
    SpallingTest::find_sections(const SimulatorAccess &simulator)
    {
      const MPI_Comm communicator = simulator.communicator();
      // The free end lies at the largest (outward +) or smallest coordinate.
      free_end_position =
        outward_sign > 0 ? dealii::Utilities::MPI::max(free_end_offsets.empty()
                                                         ? -1e300
                                                         : free_end_position,
                                                       communicator)
                         : dealii::Utilities::MPI::min(free_end_offsets.empty()
                                                         ? 1e300
                                                         : free_end_position,
                                                       communicator);

      const auto &interfaces = simulator.interfaces();
      // Laws without damage (linear elastic) never break a section.
      law_has_damage = simulator.interface_law().has_damage();
      std::vector<double> local_positions;
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          {
            if (interfaces.count_weight(b)[l] != 0 &&
                std::abs(interfaces.face_normal(b, l)[axis]) > 0.99)
              local_positions.push_back(interfaces.face_centre(b, l)[axis]);
          }
      // Every rank builds the same list of sections from all positions;
      // positions closer than a millionth of the bar length are one.
      std::vector<double> positions;
      for (const auto &part :
           dealii::Utilities::MPI::all_gather(communicator, local_positions))
        positions.insert(positions.end(), part.begin(), part.end());
      std::sort(positions.begin(), positions.end());
      const double tolerance = 1e-6 * mesh_extent(simulator)[axis];
      section_positions.clear();
      for (const double x : positions)
        if (section_positions.empty() ||
            x - section_positions.back() > tolerance)
          section_positions.push_back(x);

      face_section.assign(std::size_t(interfaces.n_batches()) * simd_width, -1);
      section_batches.assign(interfaces.n_batches(), false);
      std::vector<ExactSum> local_areas(section_positions.size());
      for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
        for (unsigned int l = 0; l < simd_width; ++l)
          {
            if (interfaces.count_weight(b)[l] == 0 ||
                std::abs(interfaces.face_normal(b, l)[axis]) <= 0.99)
              continue;
            const auto section =
              std::lower_bound(section_positions.begin(),
                               section_positions.end(),
                               interfaces.face_centre(b, l)[axis] - tolerance);
            const int index =
              static_cast<int>(section - section_positions.begin());
            face_section[std::size_t(b) * simd_width + l] = index;
            section_batches[b]                            = true;
            local_areas[index] += interfaces.face(b, l).carried_area;
          }
      section_areas = sums_over_ranks(local_areas, communicator);
      section_peak_traction.assign(section_positions.size(), 0.);
    }

    void
    SpallingTest::evaluate(const SimulatorAccess &simulator,
                           HistoryColumns        &columns)
    {
      const auto           &velocity = simulator.velocity();
      const auto           &mass     = simulator.mass();
      std::vector<ExactSum> local(2);
      for (const std::size_t offset : free_end_offsets)
        {
          local[0] += mass[offset] * velocity[offset];
          local[1] += mass[offset];
        }
      const auto   global = sums_over_ranks(local, simulator.communicator());
      const double free_surface = outward_sign * global[0] / global[1];
      // The pull-back is the lowest velocity after the current peak.
      if (free_surface > peak_velocity)
        peak_velocity = pullback_velocity = free_surface;
      pullback_velocity = std::min(pullback_velocity, free_surface);
      columns.emplace_back("free_surface_velocity", free_surface);
      columns.emplace_back("pullback_velocity_drop",
                           peak_velocity - pullback_velocity);
      columns.emplace_back("pullback_strength",
                           0.5 * density * wave_speed *
                             (peak_velocity - pullback_velocity));

      // Broken area per section, point by point (an integration point's
      // share of its face), not counting initial cracks; then the new spall
      // planes in the order they form, those of one interval from the free
      // end inward.
      const auto broken =
        broken_area_by_group(simulator, face_section, section_positions.size());

      // The local strength: the mean normal traction over each section's
      // interfaces (tension positive), whose peak over the history rows is
      // what the section carried before it broke.
      const auto forces = law_has_damage
                            ? simulator.interface_normal_forces(section_batches)
                            : AlignedDoubles();
      // Collective: the ranks decide together whether to sum (a rank
      // without interfaces has no forces either); a law that reports no
      // tractions anywhere leaves the local strength at 0.
      const bool has_sections = std::any_of(face_section.begin(),
                                            face_section.end(),
                                            [](int k) { return k >= 0; });
      const bool reported =
        dealii::Utilities::MPI::max(forces.empty() ? 0 : 1,
                                    simulator.communicator()) > 0;
      require(!reported ||
                dealii::Utilities::MPI::max(forces.empty() && has_sections ? 1
                                                                           : 0,
                                            simulator.communicator()) == 0,
              "Postprocess/" + name +
                ": the interface law reports tractions on some ranks only.");
      if (reported)
        {
          // Face by face, exactly: the same sums on any partition.
          std::vector<ExactSum> local_force(section_positions.size());
          for (std::size_t i = 0; i < face_section.size(); ++i)
            if (face_section[i] >= 0)
              local_force[face_section[i]] += forces[i];
          const auto force =
            sums_over_ranks(local_force, simulator.communicator());
          for (unsigned int k = 0; k < section_positions.size(); ++k)
            section_peak_traction[k] =
              std::max(section_peak_traction[k], force[k] / section_areas[k]);
        }
      std::vector<unsigned int> new_planes;
      for (unsigned int k = 0; k < section_positions.size(); ++k)
        if (broken[k] >= spall_threshold * section_areas[k] &&
            std::find(spall_planes.begin(), spall_planes.end(), k) ==
              spall_planes.end())
          new_planes.push_back(k);
      const auto distance = [&](const unsigned int k) {
        return std::abs(free_end_position - section_positions[k]);
      };
      std::sort(new_planes.begin(),
                new_planes.end(),
                [&](const unsigned int a, const unsigned int b) {
                  return distance(a) < distance(b);
                });
      spall_planes.insert(spall_planes.end(),
                          new_planes.begin(),
                          new_planes.end());
      columns.emplace_back("spall_planes", double(spall_planes.size()));
      columns.emplace_back("spall_plane_peak_traction",
                           spall_planes.empty()
                             ? 0.
                             : section_peak_traction[spall_planes.front()]);
      for (unsigned int k = 0; k < n_reported_planes; ++k)
        columns.emplace_back("spall_distance_" + std::to_string(k + 1),
                             k < spall_planes.size() ? distance(spall_planes[k])
                                                     : 0.);
    }

    void
    SpallingTest::save_state(SavedState &state) const
    {
      state["peak_velocity"]     = exact_text(peak_velocity);
      state["pullback_velocity"] = exact_text(pullback_velocity);
      std::vector<double> planes(spall_planes.begin(), spall_planes.end());
      state["spall_planes"]          = exact_text(planes);
      state["section_peak_traction"] = exact_text(section_peak_traction);
    }

    void
    SpallingTest::load_state(const SavedState &state)
    {
      peak_velocity =
        exact_value(saved_entry(state, "peak_velocity"), "peak_velocity");
      pullback_velocity = exact_value(saved_entry(state, "pullback_velocity"),
                                      "pullback_velocity");
      spall_planes.clear();
      for (const double plane :
           exact_values(saved_entry(state, "spall_planes"), "spall_planes"))
        spall_planes.push_back(static_cast<unsigned int>(plane));
      const auto peaks =
        exact_values(saved_entry(state, "section_peak_traction"),
                     "section_peak_traction");
      require(peaks.size() == section_peak_traction.size(),
              "The checkpoint's spalling test has " +
                std::to_string(peaks.size()) + " sections, the bar " +
                std::to_string(section_peak_traction.size()) + ".");
      section_peak_traction = peaks;
    }

    bool
    SpallingTest::needs_interface_normal_forces() const
    {
      return true;
    }

    SummaryKind
    SpallingTest::summary_kind(const std::string &column) const
    {
      // The pull-back drop restarts at every new velocity peak: its largest
      // value is the pull-back of the test. Planes, distances and the first
      // plane's peak traction are final once the first plane forms.
      return column == "free_surface_velocity" ||
                 column == "pullback_velocity_drop" ||
                 column == "pullback_strength"
               ? SummaryKind::maximum
               : SummaryKind::final;
    }
  } // namespace Postprocessors
} // namespace GrainFrac

GRAINFRAC_REGISTER_POSTPROCESSOR(
  GrainFrac::Postprocessors::SpallingTest,
  "spalling test",
  "Spalling bar: free_surface_velocity (m/s, mass-weighted mean along the "
  "axis over the free end), pullback_velocity_drop (m/s, the peak less the "
  "lowest value since) and pullback_strength = 1/2 rho S_w times that drop "
  "(Pa), the dynamic tensile strength by pull-back; spall_planes, the number "
  "of cross-sections normal to the axis with at least the given share of "
  "their area broken, and spall_distance_<k> (m), the distance from the free "
  "end of the k-th plane to form (0 until it does); "
  "spall_plane_peak_traction (Pa), the local strength: the largest mean "
  "normal traction the interfaces of the first spall plane carried, over "
  "the history rows (Output/History interval sets how closely the peak is "
  "caught).")
