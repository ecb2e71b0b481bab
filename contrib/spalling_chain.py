"""The spalling bar as a 1-D chain of grains and interfaces: what the
lattice's dispersion alone does to the first spall plane (issue 14,
doc/validation.md, "Convergence and dispersion").

A bar of cells of length h along its axis is, for a plane wave, a chain of
point masses: each grain is a spring E A / h between its two nodes of mass
rho A h / 2 (the lumped Q1 mass), and each interface is a spring k_t A,
k_t = factor E / h, between the facing nodes of two grains, with the
bilinear tension law of the cohesive mixed-mode law (t_c at t_c / k_t, no
traction at 2 G_I / t_c, unloading to the origin) and the penalty k_t in
compression. The chain is integrated by the same central difference as
GrainFrac, with the time step factor * 2 / omega_max, omega_max the chain's
highest frequency (2 (k_g + k_i) / m squared, with the lumped mass).
--consistent-fraction beta blends the grains' consistent mass into the
lumped one, (1 - beta) M_L + beta M_C, a less dispersive mass that stays
explicit here, since grains share no nodes. A triangular pressure
pulse enters at x = 0; the far end is free. The first spall plane is the
first interface to break through.

Usage:

    /usr/bin/python3 contrib/spalling_chain.py            # the table
    /usr/bin/python3 contrib/spalling_chain.py --map      # resolution map

Without --map it prints, for the pulses and meshes of
parameter_files/studies/spalling_convergence.json, the first plane of the
chain and of 1-D theory (the continuum's first section to reach t_c, see
theory_first_section) in mm from the free end. With --map it prints the
chain's error in cells against the number of cells the rise spans,
S_w t_r / h, the resolution table of doc/validation.md.
"""

import argparse
import math

import numpy as np


def pulse(time, amplitude, rise, duration):
    """The triangular pulse of the `traction' load (Pa) at the given times."""
    time = np.asarray(time, dtype=float)
    rising = amplitude * time / rise
    falling = amplitude * (duration - time) / (duration - rise)
    value = np.where(time < rise, rising, falling)
    return np.where((time < 0) | (time > duration), 0.0, value)


def theory_first_section(amplitude, rise, duration, strength, speed,
                         length=None, samples=4000, tie=1e-7):
    """1-D continuum theory without dispersion, brittle limit: the net
    tension at a distance x from the free end is p(s) - p(s + 2 x / S_w),
    s the phase of the reflected wave, which reaches x at the time s + x /
    S_w after the front reached the free end; the first section to reach
    t_c spalls. Returns (the nearest section to the free end that reaches
    t_c within `tie' seconds of the first, the farthest such section). For
    t_r < T / 2 the two are about t_c S_w (T - t_r) / (2 P_max); for the
    symmetric pulse every section beyond that one reaches t_c at the same
    time (the time is t_r (1 + t_c / (2 P_max)) for all of them), so theory
    does not say which breaks; for t_r > T / 2 the deeper sections reach
    it first."""
    length = length or speed * duration / 2
    phases = np.linspace(0.0, duration, samples)
    distances = np.linspace(length / samples, length, samples)
    times = np.full(samples, math.inf)
    for k, x in enumerate(distances):
        tension = pulse(phases, amplitude, rise, duration) - pulse(
            phases + 2 * x / speed, amplitude, rise, duration)
        reached = np.nonzero(tension >= strength * (1 - 1e-9))[0]
        if len(reached):
            times[k] = phases[reached[0]] + x / speed
    tied = distances[times <= times.min() + tie]
    return tied.min(), tied.max()


