// Unit tests of the interface laws: the mixed-mode cohesive law, interface
// types, batches against single points, Weibull strengths, and a third law
// written on DamageLaw.

#include "unit_testing.h"

namespace
{
  using namespace GrainFrac;
  using namespace GrainFrac::UnitTesting;

  /**
   * Two grains, one interface, driven through the real face loop: the plus
   * grain is moved rigidly by a jump history, and the traction is read back
   * from the nodal forces, T = -sum F_plus / A. Checks the single-interface
   * facts of the mixed-mode law.
   */
  GRAINFRAC_UNIT_TEST(cohesive_law)
  {
    const double E = 50e9, h = 0.01; // Assembly's grains: E = 50 GPa, nu = 0.2
    Assembly     assembly(false, {2, 1, 1}, dealii::Point<3>(2 * h, h, h));
    dealii::ParameterHandler prm;
    InterfaceSet             interfaces;
    cohesive_interfaces(assembly, prm, interfaces);
    check(interfaces.n_faces() == 1, "two grains share one interface");
    const auto &face   = interfaces.face(0, 0);
    const auto &layout = assembly.layout;

    const double t_c = 10e6, c_c = 30e6, G_I = 50, G_II = 250;
    const double tan_phi = std::tan(35 * dealii::numbers::PI / 180);
    const double k_t = 20 * E / h, k_s = 20 * (E / 2.4) / h, area = face.area;
    check(std::abs(interfaces.stiffness(0, 0)[0] - k_t) < 1e-6 * k_t &&
            std::abs(interfaces.stiffness(0, 1)[0] - k_s) < 1e-6 * k_s,
          "k_t = 20 E / h and k_s = 20 mu / h");

    // A fresh law, then the traction at each jump of a history.
    InterfaceLaws::MixedModeCohesiveLaw law;
    const auto                          restart = [&]() {
      law = InterfaceLaws::MixedModeCohesiveLaw();
      law.parse_parameters(prm);
      law.initialize(interfaces);
    };
    const auto traction_at = [&](const dealii::Tensor<1, 3> &jump) {
      AlignedDoubles u = layout.make_vector(), force = layout.make_vector();
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int n = 0; n < 8; ++n)
          u[layout.offset(face.plus_slot, c, n)] = jump[c];
      law.add_all_forces(interfaces, u, force);
      dealii::Tensor<1, 3> t;
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int n = 0; n < 8; ++n)
          t[c] -= force[layout.offset(face.plus_slot, c, n)] / area;
      return t;
    };
    const auto energy = [&](const std::string &name) {
      return law.energies(interfaces, layout.make_vector()).at(name).value();
    };
    const auto close =
      [](const double a, const double b, const double tolerance) {
        return std::abs(a - b) <= tolerance * std::max(std::abs(b), 1e-300);
      };
    const dealii::Tensor<1, 3> n = interfaces.face_normal(0, 0);
    dealii::Tensor<1, 3>       tangent({0., 1., 0.});
    tangent -= (tangent * n) * n;
    tangent /= tangent.norm();

    // Jumps 0 < s_1 < ... up to @p last in @p steps equal increments, with
    // the kinks of the traction-separation curve added: the law books the
    // trapezoidal work of each increment, exact on the linear pieces.
    const auto path = [](const double               last,
                         const unsigned int         steps,
                         const std::vector<double> &kinks) {
      std::vector<double> jumps(kinks);
      for (unsigned int i = 1; i <= steps; ++i)
        jumps.push_back(last * i / steps);
      std::sort(jumps.begin(), jumps.end());
      return jumps;
    };

    // Pure opening.
    restart();
    const double       delta_ct = t_c / k_t, delta_ut = 2 * G_I / t_c;
    const double       peak = traction_at(delta_ct * n) * n;
    double             work = 0, previous_t = 0, previous_s = 0;
    bool               monotone_damage = true;
    double             previous_damage = 0;
    const unsigned int steps           = 4000;
    restart();
    for (const double s : path(1.2 * delta_ut, steps, {delta_ct, delta_ut}))
      {
        const double t = traction_at(s * n) * n;
        work += 0.5 * (t + previous_t) * (s - previous_s);
        previous_t = t;
        previous_s = s;
        const double D =
          law.state(0, 0, InterfaceLaws::MixedModeCohesiveLaw::damage, 0);
        monotone_damage = monotone_damage && D >= previous_damage;
        previous_damage = D;
      }
    check(close(peak, t_c, 1e-9),
          "pure opening: the traction peaks at t_c at delta_ct");
    check(close(energy("fracture_dissipation_tension"), G_I * area, 1e-6),
          "pure opening dissipates G_I (law's account)");
    check(close(work, G_I, 1e-3),
          "the work of the traction-separation curve is G_I");
    check(monotone_damage, "damage never decreases while opening");

    restart();
    const double near_end = 0.999 * delta_ut;
    check(close(traction_at(near_end * n) * n,
                t_c * (delta_ut - near_end) / (delta_ut - delta_ct),
                1e-6),
          "pure opening: linear softening to zero at delta_ut = 2 G_I / t_c");

    // Unloading is secant and does not change the damage.
    restart();
    const double s1 = 0.3 * delta_ut;
    traction_at(s1 * n);
    const double D1 =
      law.state(0, 0, InterfaceLaws::MixedModeCohesiveLaw::damage, 0);
    const double t_half = traction_at(0.5 * s1 * n) * n;
    check(D1 > 0 && D1 < 1 && close(t_half, (1 - D1) * k_t * 0.5 * s1, 1e-9) &&
            law.state(0, 0, InterfaceLaws::MixedModeCohesiveLaw::damage, 0) ==
              D1,
          "unloading follows the secant (1 - D) k_t and keeps D");

    // Compression never damages.
    restart();
    const dealii::Tensor<1, 3> squeezed = traction_at(-50 * delta_ct * n);
    check(law.state(0, 0, InterfaceLaws::MixedModeCohesiveLaw::damage, 0) ==
              0 &&
            close(squeezed * n, -k_t * 50 * delta_ct, 1e-12),
          "compression: penalty contact, no damage");

    // Pure shear under a normal stress.
    restart();
    const double sigma_n = 20e6, closing = sigma_n / k_t;
    const double tau_max = c_c + sigma_n * tan_phi;
    const double delta_c = tau_max / k_s, delta_us = 2 * G_II / tau_max;
    double       shear_peak = 0, shear_work = 0;
    previous_t = previous_s = 0;
    for (unsigned int i = 1; i <= steps; ++i)
      {
        const double s = 1.5 * delta_us * i / steps;
        const double t = traction_at(-closing * n + s * tangent) * tangent;
        shear_peak     = std::max(shear_peak, t);
        if (s <= delta_us)
          shear_work += 0.5 * (t + previous_t) * (s - previous_s);
        previous_t = t;
        previous_s = s;
      }
    const double at_peak = [&]() {
      restart();
      return traction_at(-closing * n + delta_c * tangent) * tangent;
    }();
    check(close(at_peak, tau_max, 1e-9) && shear_peak <= tau_max * (1 + 1e-9),
          "shear under sigma_n peaks at c_c + sigma_n tan(phi_c)");
    check(close(shear_work, G_II, 1e-3),
          "the work of the shear traction-separation curve is G_II");
    restart();
    for (const double s : path(1.5 * delta_us, steps, {delta_c, delta_us}))
      traction_at(-closing * n + s * tangent);
    check(close(energy("fracture_dissipation_shear"), G_II * area, 1e-6),
          "pure shear dissipates G_II (law's account)");
    check(law.state(
            0, 0, InterfaceLaws::MixedModeCohesiveLaw::failure_mode, 0) == 2,
          "the failed point is classified as a shear crack");
    const double sliding =
      traction_at(-closing * n + 2 * delta_us * tangent) * tangent;
    check(close(sliding, tan_phi * sigma_n, 1e-9),
          "after failure the shear traction is tan(phi_r) sigma_n");
    check(energy("friction_dissipation") > 0, "sliding dissipates by friction");
  }

  /**
   * Interface types chosen by the materials of the two grains: three grains
   * in a row with materials 0, 0, 1 and a weaker type for the pair 0-1. An
   * opening of 1.5 times the critical separation of the weak type damages
   * the 0-1 interface and leaves the 0-0 one intact, and the 0-1 interface
   * peaks at its own tensile strength.
   */
  GRAINFRAC_UNIT_TEST(interface_types)
  {
    const double h = 0.01;
    Assembly     assembly(false, {3, 1, 1}, dealii::Point<3>(3 * h, h, h));
    for (const auto &cell : assembly.mesh.active_cell_iterators())
      cell->set_material_id(cell->center()[0] > 2 * h ? 1 : 0);
    dealii::ParameterHandler prm;
    InterfaceSet             interfaces;
    cohesive_interfaces(assembly, prm, interfaces);
    prm.set("Tensile strength", "10e6, 4e6");
    prm.set("Interface types", "1-0: 1");
    reinit_interfaces(assembly, prm, interfaces);
    check(interfaces.n_faces() == 2, "three grains in a row share two faces");

    const auto  &layout      = assembly.layout;
    const double k_t         = interfaces.stiffness(0, 0)[0];
    const auto   open_beyond = [&](InterfaceLaws::MixedModeCohesiveLaw &law,
                                 const double                         x,
                                 const double                         jump) {
      AlignedDoubles u = layout.make_vector(), force = layout.make_vector();
      for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
        if (!layout.is_padding(s) && layout.cell(s)->center()[0] > x)
          for (unsigned int n = 0; n < 8; ++n)
            u[layout.offset(s, 0, n)] = jump;
      law.add_all_forces(interfaces, u, force);
      double pulled = 0; // force on the moved part, opposing the opening
      for (unsigned int s = 0; s < layout.n_owned_slots(); ++s)
        if (!layout.is_padding(s) && layout.cell(s)->center()[0] > x)
          for (unsigned int n = 0; n < 8; ++n)
            pulled -= force[layout.offset(s, 0, n)];
      return pulled / (h * h);
    };
    unsigned int weak_lane = 0, strong_lane = 0;
    for (unsigned int l = 0; l < 2; ++l)
      (interfaces.face(0, l).plus_material !=
           interfaces.face(0, l).minus_material
         ? weak_lane
         : strong_lane) = l;

    for (const double x : {h, 2 * h})
      {
        InterfaceLaws::MixedModeCohesiveLaw law;
        law.parse_parameters(prm);
        law.initialize(interfaces);
        const bool weak = x > 1.5 * h;
        check(interfaces.properties().type(0, weak ? weak_lane : strong_lane) ==
                (weak ? 1u : 0u),
              std::string("the ") + (weak ? "0-1" : "0-0") +
                " interface has type " + (weak ? "1" : "0"));
        // The largest traction on a path to 1.5 delta_c of the weak type,
        // through delta_c itself: 4 MPa for the weak type, 6 MPa (still
        // elastic) for the strong one.
        double peak = 0;
        for (unsigned int i = 1; i <= 30; ++i)
          peak = std::max(peak, open_beyond(law, x, 0.05 * i * 4e6 / k_t));
        const double expected = weak ? 4e6 : 1.5 * 4e6;
        check(std::abs(peak - expected) < 1e-9 * expected,
              std::string("the ") + (weak ? "0-1" : "0-0") +
                " interface peaks at " + std::to_string(peak) + " Pa (" +
                (weak ? "its own t_c = 4 MPa" : "elastic, t_c = 10 MPa") + ")");
        const double D = law.state(0,
                                   0,
                                   InterfaceLaws::MixedModeCohesiveLaw::damage,
                                   weak ? weak_lane : strong_lane);
        check(weak ? D > 0 : D == 0,
              std::string("1.5 delta_c of the weak type ") +
                (weak
                   ? "damages the 0-1 interface (D = " + std::to_string(D) + ")"
                   : "leaves the 0-0 interface intact"));
      }

    prm.set("Interface types", "0-1: 2");
    bool refused = false;
    try
      {
        reinit_interfaces(assembly, prm, interfaces);
        InterfaceLaws::MixedModeCohesiveLaw law;
        law.parse_parameters(prm);
        law.initialize(interfaces);
      }
    catch (const InputError &error)
      {
        refused =
          std::string(error.what()).find("names type 2") != std::string::npos;
      }
    check(refused, "a pair mapped to an undefined type is refused by name");
  }

  /**
   * The batched law (elastic fast path and the whole law on a batch) and
   * the scalar evaluate_point() are one law: over a random displacement
   * history that damages, breaks and closes interfaces, with Weibull
   * strengths and two interface types, the state of every point (kappa, D,
   * failure mode, slip) and the dissipated energies agree to 1e-12.
   */
  GRAINFRAC_UNIT_TEST(batch_versus_point)
  {
    using Law = InterfaceLaws::MixedModeCohesiveLaw;
    Assembly assembly(true, {6, 4, 4}, dealii::Point<3>(0.006, 0.004, 0.004));
    for (const auto &cell : assembly.mesh.active_cell_iterators())
      cell->set_material_id(cell->center()[0] > 0.003 ? 1 : 0);
    dealii::ParameterHandler prm;
    InterfaceSet             interfaces;
    cohesive_interfaces(assembly, prm, interfaces);
    prm.set("Tensile strength", "10e6, 6e6");
    prm.set("Interface types", "0-1: 1");
    prm.enter_subsection("Weibull");
    prm.set("Homogeneity index", "2");
    prm.set("Draw per", "point");
    prm.leave_subsection();
    reinit_interfaces(assembly, prm, interfaces);
    Law law;
    law.parse_parameters(prm);
    law.initialize(interfaces);

    constexpr unsigned int W = simd_width, P = InterfaceSet::points_per_face;
    std::vector<double>    point_state(std::size_t(interfaces.n_batches()) * P *
                                      W * Law::n_state_variables,
                                    0.);
    double                 point_dissipation[3] = {0, 0, 0};
    const double           k_t                  = interfaces.stiffness(0, 0)[0];
    const double           onset                = 10e6 / k_t;
    const double           final_separation     = 2 * 50 / 10e6;
    double                 worst                = 0;
    unsigned int           damaged = 0, broken = 0, early_damaged = 0;
    AlignedDoubles         force = assembly.layout.make_vector();
    for (unsigned int step = 0; step < 40; ++step)
      {
        // Elastic and just beyond the onset for 20 steps (the elastic path
        // and the first inelastic steps after it), then growing to 0.08
        // times the final separation; squeezed every fifth step.
        const double amplitude =
          (step < 20 ? onset * 0.005 * step
                     : final_separation * 0.004 * (step - 19)) *
          (step % 5 == 4 ? -1 : 1);
        // Each grain moves by its own rigid translation, so the jumps vary
        // from face to face and point to point (through the distortion).
        AlignedDoubles u = assembly.layout.make_vector();
        for (unsigned int s = 0; s < assembly.layout.n_owned_slots(); ++s)
          if (!assembly.layout.is_padding(s))
            for (unsigned int n = 0; n < 8; ++n)
              {
                const auto x      = assembly.layout.cell(s)->vertex(n);
                const auto centre = assembly.layout.cell(s)->center();
                for (unsigned int c = 0; c < 3; ++c)
                  u[assembly.layout.offset(s, c, n)] =
                    amplitude *
                    std::sin(3e3 * (c + 1) * centre[0] + 5e3 * centre[1] +
                             2e3 * (c + 2) * centre[2] + 1e2 * x[0] + step);
              }
        // What postprocessors see: the tractions the law would give at u,
        // without advancing it, for the batches they ask for; then the
        // step at u gives them on every point it takes past the elastic
        // path (whose traction it records), bit for bit.
        std::vector<double> tractions, selected_tractions;
        if (step == 30)
          {
            tractions = law.point_tractions(interfaces, u, {});
            std::vector<bool> even_batches(interfaces.n_batches());
            for (unsigned int b = 0; b < interfaces.n_batches(); b += 2)
              even_batches[b] = true;
            selected_tractions =
              law.point_tractions(interfaces, u, even_batches);
            bool selection_exact =
              selected_tractions.size() == tractions.size();
            for (std::size_t i = 0; selection_exact && i < tractions.size();
                 ++i)
              selection_exact =
                selected_tractions[i] ==
                (even_batches[i / (P * W * 3)] ? tractions[i] : 0.);
            check(selection_exact,
                  "point_tractions() of the selected batches are those of "
                  "all batches, the others zero");
          }
        if (step == 30)
          law.record_energies_of_next_step();
        law.add_all_forces(interfaces, u, force);
        if (step == 30)
          {
            // The energies the step integrated in its face pass are
            // energies() at u, bit for bit (history rows use them).
            const auto recorded = law.recorded_energies();
            const auto direct   = law.energies(interfaces, u);
            bool       same     = recorded.size() == direct.size();
            for (const auto &[name, sum] : direct)
              same = same && recorded.count(name) > 0 &&
                     recorded.at(name).value() == sum.value();
            check(same && direct.at("interface_energy").value() > 0,
                  "the step's recorded energies are energies() at its "
                  "displacement, bit for bit");
          }
        if (step == 30)
          {
            unsigned int inelastic = 0;
            bool         same      = true;
            for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
              for (unsigned int q = 0; q < P; ++q)
                for (unsigned int l = 0; l < W; ++l)
                  if (interfaces.count_weight(b)[l] > 0 &&
                      law.state(b, q, Law::damage, l) > 0)
                    {
                      ++inelastic;
                      for (unsigned int c = 0; c < 3; ++c)
                        same =
                          same &&
                          law.state(b, q, Law::previous_traction_x + c, l) ==
                            tractions[((std::size_t(b) * P + q) * W + l) * 3 +
                                      c];
                    }
            check(inelastic > 0 && same,
                  "point_tractions() at u are the tractions the step at u "
                  "gives, bit for bit, on its " +
                    std::to_string(inelastic) + " damaged points");
          }
        InterfaceKernel::visit_points(
          interfaces,
          u,
          [&](const unsigned int                      b,
              const unsigned int                      q,
              const InterfaceKernel::PointKinematics &point) {
            for (unsigned int l = 0; l < W; ++l)
              {
                if (interfaces.count_weight(b)[l] == 0)
                  continue;
                const auto input = law.point_input(b, q, l, point);
                double    *state =
                  point_state.data() +
                  ((std::size_t(b) * P + q) * W + l) * Law::n_state_variables;
                double     traction[3];
                const auto dissipated =
                  law.evaluate_point(input, state, 1, traction);
                const double area = interfaces.jxw(b, q)[l];
                point_dissipation[0] += dissipated.tension * area;
                point_dissipation[1] += dissipated.shear * area;
                point_dissipation[2] += dissipated.friction * area;
                // kappa, D, mode, slip (3), and the last stored energy.
                const double energy_scale = 0.5 * k_t * onset * onset;
                const std::pair<unsigned int, double> compared[] = {
                  {Law::kappa, onset},
                  {Law::damage, 1},
                  {Law::failure_mode, 1},
                  {Law::slip_x, onset},
                  {Law::slip_y, onset},
                  {Law::slip_z, onset},
                  {Law::previous_stored_energy, energy_scale}};
                for (const auto &[variable, scale] : compared)
                  // The elastic path keeps only kappa and the jump of an
                  // intact point; its stored energy follows from the jump.
                  if (variable != Law::previous_stored_energy ||
                      state[Law::damage] > 0)
                    worst =
                      std::max(worst,
                               std::abs(law.state(b, q, variable, l) -
                                        state[variable]) /
                                 std::max(scale, std::abs(state[variable])));
                if (step == 19)
                  early_damaged += state[Law::damage] > 0;
                if (step == 39)
                  {
                    damaged += state[Law::damage] > 0;
                    broken += state[Law::damage] >= 1;
                  }
              }
          });
      }
    std::map<std::string, double> energies;
    for (const auto &[name, sum] : law.energies(interfaces, force))
      energies[name] = sum.value();
    const double dissipation_scale =
      std::abs(energies.at("fracture_dissipation_tension")) +
      std::abs(energies.at("fracture_dissipation_shear")) +
      std::abs(energies.at("friction_dissipation"));
    const double dissipation_difference =
      std::abs(energies.at("fracture_dissipation_tension") -
               point_dissipation[0]) +
      std::abs(energies.at("fracture_dissipation_shear") -
               point_dissipation[1]) +
      std::abs(energies.at("friction_dissipation") - point_dissipation[2]);
    check(early_damaged > 0 && early_damaged < damaged / 2 && broken > 20,
          "the history damages " + std::to_string(early_damaged) +
            " points in its first 20 steps, " + std::to_string(damaged) +
            " in all, and breaks " + std::to_string(broken));
    check(worst < 1e-12,
          "batched and point law have the same state (largest difference " +
            to_text(worst) + ")");
    check(dissipation_difference < 1e-12 * dissipation_scale,
          "and dissipate the same energy (" + to_text(dissipation_scale) +
            " J)");
  }

  /**
   * The linear law's energies recorded by a step (the face pass with the
   * energy densities) are energies() at its displacement and its forces
   * those of a step without the record, bit for bit; a step asked for no
   * record leaves none.
   */
  GRAINFRAC_UNIT_TEST(step_energies)
  {
    Assembly     assembly(true);
    InterfaceSet interfaces;
    default_interfaces(assembly, interfaces);
    InterfaceLaws::LinearElasticLaw law;
    law.initialize(interfaces);
    // Every node of every cell on its own, so that the faces open, close
    // and slide.
    AlignedDoubles u = assembly.layout.make_vector();
    for (unsigned int s = 0; s < assembly.layout.n_owned_slots(); ++s)
      if (!assembly.layout.is_padding(s))
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int n = 0; n < 8; ++n)
            u[assembly.layout.offset(s, c, n)] =
              1e-6 * std::sin(1.3 * s + 0.7 * c + 0.37 * n);
    AlignedDoubles plain       = assembly.layout.make_vector(),
                   with_record = assembly.layout.make_vector();
    law.add_all_forces(interfaces, u, plain);
    check(law.recorded_energies().empty(), "no record unless asked for");
    law.record_energies_of_next_step();
    law.add_all_forces(interfaces, u, with_record);
    const auto recorded = law.recorded_energies();
    const auto direct   = law.energies(interfaces, u);
    check(with_record == plain, "recording changes no force");
    check(recorded.size() == 1 &&
            recorded.at("interface_energy").value() ==
              direct.at("interface_energy").value() &&
            direct.at("interface_energy").value() > 0,
          "the recorded interface energy is energies()'s, bit for bit");
    law.add_all_forces(interfaces, u, plain);
    check(law.recorded_energies().empty(),
          "the next step without a request keeps no record");
  }

  /**
   * The Weibull strength field over 13,480 interfaces passes a
   * Kolmogorov-Smirnov test against the target distribution at the 1 %
   * level, in both conventions.
   */
  GRAINFRAC_UNIT_TEST(weibull_field)
  {
    Assembly assembly(false, {24, 20, 10}, dealii::Point<3>(0.024, 0.02, 0.01));
    dealii::ParameterHandler prm;
    InterfaceSet             interfaces;
    cohesive_interfaces(assembly, prm, interfaces);
    check(interfaces.n_faces() >= 10000,
          "the field has " + std::to_string(interfaces.n_faces()) +
            " interfaces");

    const double lambda = 3;
    for (const std::string convention : {"scale", "mean"})
      {
        prm.enter_subsection("Weibull");
        prm.set("Homogeneity index", "3");
        prm.set("Seed", "7");
        prm.set("Convention", convention);
        prm.leave_subsection();
        reinit_interfaces(assembly, prm, interfaces);
        const auto         &properties = interfaces.properties();
        std::vector<double> factors;
        bool                same_on_all_points = true;
        for (unsigned int b = 0; b < interfaces.n_batches(); ++b)
          for (unsigned int l = 0; l < simd_width; ++l)
            if (interfaces.face(b, l).area > 0)
              {
                factors.push_back(properties.strength_factor(b, 0, l));
                for (unsigned int q = 1; q < 4; ++q)
                  same_on_all_points =
                    same_on_all_points &&
                    properties.strength_factor(b, q, l) == factors.back();
              }
        std::sort(factors.begin(), factors.end());
        const double n = factors.size();
        const double scale =
          convention == "mean" ? std::tgamma(1 + 1 / lambda) : 1.;
        double ks = 0;
        for (std::size_t i = 0; i < factors.size(); ++i)
          {
            const double F =
              1 - std::exp(-std::pow(factors[i] * scale, lambda));
            ks = std::max({ks, std::abs(F - i / n), std::abs(F - (i + 1) / n)});
          }
        const double critical = 1.628 / std::sqrt(n);
        check(ks < critical,
              convention +
                " convention: Kolmogorov-Smirnov D = " + std::to_string(ks) +
                " below the 1 % value " + std::to_string(critical));
        double mean = 0;
        for (const double f : factors)
          mean += f / n;
        const double expected_mean =
          convention == "mean" ? 1. : std::tgamma(1 + 1 / lambda);
        check(std::abs(mean - expected_mean) < 0.01,
              convention + " convention: mean factor " + std::to_string(mean) +
                " (expected " + std::to_string(expected_mean) + ")");
        check(same_on_all_points, "one strength per interface by default");
      }
  }

  /**
   * A third law on DamageLaw, written here in a few dozen lines as a user
   * would: linear softening in opening from t_c to zero over the energy G
   * (D from the largest opening kappa), shear k_s (1 - D), penalty contact,
   * and its dissipation booked as the work of the traction over the jump
   * increment less the change of stored energy. Everything else (state,
   * initial cracks, statistics, output, checkpoints, totals) is the base's.
   */
  class LinearSofteningLaw
      : public InterfaceLaws::LawWithKernel<LinearSofteningLaw,
                                            InterfaceLaws::DamageLaw>
  {
  public:
    static constexpr double strength = 2e6; // t_c (Pa)
    static constexpr double energy   = 20;  // G (J/m^2)

    enum : unsigned int
    {
      kappa = first_law_variable,
      last_jump_x,
      n_variables = last_jump_x + 3
    };

    LinearSofteningLaw()
        : LawWithKernel(n_variables, {"fracture_dissipation"})
    {
    }

    static void
    declare_parameters(dealii::ParameterHandler &)
    {
    }

    void
    traction(const unsigned int                      b,
             const unsigned int                      q,
             const InterfaceKernel::PointKinematics &p,
             VectorizedDouble                        t[3])
    {
      using V                  = VectorizedDouble;
      double *const damage     = state_pointer(b, q, damage_variable);
      double *const mode       = state_pointer(b, q, failure_mode_variable);
      double *const largest    = state_pointer(b, q, kappa);
      double *const last       = state_pointer(b, q, last_jump_x);
      const V       old_damage = load(damage);
      const V       opening = InterfaceKernel::normal_opening(p.jump, p.normal);
      V             last_jump[3];
      for (unsigned int c = 0; c < 3; ++c)
        last_jump[c] = load(last + c * simd_width);
      for (unsigned int l = 0; l < simd_width; ++l)
        {
          const double onset = strength / p.k_t[l],
                       final = 2 * energy / strength;
          largest[l]         = std::max(largest[l], opening[l]);
          if (largest[l] > onset && damage[l] < 1)
            damage[l] = std::min(1.,
                                 final * (largest[l] - onset) /
                                   (largest[l] * (final - onset)));
          if (damage[l] >= 1 && mode[l] == 0)
            mode[l] = double(InterfaceLaws::FailureMode::tensile);
        }
      V       last_t[3];
      const V last_stored = springs(p, last_jump, old_damage, last_t);
      const V stored      = springs(p, p.jump, load(damage), t);
      add_dissipated_increment(
        0, b, q, last_t, t, last_jump, p.jump, last_stored, stored);
      for (unsigned int c = 0; c < 3; ++c)
        store(last + c * simd_width, p.jump[c]);
    }

    std::map<std::string, ExactSum>
    stored_energies(const InterfaceSet   &interfaces,
                    const AlignedDoubles &u) const override
    {
      const auto stored = InterfaceKernel::integrate_over_faces<1>(
        interfaces,
        u,
        [&](const unsigned int                      b,
            const unsigned int                      q,
            const InterfaceKernel::PointKinematics &p,
            VectorizedDouble                        density[1]) {
          VectorizedDouble t[3];
          density[0] =
            springs(p, p.jump, load(state_pointer(b, q, damage_variable)), t);
        });
      return {{"interface_energy", stored[0]}};
    }

  private:
    /** Traction @p t and stored energy per area at @p jump with damage @p D. */
    static VectorizedDouble
    springs(const InterfaceKernel::PointKinematics &p,
            const VectorizedDouble                  jump[3],
            const VectorizedDouble                  D,
            VectorizedDouble                        t[3])
    {
      using V         = VectorizedDouble;
      const V opening = InterfaceKernel::normal_opening(jump, p.normal);
      V       shear[3];
      InterfaceKernel::shear_jump(jump, p.normal, opening, shear);
      const V k_n = select_non_negative(opening, (1. - D) * p.k_t, p.k_penalty);
      V       shear2 = {};
      for (unsigned int c = 0; c < 3; ++c)
        {
          t[c] = k_n * opening * p.normal[c] + (1. - D) * p.k_s * shear[c];
          shear2 += shear[c] * shear[c];
        }
      return 0.5 * (k_n * opening * opening + (1. - D) * p.k_s * shear2);
    }
  };

  /** The columns of a history.csv, by name. */
  std::map<std::string, std::vector<double>>
  read_history(const std::string &file_name)
  {
    std::ifstream                              file(file_name);
    std::string                                line;
    std::vector<std::string>                   names;
    std::map<std::string, std::vector<double>> columns;
    std::getline(file, line);
    names = dealii::Utilities::split_string_list(line);
    while (std::getline(file, line))
      {
        const auto values = dealii::Utilities::split_string_list(line);
        for (std::size_t i = 0; i < names.size() && i < values.size(); ++i)
          columns[names[i]].push_back(std::stod(values[i]));
      }
    return columns;
  }

  /**
   * The third law, run: a bar of 10 x 2 x 2 grains pulled apart breaks one
   * whole cross-section, the energy it dissipated is G times the broken
   * area (within the share of the faces only partly damaged), and the
   * energy balance closes to 1e-3 of the work.
   */
  GRAINFRAC_UNIT_TEST(damage_law_base)
  {
    const std::string        output = "unit_damage_law_base";
    dealii::ParameterHandler prm;
    Simulator::declare_parameters(prm);
    const std::vector<std::pair<std::string, std::string>> settings = {
      {"Output directory", output},
      {"End time", "2e-4"},
      {"Geometry/box/Lengths", "0.05, 0.01, 0.01"},
      {"Geometry/box/Cells per direction", "10, 2, 2"},
      {"Interfaces/Law", "test linear softening"},
      {"Output/Write solution", "false"},
      {"Postprocess/List of postprocessors",
       "energy, boundary forces, crack statistics"},
      {"Boundary conditions/Active loads", "fixed, velocity"},
      {"Boundary conditions/fixed/Boundary ids", "0"},
      {"Boundary conditions/velocity/Boundary ids", "1"},
      {"Boundary conditions/velocity/Components", "x"},
      {"Boundary conditions/velocity/Velocity", "2; 0; 0"},
      {"Boundary conditions/velocity/Pulse/Shape", "ramp"},
      {"Boundary conditions/velocity/Pulse/Rise time", "4e-5"}};
    for (const auto &[path, value] : settings)
      {
        const auto parts = dealii::Utilities::split_string_list(path, '/');
        for (std::size_t i = 0; i + 1 < parts.size(); ++i)
          prm.enter_subsection(parts[i]);
        prm.set(parts.back(), value);
        for (std::size_t i = 0; i + 1 < parts.size(); ++i)
          prm.leave_subsection();
      }
    std::ostringstream used;
    prm.print_parameters(used, dealii::ParameterHandler::ShortPRM);
    {
      Simulator simulator(prm, MPI_COMM_WORLD);
      simulator.run(used.str());
    }
    auto         h             = read_history(output + "/history.csv");
    const double face_area     = 0.005 * 0.005;
    const double cracks        = h["tensile_cracks"].back();
    const double damaged       = h["damaged_interfaces"].back();
    const double dissipated    = h["fracture_dissipation"].back();
    double       worst_balance = 0;
    for (const double e : h["energy_balance_error"])
      worst_balance = std::max(worst_balance, std::abs(e));
    check(cracks >= 4,
          "linear softening on DamageLaw: a whole cross-section (4 faces) "
          "breaks (" +
            std::to_string(int(cracks)) + " tensile cracks)");
    const double broken_energy =
      LinearSofteningLaw::energy * cracks * face_area;
    std::ostringstream figures;
    figures << std::setprecision(4)
            << "it dissipates G times the broken area: " << dissipated
            << " J for " << broken_energy << " J (+ " << damaged
            << " faces partly damaged)";
    check(dissipated >= 0.98 * broken_energy &&
            dissipated <= 1.02 * LinearSofteningLaw::energy *
                            (cracks + damaged) * face_area,
          figures.str());
    std::ostringstream balance;
    balance << std::setprecision(3) << "its energy balance closes to "
            << worst_balance << " of the work (limit 1e-3)";
    check(worst_balance < 1e-3, balance.str());
  }
} // namespace

GRAINFRAC_REGISTER_INTERFACE_LAW(
  LinearSofteningLaw,
  "test linear softening",
  "A unit test's law: linear softening in opening, on DamageLaw.")
