"""A run that fractures closes its energy account. A bar of cohesive grains
is held at x = 0 and its end x = L pulled at 2 m/s, so that a crack runs
through a cross-section. The external work must equal kinetic + grain
strain + interface energy + fracture and friction dissipation within 1 %
at every history row, and at least one whole cross-section must have
broken: the fracture dissipation reaches G_I times the section area, and
the crack statistics count at least the 4 x 4 interfaces of a section as
tensile cracks. The same bar with Weibull strengths (lambda = 1.5), where
weak points break within a single step, must close its account as well,
and so must the homogeneous bar with the blended mass (Consistent mass
fraction = 0.5) and mass damping, whose dissipation alpha v^T M v, the
prescribed end's own mass blocks and the reactions all enter the
account."""

from grainfrac_testing import check, history, run

G_I, width = 50.0, 0.01


def pulled_bar(homogeneity_index, extra=()):
    _, output = run(settings=list(extra) + [
        "Interfaces/Law=cohesive mixed mode",
        "Interfaces/Weibull/Homogeneity index=%g" % homogeneity_index,
        "Interfaces/cohesive mixed mode/Mode I fracture energy=%g" % G_I,
        "Geometry/Model=box",
        "Geometry/box/Lengths=0.04, %g, %g" % (width, width),
        "Geometry/box/Cells per direction=16, 4, 4",
        "Boundary conditions/Active loads=fixed, velocity",
        "Boundary conditions/fixed/Boundary ids=0",
        "Boundary conditions/velocity/Boundary ids=1",
        "Boundary conditions/velocity/Components=x",
        "Boundary conditions/velocity/Velocity=2; 0; 0",
        "Boundary conditions/velocity/Pulse/Shape=ramp",
        "Boundary conditions/velocity/Pulse/Rise time=2e-6",
        "Postprocess/List of postprocessors=energy, boundary forces, crack statistics",
        "Output/Write solution=false",
        "Output/History interval=2e-7",
        "End time=4e-5",
    ])
    return history(output)


h = pulled_bar(0)
worst = max(abs(e) for e in h["energy_balance_error"][5:])
check(worst < 0.01, "energy balance error of the fracturing run stays below "
      "1 %% of the work (largest %.2e)" % worst)
dissipated = h["fracture_dissipation_tension"][-1] + h["fracture_dissipation_shear"][-1]
check(dissipated >= G_I * width * width,
      "fracture dissipated %.3e J, at least G_I A = %.3e J (a section broke)"
      % (dissipated, G_I * width * width))
check(h["fracture_dissipation_tension"][-1] > 10 * h["fracture_dissipation_shear"][-1],
      "the pulled bar breaks in tension (tension %.3e J, shear %.3e J)"
      % (h["fracture_dissipation_tension"][-1], h["fracture_dissipation_shear"][-1]))
check(h["tensile_cracks"][-1] >= 16,
      "%d tensile cracks: at least one whole section of 16 interfaces"
      % h["tensile_cracks"][-1])
check(h["tensile_cracks"][0] == 0 and h["damaged_interfaces"][0] == 0,
      "nothing is damaged at the start")

heterogeneous = pulled_bar(1.5)
worst = max(abs(e) for e in heterogeneous["energy_balance_error"][5:])
check(worst < 0.01, "with Weibull strengths (lambda = 1.5) the balance error "
      "stays below 1 %% of the work (largest %.2e)" % worst)
check(heterogeneous["tensile_cracks"][-1] >= 16,
      "the heterogeneous bar breaks too (%d tensile, %d shear cracks)"
      % (heterogeneous["tensile_cracks"][-1], heterogeneous["shear_cracks"][-1]))

# The blended mass under mass damping, with the held and the pulled end
# prescribed: the damping must take a real share of the work.
blended = pulled_bar(0, ["Time stepping/Consistent mass fraction=0.5",
                         "Time stepping/Mass damping coefficient=5e4"])
worst = max(abs(e) for e in blended["energy_balance_error"][5:])
check(worst < 0.01, "blended mass with damping: the balance error stays below "
      "1 %% of the work (largest %.2e)" % worst)
share = blended["damping_dissipation"][-1] / blended["external_work"][-1]
check(share > 0.1, "blended mass with damping: the damping dissipated %.1f %% "
      "of the work" % (100 * share))
