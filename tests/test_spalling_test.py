"""The `spalling test' postprocessor's free-surface velocity, on the bar of
parameter_files/spalling_bar.prm with elastic interfaces: while the
triangular pulse (P_max = 20 MPa, area P_max T / 2) reflects at the free
end, that end moves at twice the particle velocity sigma / (rho S_w), so
the integral of free_surface_velocity over the run is the free end's
displacement P_max T / (rho S_w). Asserted within 1 %, with S_w the bar speed
of grains and interfaces in series, sqrt(E / (rho (1 + 1/20))); the
integral does not depend on the lattice dispersion that rounds the peak."""

import math

from grainfrac_testing import check, history, parameter_file, run

E, rho, P, T = 60e9, 2700.0, 20e6, 4e-5
speed = math.sqrt(E / (rho * (1 + 1 / 20.0)))
_, output = run(parameter_file("spalling_bar.prm"), [
    "Interfaces/Law=linear elastic",
    "End time=1.5e-4",
    "Output/Write solution=false",
])
h = history(output)
t, v = h["time"], h["free_surface_velocity"]
displacement = sum(0.5 * (v[i] + v[i + 1]) * (t[i + 1] - t[i])
                   for i in range(len(t) - 1))
expected = P * T / (rho * speed)
check(abs(displacement / expected - 1) < 0.01,
      "free end moved %.4e m by the integral of free_surface_velocity, "
      "P T / (rho S_w) = %.4e m (%+.2f %%)"
      % (displacement, expected, 100 * (displacement / expected - 1)))
check(max(v) > 0.9 * 2 * P / (rho * speed),
      "the free surface reaches %.3f m/s (2 P / (rho S_w) = %.3f m/s)"
      % (max(v), 2 * P / (rho * speed)))
