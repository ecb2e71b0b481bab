"""An initial crack across a bar of cohesive grains: interfaces inside the
`Initial cracks' box start broken (D = 1), so they carry contact and
friction but no tension. A tensile pulse (0.5 m/s, 6.8 MPa, below t_c)
must not reach the gauge behind the crack, and must not damage anything
else; a compressive pulse crosses the crack through contact (penalty
stiffness = k_t) with its full amplitude."""

from grainfrac_testing import check, history, parameter_file, run

amplitude = 0.5
far = "far"  # gauge at x = 0.15125 m, behind the crack plane x = 0.1 m


def run_pulse(sign):
    _, output = run(parameter_file("default.prm"), [
        "Interfaces/Law=cohesive mixed mode",
        "Interfaces/Initial cracks=0.099, -1, -1, 0.101, 1, 1",
        "Boundary conditions/velocity/Velocity=%g; 0; 0" % (sign * amplitude),
        "Output/Write solution=false",
        "End time=4.5e-5",
    ])
    return history(output)


tension = run_pulse(-1)
behind = max(abs(v) for v in tension["gauge_%s_vx" % far])
check(behind < 0.02 * amplitude,
      "a tensile pulse does not cross the crack: largest speed behind it "
      "%.2e m/s (pulse %.2f m/s)" % (behind, amplitude))
# The law books work minus stored energy per step, so an elastic step adds
# round-off only.
fracture = abs(tension["fracture_dissipation_tension"][-1]) + \
    abs(tension["fracture_dissipation_shear"][-1])
check(fracture < 1e-9 * max(tension["external_work"]),
      "the sub-critical pulse breaks nothing new: fracture dissipation "
      "%.1e J of %.1e J work" % (fracture, max(tension["external_work"])))

compression = run_pulse(+1)
crossed = max(compression["gauge_%s_vx" % far])
check(abs(crossed - amplitude) < 0.03 * amplitude,
      "a compressive pulse crosses the crack through contact: %.4f m/s "
      "behind it (pulse %.2f m/s)" % (crossed, amplitude))