class Chain:
    """The 1-D chain of n grains of length h (see the module's docstring);
    A = 1 m^2, so forces are tractions."""

    def __init__(self, n, h, modulus, density, strength, energy,
                 stiffness_factor=20.0, time_step_factor=0.5,
                 consistent_fraction=0.0):
        self.n, self.h = n, h
        # A grain's 2 x 2 mass block, (1 - beta) lumped + beta consistent:
        # diagonal m_d, off-diagonal m_o. The grains share no nodes, so the
        # mass matrix is block diagonal and its inverse is explicit, as a
        # cell's is in GrainFrac's DG layout.
        beta = consistent_fraction
        self.mass_diagonal = density * h * ((1 - beta) / 2 + beta / 3)
        self.mass_coupling = density * h * beta / 6
        self.grain_stiffness = modulus / h
        self.interface_stiffness = stiffness_factor * modulus / h
        self.strength = strength
        self.opening_at_strength = strength / self.interface_stiffness
        self.opening_at_break = max(2 * energy / strength,
                                    1.0001 * self.opening_at_strength)
        self.time_step = time_step_factor * 2 / self.highest_frequency()

    def highest_frequency(self, grains=16):
        """omega_max (rad/s): the largest eigenvalue of M^-1 K of a free
        chain of a few grains, as high as the long chain's."""
        size = 2 * grains
        stiffness = np.zeros((size, size))
        mass = np.zeros((size, size))
        for g in range(grains):
            a, b = 2 * g, 2 * g + 1
            for (i, j), k in (((a, b), self.grain_stiffness),
                              ((b, b + 1), self.interface_stiffness)):
                if j >= size:
                    continue
                stiffness[i, i] += k
                stiffness[j, j] += k
                stiffness[i, j] -= k
                stiffness[j, i] -= k
            mass[a, a] = mass[b, b] = self.mass_diagonal
            mass[a, b] = mass[b, a] = self.mass_coupling
        eigenvalues = np.linalg.eigvals(np.linalg.solve(mass, stiffness))
        return math.sqrt(max(eigenvalues.real))

    def inverse_mass(self, force):
        """M^-1 force, grain by grain."""
        d, o = self.mass_diagonal, self.mass_coupling
        determinant = d * d - o * o
        result = np.empty_like(force)
        result[0::2] = (d * force[0::2] - o * force[1::2]) / determinant
        result[1::2] = (d * force[1::2] - o * force[0::2]) / determinant
        return result

    def interface_traction(self, opening, damage):
        """Bilinear tension softening with damage d = 1 - k / k_t on the
        secant stiffness; the penalty k_t in compression."""
        k = self.interface_stiffness
        tension = (1 - damage) * k * opening
        return np.where(opening < 0, k * opening, tension)

    def update_damage(self, opening, damage):
        """Damage from the largest opening so far on the softening branch."""
        d0, du = self.opening_at_strength, self.opening_at_break
        beyond = np.clip(opening, d0, du)
        # On the softening line T = t_c (du - delta) / (du - d0), the secant
        # stiffness is T / delta.
        secant = self.strength * (du - beyond) / (du - d0) / beyond
        candidate = np.where(opening > d0,
                             1 - secant / self.interface_stiffness, 0.0)
        return np.maximum(damage, candidate)

    def simulate(self, amplitude, rise, duration, end_time,
                 stop_at_spall=True):
        """Runs the pulse and returns a dict: `spall_distance' (m from the
        free end of the first interface to break through, None if none
        breaks), `spall_time' (s), and the histories `time' (s) and
        `free_end_velocity' (m/s) at every step."""
        n = self.n
        u = np.zeros(2 * n)
        v = np.zeros(2 * n)
        damage = np.zeros(n - 1)

        def acceleration(t):
            force = np.zeros(2 * n)
            grain = self.grain_stiffness * (u[1::2] - u[0::2])
            force[0::2] += grain
            force[1::2] -= grain
            traction = self.interface_traction(u[2::2] - u[1:-1:2], damage)
            force[1:-1:2] += traction
            force[2::2] -= traction
            force[0] += pulse(t, amplitude, rise, duration)
            return self.inverse_mass(force)

        result = {"spall_distance": None, "spall_time": None,
                  "time": [0.0], "free_end_velocity": [0.0]}
        t = 0.0
        dt = self.time_step
        a = acceleration(t)
        while t < end_time:
            v += 0.5 * dt * a
            u += dt * v
            t += dt
            damage = self.update_damage(u[2::2] - u[1:-1:2], damage)
            a = acceleration(t)
            v += 0.5 * dt * a
            result["time"].append(t)
            result["free_end_velocity"].append(v[-1])
            broken = np.nonzero(damage >= 1.0)[0]
            if len(broken) and result["spall_distance"] is None:
                # Interface i lies between grains i and i + 1; the one
                # nearest the free end, if several break in one step.
                result["spall_distance"] = self.h * (n - 1 - broken[-1])
                result["spall_time"] = t
                if stop_at_spall:
                    break
        return result

    def first_spall(self, amplitude, rise, duration, end_time):
        """(distance of the first plane from the free end (m), its time
        (s)), or (None, None)."""
        result = self.simulate(amplitude, rise, duration, end_time)
        return result["spall_distance"], result["spall_time"]


