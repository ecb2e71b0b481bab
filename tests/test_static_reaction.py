"""Reaction forces against a static solution. A prism between a fixed face
(x = 0) and a face pulled along x at a slowly ramped velocity, with rollers
on its four sides, is in uniaxial strain; with mass damping the response is
quasi-static. Every grain then has the same strain: eps_xx along the bar and
eps_yy = eps_zz across it, where the lateral interfaces, pulled open by the
Poisson stress sigma_yy = k_t delta_y, let the grains contract so that the
total width stays fixed, n_y h eps_yy + (n_y - 1) delta_y = 0; along the
bar the n_x grains and n_x - 1 interfaces add up to the imposed displacement
u, n_x h eps_xx + (n_x - 1) sigma_xx / k_t = u. Solving these gives the
static force F = sigma_xx A of the assembly. The damping force alpha rho v(x), with the
linear velocity profile v x / L, adds a body force, so that the stress is
sigma_0 + alpha rho v x^2 / (2 L): the pulled face carries
F + alpha m v / 3 and the fixed face F - alpha m v / 6 (m the mass).
Asserted: both within 0.1 % of these values."""

from grainfrac_testing import check, history, run

E, nu = 60e9, 0.25
stiffness_factor = 20.0
length, width, cells_x = 0.02, 0.01, 8
velocity, rise, end = 0.01, 2e-5, 2.4e-4
density, alpha = 2700.0, 1e5
_, output = run(settings=[
    "Grains/Young's modulus=%g" % E,
    "Grains/Poisson's ratio=%g" % nu,
    "Grains/Density=%g" % density,
    "Interfaces/Normal stiffness factor=%g" % stiffness_factor,
    "Geometry/Model=box",
    "Geometry/box/Lengths=%g, %g, %g" % (length, width, width),
    "Geometry/box/Cells per direction=%d, 4, 4" % cells_x,
    "Time stepping/Mass damping coefficient=%g" % alpha,
    "Boundary conditions/Active loads=fixed, velocity, roller",
    "Boundary conditions/fixed/Boundary ids=0",
    "Boundary conditions/velocity/Boundary ids=1",
    "Boundary conditions/velocity/Components=x",
    "Boundary conditions/velocity/Velocity=%g; 0; 0" % velocity,
    "Boundary conditions/velocity/Pulse/Shape=ramp",
    "Boundary conditions/velocity/Pulse/Rise time=%g" % rise,
    "Boundary conditions/roller/Boundary ids=2, 3, 4, 5",
    "Output/Write solution=false",
    "Output/History interval=1e-6",
    "Postprocess/List of postprocessors=energy, boundary forces",
    "End time=%g" % end,
])
h = history(output)

lam = E * nu / ((1 + nu) * (1 - 2 * nu))
mu = E / (2 * (1 + nu))
h_e = length / cells_x
k_t = stiffness_factor * E / h_e
area = width * width
t = h["time"][-1]
u = velocity * (t - 0.5 * rise)
cells_y = 4
lateral = (cells_y - 1) / (cells_y * k_t * h_e)
eps_ratio = -lateral * lam / (1 + 2 * lateral * (lam + mu))  # eps_yy / eps_xx
stress_per_strain = (lam + 2 * mu) + 2 * lam * eps_ratio    # sigma_xx / eps_xx
eps_xx = u / (cells_x * h_e + (cells_x - 1) * stress_per_strain / k_t)
static = stress_per_strain * eps_xx * area
damping = alpha * density * area * length * velocity

pulled = h["force_velocity_x"][-1]
held = -h["force_fixed_x"][-1]
check(abs(pulled - (static + damping / 3)) < 1e-3 * static,
      "force at the pulled face %.3f N, quasi-static solution %.3f N"
      % (pulled, static + damping / 3))
check(abs(held - (static - damping / 6)) < 1e-3 * static,
      "reaction at the fixed face %.3f N, quasi-static solution %.3f N"
      % (held, static - damping / 6))
