"""Two grains driven apart through the whole pipeline reproduce the
traction-separation curve of the cohesive law. Two cubic grains (h = 1 cm,
one interface between them, free sides) rest on a roller at x = 0 and the
far face is pulled slowly (1 mm/s after a 0.2 ms ramp, mass damping), so
the run is quasi-static: the traction is sigma = -R / A from the reaction R
of the roller, and the opening delta is the difference of two gauges just
either side of the interface. The curve (delta, sigma) must follow the
bilinear law: peak t_c at delta_c = t_c / k_t, linear softening to zero at
delta_u = 2 G_I / t_c, area G_I."""

from grainfrac_testing import check, history, run

E, h, t_c, G_I = 60e9, 0.01, 10e6, 50.0
k_t = 20 * E / h
speed, rise = 0.001, 2e-4
area = h * h
delta_c, delta_u = t_c / k_t, 2 * G_I / t_c


_, output = run(settings=[
    "Geometry/Model=box",
    "Geometry/box/Lengths=%g, %g, %g" % (2 * h, h, h),
    "Geometry/box/Cells per direction=2, 1, 1",
    "Grains/Young's modulus=%g" % E,
    "Grains/Poisson's ratio=0.2",
    "Interfaces/Law=cohesive mixed mode",
    "Interfaces/cohesive mixed mode/Tensile strength=%g" % t_c,
    "Interfaces/cohesive mixed mode/Mode I fracture energy=%g" % G_I,
    "Boundary conditions/Active loads=roller, velocity",
    "Boundary conditions/roller/Boundary ids=0",
    "Boundary conditions/velocity/Boundary ids=1",
    "Boundary conditions/velocity/Components=x",
    "Boundary conditions/velocity/Velocity=%g; 0; 0" % speed,
    "Boundary conditions/velocity/Pulse/Shape=ramp",
    "Boundary conditions/velocity/Pulse/Rise time=%g" % rise,
    "Time stepping/Mass damping coefficient=1e5",
    "Postprocess/List of postprocessors=energy, boundary forces, crack statistics, gauges",
    "Postprocess/gauges/Points=minus: %r, %r, %r; plus: %r, %r, %r"
    % (h * (1 - 1e-9), h / 2, h / 2, h * (1 + 1e-9), h / 2, h / 2),
    "Output/Write solution=false",
    "Output/History interval=1e-6",
    "End time=%g" % (rise / 2 + 1.2 * delta_u / speed),
])
rows = history(output)
curve = []
for reaction, minus, plus in zip(rows["force_roller_x"], rows["gauge_minus_ux"],
                                rows["gauge_plus_ux"]):
    curve.append((plus - minus, -reaction / area))


def bilinear(delta):
    if delta <= delta_c:
        return k_t * delta
    return max(0.0, t_c * (delta_u - delta) / (delta_u - delta_c))


peak_delta, peak = max(curve, key=lambda point: point[1])
check(abs(peak - t_c) < 0.01 * t_c,
      "peak traction %.4g Pa, t_c = %.4g Pa" % (peak, t_c))
check(abs(peak_delta - delta_c) < 0.05 * delta_c,
      "the peak is at an opening of %.4g m, delta_c = %.4g m"
      % (peak_delta, delta_c))
worst = max(abs(sigma - bilinear(delta)) for delta, sigma in curve)
check(worst < 0.02 * t_c,
      "the whole curve follows the bilinear law within %.2f %% of t_c"
      % (100 * worst / t_c))
work = sum(0.5 * (s0 + s1) * (d1 - d0)
           for (d0, s0), (d1, s1) in zip(curve, curve[1:]))
check(abs(work - G_I) < 0.02 * G_I,
      "the area under the curve is %.4g J/m^2, G_I = %g J/m^2" % (work, G_I))
check(rows["tensile_cracks"][-1] == 1 and curve[-1][0] > delta_u,
      "the interface ends as a tensile crack, opened past delta_u")