def main():
    parser = argparse.ArgumentParser(
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--modulus", type=float, default=60e9, help="E (Pa)")
    parser.add_argument("--density", type=float, default=2700.0,
                        help="rho (kg/m^3)")
    parser.add_argument("--tensile-strength", type=float, default=10e6,
                        help="t_c (Pa)")
    parser.add_argument("--fracture-energy", type=float, default=0.5,
                        help="G_I (J/m^2)")
    parser.add_argument("--length", type=float, default=0.4,
                        help="the bar's length (m)")
    parser.add_argument("--duration", type=float, default=4e-5,
                        help="the pulse's duration T (s)")
    parser.add_argument("--stiffness-factor", type=float, default=20.0,
                        help="k_t h / E (dimensionless)")
    parser.add_argument("--time-step-factor", type=float, default=0.5,
                        help="the time step over the chain's stable step "
                        "(dimensionless)")
    parser.add_argument("--consistent-fraction", type=float, default=0.0,
                        help="beta of the mass (1 - beta) M_L + beta M_C "
                        "(dimensionless, 0 to 1)")
    parser.add_argument("--map", action="store_true",
                        help="the error in cells against cells per rise")
    arguments = parser.parse_args()

    E, rho = arguments.modulus, arguments.density
    factor = arguments.stiffness_factor
    speed = math.sqrt(E / (rho * (1 + 1 / factor)))
    t_c, T, L = arguments.tensile_strength, arguments.duration, arguments.length
    end_time = L / speed + T

    def chain(cells):
        return Chain(cells, L / cells, E, rho, t_c,
                     arguments.fracture_energy, factor,
                     arguments.time_step_factor,
                     arguments.consistent_fraction)

    if not arguments.map:
        print("S_w = %.1f m/s" % speed)
        print("P_max / t_c | rise (us) | theory (mm) | sections reaching "
              "t_c within 0.1 us of it, up to (mm) | chain, 5 mm | 2.5 mm | "
              "1.25 mm")
        for ratio in (1.5, 2.5, 4.0):
            for rise in (4e-6, 8e-6, 2e-5):
                x, tied = theory_first_section(ratio * t_c, rise, T, t_c,
                                                  speed)
                planes = []
                for cells in (80, 160, 320):
                    d, _ = chain(cells).first_spall(ratio * t_c, rise, T,
                                                    end_time)
                    planes.append("-" if d is None else "%.1f" % (1e3 * d))
                print("%.1f | %.0f | %.1f | %.1f | %s" % (
                    ratio, rise * 1e6, 1e3 * x, 1e3 * tied,
                    " | ".join(planes)))
        return

    print("the chain's first plane less theory (cells), time step factor "
          "%g, stiffness factor %g, consistent fraction %g" % (
              arguments.time_step_factor, factor,
              arguments.consistent_fraction))
    spans = (2, 4, 8, 15, 30, 60)
    print("P_max / t_c | rise / T | " + " | ".join(
        "%d cells a rise" % s for s in spans))
    for ratio in (1.5, 2.5, 4.0):
        for rise_fraction in (0.1, 0.2, 0.3):
            rise = rise_fraction * T
            x, _ = theory_first_section(ratio * t_c, rise, T, t_c, speed)
            errors = []
            for span in spans:
                h = speed * rise / span
                cells = max(2, int(round(L / h)))
                c = chain(cells)
                d, _ = c.first_spall(ratio * t_c, rise, T, end_time)
                errors.append("-" if d is None else
                              "%+.1f" % ((d - x) / c.h))
            print("%.1f | %.1f | %s" % (ratio, rise_fraction,
                                        " | ".join(errors)))


if __name__ == "__main__":
    main()
