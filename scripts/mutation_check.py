"""Mutation check: does the test suite catch plausible bugs of the model?

Each mutation is one small edit of the source (file, old text, new text: a changed default, a
dropped factor, a flipped sign). For each, alone, a copy of the working tree (tracked and
untracked, not ignored, files) gets the edit, and a chosen set of tests runs on the copy with
its own numba cache; a mutation is caught when at least one test fails. Nothing in the working
tree is touched. (A mutation that no compiled code can see, a case file or a module that no
kernel module imports through any chain, starts from the control run's compiled kernels:
numba keys each kernel on its own source file. Every other mutation compiles from scratch: a
term's ``overload`` is inlined into the pair loop and cached under the pair loop's file, so a
reused cache would hide its mutation; ``jit_free``.)

    python scripts/mutation_check.py                      # every mutation, the default tests
    python scripts/mutation_check.py --only sps_ci_zero,filter_every_60
    python scripts/mutation_check.py --tests-from daf8bad --out bench/mutations_before
    python scripts/mutation_check.py --list

``--tests-from REV`` runs the tests as they were at git revision REV instead (to show what an
older suite let through). Results: OUT.md and OUT.csv (default bench/mutations), with the
failing tests of each mutation, the command and the machine. A control run without any edit
comes first: it must pass, or the results mean nothing.
"""
from __future__ import annotations

import argparse
import csv
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

from sphwave_cli.machine import cpu_model

# The default selection: the in-process unit tests of the model and the whole-run physics
# checks and pins (the command-line, rendering, fault and fuzz tests exercise other things
# and cost minutes each in subprocesses).
DEFAULT_TESTS = [
    "tests/unit/test_terms.py", "tests/unit/test_kernels_eos.py", "tests/unit/test_density_filter.py",
    "tests/unit/test_integrate.py", "tests/unit/test_switches.py", "tests/unit/test_geometry.py",
    "tests/unit/test_case.py", "tests/unit/test_neighbours.py",
    "tests/regression/test_pins.py", "tests/regression/test_physics.py",
]


@dataclass
class Mutation:
    name: str
    path: str
    old: str
    new: str
    why: str
    tests: list[str] = field(default_factory=list)  # extra test files for this one


MUTATIONS = [
    # the two that survived the suite of 60a4823 (issue 15)
    Mutation("filter_every_60", "sphwave_cli/case/schema.py",
             'density_filter_every: int = spec(30,', 'density_filter_every: int = spec(60,',
             "default density filter every 60 steps, not 30"),
    Mutation("sps_ci_zero", "sphwave_cli/case/schema.py",
             'sps_ci: float = spec(0.0066,', 'sps_ci: float = spec(0.0,',
             "default Yoshizawa constant CI 0 (k folded into the pressure)"),
    # the kernel and the pair loop
    Mutation("kernel_norm_1_over_pi", "sphwave_cli/sph/kernels.py",
             "sigma: float = 10.0 / (7.0 * math.pi)", "sigma: float = 1.0 / math.pi",
             "cubic spline normalisation 1/pi instead of 10/(7 pi)"),
    Mutation("kernel_outer_shape", "sphwave_cli/sph/kernels.py",
             "    t = 2.0 - q\n    return -0.75 * t * t / q",
             "    t = 2.0 - q\n    return -0.74 * t * t / q",
             "gradient of the kernel's outer part (1 <= q < 2) 1.3 % low"),
    Mutation("eta_0_001", "sphwave_cli/solver/rates.py",
             "eta2 = 0.01 * h * h", "eta2 = 0.001 * h * h",
             "the 0.01 h^2 of the viscous denominators 0.001 h^2"),
    Mutation("laminar_half", "sphwave_cli/sph/laminar.py",
             "return Laminar(16.0 * nu)", "return Laminar(8.0 * nu)",
             "laminar viscosity (Eq. 6) halved"),
    Mutation("xsph_sign", "sphwave_cli/sph/xsph.py",
             "term.eps * p.nw * shape_w(p.kernel, p.q)", "-term.eps * p.nw * shape_w(p.kernel, p.q)",
             "XSPH (Eq. 13) pushes away from the neighbours' mean"),
    Mutation("xsph_one_sided", "sphwave_cli/solver/rates.py",
             "xvx[j] += w * voli * du", "xvx[j] += w * volj * du",
             "XSPH: the second particle of a pair weighted by its own volume (asymmetric)"),
    Mutation("delta_sph_sign", "sphwave_cli/sph/diffusion.py",
             "return form.delta_hc * 2.0 * (rho_b - rho_a)", "return form.delta_hc * 2.0 * (rho_a - rho_b)",
             "delta-SPH diffuses the wrong way"),
    Mutation("sps_nu_t_sign", "sphwave_cli/sph/sps.py",
             "nu_t = cs_delta2 * s_abs", "nu_t = -cs_delta2 * s_abs",
             "SPS eddy viscosity negative (the printed minus of Eq. 10)"),
    Mutation("sps_cs_not_squared", "sphwave_cli/case/derived.py",
             "sps_cs_dx2=(ph.sps_cs * dx) ** 2", "sps_cs_dx2=ph.sps_cs * dx ** 2",
             "Smagorinsky (Cs dx)^2 taken as Cs dx^2"),
    Mutation("wall_force_wrong_side", "sphwave_cli/sph/repulsive.py",
             "if r2 >= r0_2:\n", "if r2 <= r0_2:\n",
             "Eq. 14 as printed: the wall force acts beyond r0 (attracts)"),
    Mutation("gravity_x_dropped", "sphwave_cli/solver/rates.py",
             "a_x = out.ax[i] + gx", "a_x = out.ax[i]",
             "the x component of gravity ignored (every shipped case has gx = 0)"),
    # issue 18: the pair loop's partition, the wall pass, PEC, resume
    Mutation("band_stencil_short", "sphwave_cli/solver/rates.py",
             "for oa in range(ca, a_hi):",
             "for oa in range(ca, a_hi - 1):",
             "fluid pairs: the last band-row of the half stencil left out",
             ["tests/unit/test_terms.py"]),
    Mutation("walls_half_stencil", "sphwave_cli/solver/rates.py",
             "        for oa in range(a_lo, a_hi_w):\n"
             "            for kk in range(s_start",
             "        for oa in range(ca, a_hi_w):\n"
             "            for kk in range(s_start",
             "a fluid particle gathers only the walls ahead of it (half a stencil, as for fluid)",
             ["tests/unit/test_terms.py"]),
    Mutation("stencil_one_short", "sphwave_cli/sph/neighbours.py",
             "return max(c - reach, 0), min(c + reach + 1, n)",
             "return max(c - reach, 0), min(c + reach, n)",
             "the shared stencil leaves out the last cell along each axis (every loop at once)",
             ["tests/unit/test_neighbours.py"]),
    Mutation("mu_dropped", "sphwave_cli/solver/rates.py",
             "mu_i = max(mu_i, h * abs(u_dot_x) * inv_r2_eta2)", "mu_i = max(mu_i, 0.0)",
             "the fluid pairs' closing speed left out of Eq. 12's acoustic limit",
             ["tests/unit/test_terms.py"]),
    Mutation("wall_pass_skips_paddle_side", "sphwave_cli/solver/walls.py",
             "for oa in range(a_lo, a_hi):",
             "for oa in range(a_lo, a_hi - 1):",
             "the wall pass misses the last band-row of fluid around a wall particle",
             ["tests/unit/test_walls.py"]),
    Mutation("pec_evaluates_twice", "sphwave_cli/solver/integrators.py",
             "self.last_rates = rates", "self.last_rates = None",
             "PEC evaluates at the start of the step as well (the symplectic scheme's cost)",
             ["tests/unit/test_partition.py"]),
    Mutation("walls_keep_old_density", "sphwave_cli/solver/integrate.py",
             "            if walls_from_half:\n                r = rho_half[i]\n", "",
             "Adami walls keep the density of the last correction, not the midpoint's",
             ["tests/unit/test_integrate.py"]),
    Mutation("resume_forgets_axis", "sphwave_cli/solver/simulation.py",
             '        self.band_grid.set_axis(bool(state["band_along_x"]))\n', "",
             "a resumed run numbers its cells along the domain's longer side, not the saved one",
             ["tests/regression/test_faults.py"]),
    Mutation("orient_by_domain", "sphwave_cli/sph/neighbours.py",
             "        if self.fixed is not None or nf == 0:", "        if True:",
             "the stripes always run along the domain's longer side",
             ["tests/unit/test_partition.py"]),
    # equation of state, set-up
    Mutation("gamma_6", "sphwave_cli/sph/eos.py",
             "power = r2 * r2 * r2 * ratio", "power = r2 * r2 * r2",
             "gamma = 7 fast path computes the 6th power"),
    Mutation("tait_b_no_gamma", "sphwave_cli/case/derived.py",
             "tait_b=fl.rho0 * fl.c ** 2 / fl.gamma,", "tait_b=fl.rho0 * fl.c ** 2,",
             "Tait b = rho0 c^2 without the 1/gamma"),
    Mutation("hydrostatic_2pct_low", "sphwave_cli/setup/geometry.py",
             "pressure = rho0 * g * np.maximum(surface - xy[:, 1], 0.0)",
             "pressure = 0.98 * rho0 * g * np.maximum(surface - xy[:, 1], 0.0)",
             "hydrostatic start (Eq. 15) 2 % low"),
    Mutation("walls_not_hydrostatic", "sphwave_cli/setup/geometry.py",
             "wall_p = _wall_pressure(wall_xy, surfaces, rho0 * g, reach=reach)",
             "wall_p = 0.0 * _wall_pressure(wall_xy, surfaces, rho0 * g, reach=reach)",
             "wall particles start at rho0 instead of the pressure of the water beside them"),
    Mutation("wall_D_half", "sphwave_cli/case/derived.py",
             "else 4.0 * g * depth", "else 2.0 * g * depth",
             "default wall strength D = 2 g H instead of 4 g H"),
    # integration and the time loop
    Mutation("verlet_dt", "sphwave_cli/solver/integrate.py",
             "dt2 = 2.0 * dt", "dt2 = dt", "Verlet leapfrog with dt instead of 2 dt"),
    Mutation("no_wall_clamp", "sphwave_cli/solver/integrate.py",
             "        else:\n            if clamp_walls and r < rho0:\n                r = rho0\n"
             "            x_new[i] = x[i]\n            y_new[i] = y[i]\n            u = vx[i]\n"
             "            v = vy[i]\n        vx_prev[i] = u",
             "        else:\n            if False and clamp_walls and r < rho0:\n                r = rho0\n"
             "            x_new[i] = x[i]\n            y_new[i] = y[i]\n            u = vx[i]\n"
             "            v = vy[i]\n        vx_prev[i] = u",
             "Verlet: wall density clamp off"),
    Mutation("paddle_velocity_zero", "sphwave_cli/solver/bodies.py",
             "            vx[i] = bu - bw * ry\n            vy[i] = bv + bw * rx",
             "            vx[i] = 0.0\n            vy[i] = 0.0",
             "a moving body's particles are placed but carry no velocity",
             ["tests/unit/test_bodies.py"]),
    Mutation("euler_off_the_filter_pass", "sphwave_cli/solver/integrators.py",
             "return sim.step_count % every == 0", "return sim.step_count % every == 1",
             "Verlet restarts one step after the density filter pass, not at it"),
    Mutation("mls_det_floor_1e-2", "sphwave_cli/solver/density_filter.py",
             "MLS_MIN_DET_CUBIC = 1e-4", "MLS_MIN_DET_CUBIC = 1e-2",
             "MLS falls back to Shepard in corners (det floor 1e-2)"),
    Mutation("constant_signal_speed", "sphwave_cli/solver/simulation.py",
             "c_local = self.stepping.c * max(rho_max / rho0, 1.0) ** (0.5 * (gamma - 1.0))",
             "c_local = self.stepping.c",
             "acoustic time step with the rest speed of sound, not the compressed fluid's"),
    Mutation("dt_force_formula", "sphwave_cli/solver/timestep.py",
             "dt_force = cfl_force / math.sqrt(a_over_h_max)",
             "dt_force = cfl_force / a_over_h_max",
             "Eq. 12 force term without the square root"),
    # the wave model's ingredients (issue 12)
    Mutation("wendland_norm", "sphwave_cli/sph/kernels.py",
             "sigma: float = 7.0 / (4.0 * math.pi)", "sigma: float = 7.0 / (4.5 * math.pi)",
             "Wendland C2 normalisation 7/(4.5 pi) instead of 7/(4 pi)",
             ["tests/unit/test_walls.py", "tests/regression/test_standing_wave.py"]),
    Mutation("wendland_gradient", "sphwave_cli/sph/kernels.py",
             "    t = 1.0 - 0.5 * q\n    return -5.0 * t * t * t",
             "    t = 1.0 - 0.5 * q\n    return -4.9 * t * t * t",
             "Wendland C2 gradient 2 % low",
             ["tests/unit/test_walls.py", "tests/regression/test_standing_wave.py"]),
    Mutation("adami_no_gravity", "sphwave_cli/solver/walls.py",
             "p = (sum_pw + (state.gx - ax_w) * sum_rx + (state.gy - ay_w) * sum_ry) / sum_w",
             "p = sum_pw / sum_w",
             "adami walls: the (g - a_w) . sum rho x W term dropped (Shepard pressure only)",
             ["tests/unit/test_walls.py", "tests/regression/test_standing_wave.py"]),
    Mutation("adami_paddle_no_acceleration", "sphwave_cli/solver/walls.py",
             "ax_w = state.body_ax[b] - state.body_alpha[b] * ry - om2 * rx", "ax_w = 0.0",
             "adami walls: a moving body's own acceleration left out",
             ["tests/unit/test_walls.py"]),
    Mutation("adami_no_slip_unmirrored", "sphwave_cli/solver/walls.py",
             "store_wall_velocity(walls, w, 2.0 * vx[w] - sum_u / sum_w,",
             "store_wall_velocity(walls, w, sum_u / sum_w,",
             "adami no-slip: the fluid's velocity, not its mirror 2 u_w - u~",
             ["tests/unit/test_walls.py"]),
    Mutation("no_slip_wall_velocity_left_out", "sphwave_cli/solver/walls.py",
             "store_wall_velocity(walls, w, 2.0 * vx[w] - sum_u / sum_w, 2.0 * vy[w] - sum_v / sum_w)",
             "store_wall_velocity(walls, w, -sum_u / sum_w, -sum_v / sum_w)",
             "adami no-slip mirror without the wall's own velocity (-u~ for 2 u_w - u~): only a "
             "moving wall shows it", ["tests/regression/test_couette.py"]),
    # bodies and loads (issue 25), floating bodies (issue 26)
    Mutation("loads_reaction_sign", "sphwave_cli/sph/loads.py",
             "                loads.buf[stripe, kx, 0] += fx\n", "                loads.buf[stripe, kx, 0] -= fx\n",
             "a body's horizontal load summed with the fluid's sign, not the reaction's",
             ["tests/unit/test_bodies.py", "tests/regression/test_bodies_run.py"]),
    Mutation("loads_moment_at_fluid", "sphwave_cli/solver/rates.py",
             "                     x[j], y[j])", "                     xi, yi)",
             "a pair's reaction taken at the fluid particle for the body's moment",
             ["tests/unit/test_bodies.py"]),
    Mutation("rigid_rotation_transposed", "sphwave_cli/solver/bodies.py",
             "            rx = c * lx - s * ly\n            ry = s * lx + c * ly",
             "            rx = c * lx + s * ly\n            ry = -s * lx + c * ly",
             "a body's particles turned the wrong way (the rotation transposed)",
             ["tests/unit/test_bodies.py"]),
    Mutation("stage_at_full_step", "sphwave_cli/solver/integrators.py",
             'half = sim.bodies.frame_at(sim.t + 0.5 * dt, sim, "half", dt, fresh)',
             'half = sim.bodies.frame_at(sim.t + dt, sim, "half", dt, fresh)',
             "a moving body placed at t + dt at the midpoint schemes' predictor, not t + dt/2",
             ["tests/unit/test_bodies.py"]),
    Mutation("free_corrector_from_start", "sphwave_cli/solver/bodies.py",
             "a0, a1, a2 = free_accelerations(params, outline, faces, half[X, b], half[Y, b],\n"
             "                                        half[ANGLE, b], half[U, b], half[V, b], half[OMEGA, b],",
             "a0, a1, a2 = free_accelerations(params, outline, faces, now[X, b], now[Y, b],\n"
             "                                        now[ANGLE, b], now[U, b], now[V, b], now[OMEGA, b],",
             "a free body corrected with the external loads of the step's start, not the middle's",
             ["tests/unit/test_bodies.py"]),
    Mutation("free_inertia_from_particles_off", "sphwave_cli/setup/bodies.py",
             "inertia = mass / shape.area * shape.inertia_area + mass * float(offset @ offset)",
             "inertia = mass / shape.area * shape.inertia_area * 0.9 + mass * float(offset @ offset)",
             "a free body's moment of inertia 10 % low", ["tests/unit/test_bodies.py"]),
    Mutation("face_pressure_shepard_only", "sphwave_cli/sph/probes.py",
             "            p = (sum_p + (gx - ax[k]) * sum_rx + (gy - ay[k]) * sum_ry) / sum_w",
             "            p = sum_p / sum_w",
             "the face pressure of the loads without the hydrostatic extrapolation",
             ["tests/regression/test_bodies_run.py"]),
    Mutation("resume_forgets_bodies", "sphwave_cli/solver/simulation.py",
             "        self.bodies.load_state(state)\n", "",
             "a resumed run puts its bodies back at rest", ["tests/regression/test_bodies_run.py"]),
    Mutation("corner_to_floor", "sphwave_cli/setup/bodies.py",
             "        part = np.where(x > x1, 2, part)", "        part = np.where(x > x1, 1, part)",
             "the tank's right corners counted with the floor, not the right wall",
             ["tests/unit/test_bodies.py", "tests/regression/test_bodies_run.py"]),
    Mutation("second_order_sum_unpaired", "sphwave_cli/wavemaker/second_order.py",
             "twice = np.where(i == j, 1.0, 2.0)  # (n, m) and (m, n), once on the diagonal",
             "twice = np.where(i == j, 1.0, 1.0)  # (n, m) and (m, n), once on the diagonal",
             "second-order sum waves: each pair of components counted once",
             ["tests/unit/test_second_order.py"]),
    Mutation("wendland_pi_truncated", "sphwave_cli/sph/kernels.py",
             "sigma: float = 7.0 / (4.0 * math.pi)", "sigma: float = 7.0 / (4.0 * 3.14159)",
             "Wendland C2's normalisation with pi = 3.14159 (1e-6 off): the wave model's pin alone",
             ["tests/unit/test_walls.py"]),
    Mutation("fourtakas_sign", "sphwave_cli/sph/diffusion.py",
             "hydrostatic = -(form.gx_c2 * dx + form.gy_c2 * dy)",
             "hydrostatic = (form.gx_c2 * dx + form.gy_c2 * dy)",
             "Fourtakas diffusion: the hydrostatic difference with the wrong sign (doubled, not removed)",
             ["tests/regression/test_standing_wave.py"]),
    Mutation("case_key_drift", "cases/regular_wave.toml",
             "stroke = 0.1\n", "strok = 0.1\n",
             "a shipped case file with a misspelt key"),
    # the flume lab (issue 22): linear prediction, Madsen second order, reflection analysis
    Mutation("prediction_in_phase_with_displacement", "sphwave_cli/wavemaker/prediction.py",
             "progressive = 1j * np.asarray(self.paddle.transfer(k * self.depth))",
             "progressive = np.asarray(self.paddle.transfer(k * self.depth))",
             "linear prediction's progressive wave in phase with the paddle displacement, not "
             "its velocity", tests=["tests/unit/test_prediction.py"]),
    Mutation("prediction_travels_backwards", "sphwave_cli/wavemaker/prediction.py",
             "f[:, keep] = progressive[None, :] * np.exp(-1j * np.outer(self.x, k))",
             "f[:, keep] = progressive[None, :] * np.exp(1j * np.outer(self.x, k))",
             "predicted wave travelling towards the paddle", tests=["tests/unit/test_prediction.py"]),
    # the flap wavemaker (issue 25): its transfer function and evanescent modes
    Mutation("flap_bracket_sign", "sphwave_cli/wavemaker/theory.py",
             "bracket = th - one_minus / np.where(pos, arm, 1.0)",
             "bracket = th + one_minus / np.where(pos, arm, 1.0)",
             "flap H/S with + (cosh kh - cosh kl) / k(h - l)", tests=["tests/unit/test_flap.py"]),
    Mutation("flap_arm_h_plus_l", "sphwave_cli/wavemaker/theory.py",
             "arm = x * (1.0 - r)  # k (h - l)", "arm = x * (1.0 + r)  # k (h - l)",
             "flap H/S with the arm k(h + l) for k(h - l)", tests=["tests/unit/test_flap.py"]),
    Mutation("flap_evanescent_sign", "sphwave_cli/wavemaker/theory.py",
             "bracket = s + (np.cos(x) - np.cos(r * x)) / (x * (1.0 - r))",
             "bracket = s - (np.cos(x) - np.cos(r * x)) / (x * (1.0 - r))",
             "flap evanescent modes with - (cos k_n h - cos k_n l) / k_n(h - l)",
             tests=["tests/unit/test_flap.py"]),
    Mutation("madsen_sign", "sphwave_cli/wavemaker/theory.py",
             "3.0 * cosh_over_sinh3 - 2.0 / piston_transfer(kh))",
             "3.0 * cosh_over_sinh3 + 2.0 / piston_transfer(kh))",
             "Madsen's second-harmonic amplitude with + 2 / m1", tests=["tests/unit/test_prediction.py",
                                                                     "tests/unit/test_wavemaker.py"]),
    Mutation("madsen_32h_as_16h", "sphwave_cli/wavemaker/theory.py",
             "return float(wave_height) ** 2 / (32.0 * float(depth)) * (",
             "return float(wave_height) ** 2 / (16.0 * float(depth)) * (",
             "Madsen's A2 twice too large", tests=["tests/unit/test_prediction.py",
                                                   "tests/unit/test_wavemaker.py"]),
    Mutation("reflection_same_direction", "sphwave_cli/analysis/waves.py",
             "    m = np.exp(-1j * np.outer(x, kappa))",
             "    m = np.exp(-1j * np.outer(x, np.abs(kappa)))",
             "incident/reflected separation with both waves travelling in +x",
             tests=["tests/unit/test_wave_analysis.py"]),
    # the impact metrics (issue 20 item 1)
    Mutation("impact_half_max_0_6", "sphwave_cli/analysis/impact.py",
             "    half = 0.5 * raw.value", "    half = 0.6 * raw.value",
             "rise and decay times at 60 % of the peak, not half", tests=["tests/unit/test_impact.py"]),
    Mutation("impact_window_from_rise", "sphwave_cli/analysis/impact.py",
             "integrate(t, p, raw.arrival, raw.arrival + impulse_window)",
             "integrate(t, p, rise_start, rise_start + impulse_window)",
             "fixed-window impulse from the half-maximum crossing, not the onset",
             tests=["tests/unit/test_impact.py"]),
    Mutation("impact_right_point_sum", "sphwave_cli/analysis/impact.py",
             "    return float(np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(times)))",
             "    return float(np.sum(values[1:] * np.diff(times)))",
             "impulse by a right-point sum, not the trapezoid", tests=["tests/unit/test_impact.py"]),
    Mutation("impact_dry_face_nan", "sphwave_cli/analysis/impact.py",
             "    p = np.nan_to_num(np.asarray(p, float), nan=0.0)\n    a, b",
             "    p = np.asarray(p, float)\n    a, b",
             "a dry face (NaN) poisons the impulse", tests=["tests/unit/test_impact.py"]),
    Mutation("impact_short_window_allowed", "sphwave_cli/analysis/impact.py",
             "    if not window >= step:", "    if False:",
             "a moving average shorter than the sampling step accepted",
             tests=["tests/unit/test_impact.py"]),
    # active absorption's tuning (issue 28)
    Mutation("absorption_delay_half", "sphwave_cli/solver/absorption.py",
             "        s = t - self.delay\n", "        s = t - 0.5 * self.delay\n",
             "the error delayed by half the design delay", tests=["tests/unit/test_absorbers.py"]),
    Mutation("absorption_gain_filters_ignored", "sphwave_cli/solver/absorption.py",
             "    gain = (omega / piston_transfer(k * depth) / abs(response) if",
             "    gain = (omega / piston_transfer(k * depth) if",
             "the design gain without the filters' loss made up",
             tests=["tests/unit/test_absorbers.py"]),
    Mutation("absorption_delay_without_filter_lag", "sphwave_cli/solver/absorption.py",
             "max(k * probe_x + math.atan2(response.imag, response.real), 0.0)",
             "max(k * probe_x, 0.0)",
             "the delay the whole travel time, the filters' own lag not taken off",
             tests=["tests/unit/test_absorbers.py"]),
    Mutation("absorption_history_not_saved", "sphwave_cli/solver/absorption.py",
             "        self.history = deque((float(t), float(v)) for t, v in history)",
             "        self.history = deque()",
             "a resumed controller forgets the delay's history",
             tests=["tests/unit/test_absorbers.py"]),
    Mutation("absorption_probe_phase_unchecked", "sphwave_cli/case/checks.py",
             "    if kp <= PROBE_PHASE_LIMIT:", "    if True:",
             "a probe too far out for the design wave accepted",
             tests=["tests/regression/test_flume_lab.py"]),
    # the floor's corners in the loads (issue 25)
    Mutation("piston_corner_kept_by_floor", "sphwave_cli/solver/bodies.py",
             "                self.moving.append((k, b, region))", "                pass",
             "the floor under the piston keeps the corner's horizontal reaction",
             tests=["tests/unit/test_bodies.py", "tests/regression/test_bodies_run.py"]),
    Mutation("corner_split_ignored", "sphwave_cli/sph/loads.py",
             "kx, ky = loads.slot[s, 0], loads.slot[s, 1]",
             "kx, ky = loads.slot[s, 0], loads.slot[s, 0]",
             "a corner's vertical reaction counted with its horizontal one",
             tests=["tests/unit/test_bodies.py"]),
    # the faces' loads and a free body's contact
    Mutation("face_reads_behind", "sphwave_cli/sph/probes.py",
             "if dx * nx[k] + dy * ny[k] > ahead[k]:  # behind the face",
             "if dx * nx[k] + dy * ny[k] > 1e9:  # behind the face",
             "a face point reads the water behind its face (a thin gate's dry side, a foot's bed)",
             tests=["tests/regression/test_bodies_run.py"]),
    Mutation("sensor_reads_behind", "sphwave_cli/sph/probes.py",
             "if dx * nx[k] + dy * ny[k] > ahead[k]:  # behind the point's face",
             "if dx * nx[k] + dy * ny[k] > 1e9:  # behind the point's face",
             "a pressure sensor reads the water behind its face (a thin deck's dry top)",
             tests=["tests/unit/test_deck_gauges.py"]),
    Mutation("sf_filter_at_bound_k", "sphwave_cli/wavemaker/stream_function.py",
             "kd = np.array([wavenumber(n * 2.0 * math.pi / period, depth, g) * depth",
             "kd = np.array([n * k * depth",
             "the stream-function paddle's dispersive filter at the bound harmonics' wavenumbers "
             "n k, not at the free waves of their frequencies (the first version: 1.3 mm of free "
             "second harmonic against 0.9)",
             tests=["tests/unit/test_stream_function_paddle.py"]),
    Mutation("sf_open_flume_flux", "sphwave_cli/wavemaker/stream_function.py",
             "    wave = stream_function_wave(height, period, depth, g)\n    k = 2.0 * math.pi / wave.length\n    c = wave.c\n",
             "    wave = stream_function_wave(height, period, depth, g)\n    k = 2.0 * math.pi / wave.length\n    c = wave.c_euler\n",
             "the paddle moved for the wave over a zero Eulerian current (an open flume's phase "
             "speed), not the closed flume's",
             tests=["tests/unit/test_stream_function_paddle.py"]),
    Mutation("sf_ramp_skips_harmonics", "sphwave_cli/wavemaker/signals/stream_function.py",
             "        for n, a in enumerate(self.harmonics, start=1):",
             "        for n, a in enumerate(self.harmonics[:1], start=1):",
             "the solver's scalar path drops the harmonics above the first",
             tests=["tests/unit/test_stream_function_paddle.py"]),
    Mutation("wave_diffusion_0_11", "sphwave_cli/case/schema.py",
             '"physics": {"density_filter": "none", "density_diffusion": 0.1,',
             '"physics": {"density_filter": "none", "density_diffusion": 0.11,',
             "the wave model's Fourtakas coefficient 0.11, not 0.1 (a plausible retune: the "
             "wave model's pin alone should see it)"),
    Mutation("moved_body_never_rebinned", "sphwave_cli/sph/neighbours.py",
             "if not moved[0].size or not self.n_solid or not cells_changed(",
             "if not moved[0].size or not self.n_solid or not 0 * cells_changed(",
             "a moving body's particles kept in the cells of the last re-sort (the pair loop "
             "misses its new neighbours)"),
    Mutation("contact_skipped_too_soon", "sphwave_cli/motions/free.py",
             "clear = p[P_RADIUS] * (1.0 + 1e-9) + 1e-12",
             "clear = -p[P_RADIUS]",
             "the contact's quick exit taken while a vertex is behind a face",
             tests=["tests/unit/test_bodies.py"]),
    Mutation("walls_near_short", "sphwave_cli/sph/neighbours.py",
             "a_lo, a_hi = cell_range(ca, n_a, reach)\n        b_lo, b_hi = cell_range(cb, n_b, reach)\n        for oa in range(a_lo, a_hi):\n            near",
             "a_lo, a_hi = cell_range(ca, n_a, reach - 1)\n        b_lo, b_hi = cell_range(cb, n_b, reach)\n        for oa in range(a_lo, a_hi):\n            near",
             "the cells marked near a wall one cell short across the bands: fluid beside a wall "
             "skips it",
             tests=["tests/unit/test_neighbours.py"]),
    Mutation("walls_near_inverted", "sphwave_cli/solver/rates.py",
             "a_hi_w = a_hi if grid.solid_near[c] else a_lo",
             "a_hi_w = a_lo if grid.solid_near[c] else a_hi",
             "the pair loop looks for walls only from the cells far from them",
             tests=["tests/unit/test_neighbours.py"]),
    Mutation("fill_gap_not_shared", "sphwave_cli/setup/geometry.py",
             "height = rows * dx + gap", "height = rows * dx",
             "the fill above a beach re-spaces the lowest rows without taking in the gap below "
             "them (the still water's volume short by the strip again)",
             tests=["tests/unit/test_geometry.py"]),
    Mutation("fill_lowest_a_step_up", "sphwave_cli/setup/geometry.py",
             "new_ys = y_face + (np.arange(count) + 0.5) * step",
             "new_ys = y_face + (np.arange(count) + 1.0) * step",
             "the filled column's lowest particle a whole spacing above the face, not half",
             tests=["tests/unit/test_geometry.py"]),
    Mutation("wave_model_unfilled", "sphwave_cli/case/schema.py",
             '"h_factor": 2.0, "fill_slopes": True}', '"h_factor": 2.0, "fill_slopes": False}',
             "the wave model's flumes start from the bare lattice above the beach",
             tests=["tests/unit/test_geometry.py"]),
]


# Bugs that a tightened test catches and its earlier version let through (``--tightened``):
# (mutation, the test at BEFORE, the test now). Each pair runs on its own: the old test on the
# old tests/, the new one on the current tests/.
BEFORE = "daf8bad"
_BY_NAME = {m.name: m for m in MUTATIONS}

# The test that catches each mutation: the first to fail in bench/mutations.md's run
# (--first-failure runs its file first; test_mutation_catalogue checks that each is there).
CATCHERS = {
    "filter_every_60": "tests/unit/test_switches.py::test_case_values_reach_the_pair_loop_as_the_papers_numbers",
    "sps_ci_zero": "tests/unit/test_switches.py::test_case_values_reach_the_pair_loop_as_the_papers_numbers",
    "kernel_norm_1_over_pi": "tests/unit/test_terms.py::test_pressure_gradient_of_a_linear_field",
    "kernel_outer_shape": "tests/unit/test_terms.py::test_pressure_gradient_of_a_linear_field",
    "eta_0_001": "tests/unit/test_terms.py::test_laminar_viscosity_of_a_parabolic_profile",
    "laminar_half": "tests/unit/test_terms.py::test_laminar_viscosity_of_a_parabolic_profile",
    "xsph_sign": "tests/unit/test_terms.py::test_xsph_pulls_velocity_toward_the_neighbour_mean",
    "xsph_one_sided": "tests/unit/test_terms.py::test_half_stencil_loop_matches_the_all_pairs_sums",
    "delta_sph_sign": "tests/unit/test_terms.py::test_density_diffusion_smooths_a_density_bump",
    "sps_nu_t_sign": "tests/unit/test_terms.py::test_sps_removes_kinetic_energy_from_a_shear_flow",
    "sps_cs_not_squared": "tests/unit/test_switches.py::test_case_values_reach_the_pair_loop_as_the_papers_numbers",
    "wall_force_wrong_side": "tests/unit/test_terms.py::test_repulsive_wall_force_pushes_within_r0_and_vanishes_beyond",
    "gravity_x_dropped": "tests/unit/test_terms.py::test_gravity_in_any_direction_is_the_acceleration_at_rest",
    "band_stencil_short": "tests/unit/test_terms.py::test_pressure_gradient_of_a_linear_field",
    "walls_half_stencil": "tests/unit/test_terms.py::test_half_stencil_loop_matches_the_all_pairs_sums",
    "stencil_one_short": "tests/unit/test_neighbours.py::test_cell_list_finds_exactly_the_brute_force_pairs",
    "mu_dropped": "tests/unit/test_terms.py::test_half_stencil_loop_matches_the_all_pairs_sums",
    "wall_pass_skips_paddle_side": "tests/unit/test_walls.py::test_hydrostatic_pressure_is_extrapolated_exactly",
    "pec_evaluates_twice": "tests/unit/test_partition.py::test_pec_evaluates_the_forces_once_a_step",
    "walls_keep_old_density": "tests/unit/test_integrate.py::test_extrapolated_walls_keep_their_midpoint_density",
    "resume_forgets_axis": "tests/regression/test_faults.py::test_resume_is_bit_for_bit",
    "orient_by_domain": "tests/unit/test_partition.py::test_the_stripes_run_along_the_side_the_fluid_spans",
    "gamma_6": "tests/unit/test_kernels_eos.py::test_tait_pressure_and_inverse",
    "tait_b_no_gamma": "tests/unit/test_case.py::test_shipped_case_sets_up_and_steps",
    "hydrostatic_2pct_low": "tests/unit/test_geometry.py::test_paper_dam_break_particles",
    "walls_not_hydrostatic": "tests/unit/test_geometry.py::test_paper_dam_break_particles",
    "wall_D_half": "tests/unit/test_switches.py::test_case_values_reach_the_pair_loop_as_the_papers_numbers",
    "verlet_dt": "tests/unit/test_integrate.py::test_verlet_step",
    "no_wall_clamp": "tests/unit/test_integrate.py::test_verlet_step",
    "paddle_velocity_zero": "tests/unit/test_bodies.py::test_particles_are_placed_rigidly",
    "euler_off_the_filter_pass": "tests/unit/test_density_filter.py::test_simulation_filters_every_n_steps_only",
    "mls_det_floor_1e-2": "tests/unit/test_density_filter.py::test_matches_the_definition",
    "constant_signal_speed": "tests/regression/test_pins.py::test_state_after_the_pinned_steps",
    "dt_force_formula": "tests/unit/test_terms.py::TestTimeStep::test_force",
    "wendland_norm": "tests/unit/test_terms.py::test_half_stencil_loop_matches_the_all_pairs_sums",
    "wendland_gradient": "tests/unit/test_terms.py::test_half_stencil_loop_matches_the_all_pairs_sums",
    "adami_no_gravity": "tests/unit/test_walls.py::test_hydrostatic_pressure_is_extrapolated_exactly",
    "adami_paddle_no_acceleration": "tests/unit/test_walls.py::test_paddle_acceleration_enters_as_minus_a_dot_x",
    "adami_no_slip_unmirrored": "tests/unit/test_walls.py::test_no_slip_mirrors_the_fluid_velocity_and_clamp_keeps_pressure_non_negative",
    "no_slip_wall_velocity_left_out": "tests/regression/test_couette.py::test_couette_flow_between_a_fixed_and_a_moving_no_slip_wall",
    "loads_reaction_sign": "tests/unit/test_bodies.py::test_pair_loads_are_the_fluids_reaction_to_the_body",
    "loads_moment_at_fluid": "tests/unit/test_bodies.py::test_pair_loads_are_the_fluids_reaction_to_the_body",
    "rigid_rotation_transposed": "tests/unit/test_bodies.py::test_particles_are_placed_rigidly",
    "stage_at_full_step": "tests/unit/test_bodies.py::test_a_moving_body_is_where_its_motion_says_at_every_stage",
    "free_corrector_from_start": "tests/unit/test_bodies.py::test_a_body_on_a_spring_oscillates_at_its_natural_period",
    "free_inertia_from_particles_off": "tests/unit/test_bodies.py::test_a_free_body_gets_its_mass_and_inertia_from_its_shape",
    "face_pressure_shepard_only": "tests/regression/test_bodies_run.py::test_a_gate_at_rest_holds_the_column_by_both_methods",
    "resume_forgets_bodies": "tests/regression/test_bodies_run.py::test_a_floating_box_resumes_bit_for_bit_and_floats",
    "corner_to_floor": "tests/unit/test_bodies.py::test_tank_walls_are_parts_with_their_corners_in_the_side_walls",
    "second_order_sum_unpaired": "tests/unit/test_second_order.py::test_bichromatic_paddle_in_deep_water",
    "wendland_pi_truncated": "tests/unit/test_terms.py::test_half_stencil_loop_matches_the_all_pairs_sums",
    "fourtakas_sign": "tests/unit/test_terms.py::test_fourtakas_diffusion_ignores_the_hydrostatic_gradient",
    "case_key_drift": "tests/unit/test_case.py::test_shipped_case_sets_up_and_steps",
    "prediction_in_phase_with_displacement": "tests/unit/test_prediction.py::test_regular_signal_gives_the_closed_form",
    "prediction_travels_backwards": "tests/unit/test_prediction.py::test_regular_signal_gives_the_closed_form",
    "flap_bracket_sign": "tests/unit/test_flap.py::test_bottom_hinged_flap_is_dean_and_dalrymples_formula",
    "flap_arm_h_plus_l": "tests/unit/test_flap.py::test_flap_transfer_is_the_progressive_share_of_the_flap_profile",
    "flap_evanescent_sign": "tests/unit/test_flap.py::test_flap_evanescent_modes_are_the_share_of_the_flap_profile",
    "madsen_sign": "tests/unit/test_prediction.py::test_madsen_amplitude_against_the_formula_and_its_limit",
    "madsen_32h_as_16h": "tests/unit/test_prediction.py::test_madsen_amplitude_against_the_formula_and_its_limit",
    "reflection_same_direction": "tests/unit/test_wave_analysis.py::test_regular_reflection_recovers_kr_and_phase",
    "impact_half_max_0_6": "tests/unit/test_impact.py::test_impact_metrics_of_a_triangle",
    "impact_window_from_rise": "tests/unit/test_impact.py::test_impact_metrics_of_a_triangle",
    "impact_right_point_sum": "tests/unit/test_impact.py::test_integrate_is_exact_for_a_line_and_counts_a_dry_face_as_no_load",
    "impact_dry_face_nan": "tests/unit/test_impact.py::test_integrate_is_exact_for_a_line_and_counts_a_dry_face_as_no_load",
    "impact_short_window_allowed": "tests/unit/test_impact.py::test_impact_metrics_never_reached_and_a_window_below_the_step",
    "absorption_delay_half": "tests/unit/test_absorbers.py::test_design_tuning_lets_a_returning_wave_through_and_the_linear_theory_holds",
    "absorption_gain_filters_ignored": "tests/unit/test_absorbers.py::test_design_tuning_lets_a_returning_wave_through_and_the_linear_theory_holds",
    "absorption_delay_without_filter_lag": "tests/unit/test_absorbers.py::test_design_tuning_lets_a_returning_wave_through_and_the_linear_theory_holds",
    "absorption_history_not_saved": "tests/unit/test_absorbers.py::test_the_delay_history_round_trips_through_the_checkpoint",
    "absorption_probe_phase_unchecked": "tests/regression/test_flume_lab.py::test_bad_flume_input_is_one_line_and_exit_2",
    "piston_corner_kept_by_floor": "tests/unit/test_bodies.py::test_the_floor_under_a_piston_counts_its_horizontal_reaction_for_the_paddle",
    "corner_split_ignored": "tests/unit/test_bodies.py::test_pair_loads_are_the_fluids_reaction_to_the_body",
    "face_reads_behind": "tests/regression/test_bodies_run.py::test_a_gate_at_rest_holds_the_column_by_both_methods",
    "sensor_reads_behind": "tests/unit/test_deck_gauges.py::test_a_dry_face_of_a_thin_deck_does_not_read_the_water_behind_it",
    "sf_filter_at_bound_k": "tests/unit/test_stream_function_paddle.py::test_the_dispersive_correction_is_linear_theory_per_harmonic",
    "sf_open_flume_flux": "tests/unit/test_stream_function_paddle.py::test_the_motion_solves_the_paddles_flux_equation",
    "sf_ramp_skips_harmonics": "tests/unit/test_stream_function_paddle.py::test_the_signal_starts_at_rest_and_its_velocity_is_its_derivative",
    "wave_diffusion_0_11": "tests/regression/test_pins.py::test_the_wave_model_after_its_pinned_steps",
    "moved_body_never_rebinned": "tests/unit/test_neighbours.py::test_a_moved_body_rebins_the_solids_only_when_it_leaves_its_cells",
    "contact_skipped_too_soon": "tests/unit/test_bodies.py::test_a_free_body_comes_to_rest_on_the_floor",
    "walls_near_short": "tests/unit/test_neighbours.py::test_the_cells_near_walls_are_those_within_the_stencil_of_a_wall",
    "walls_near_inverted": "tests/unit/test_terms.py::test_repulsive_wall_force_pushes_within_r0_and_vanishes_beyond",
    "fill_gap_not_shared": "tests/unit/test_geometry.py::test_filled_beach_column_holds_the_water_between_face_and_surface",
    "fill_lowest_a_step_up": "tests/unit/test_geometry.py::test_filled_beach_column_holds_the_water_between_face_and_surface",
    "wave_model_unfilled": "tests/unit/test_geometry.py::test_the_wave_flume_holds_its_still_water_volume",
}

EXTRA = {m.name: m for m in [
    Mutation("sps_k_term_dropped", "sphwave_cli/sph/sps.py",
             "k23 = (2.0 / 3.0) * ci_delta2 * s_abs * s_abs", "k23 = 0.0 * ci_delta2",
             "SPS: Yoshizawa's k term dropped from the stress whatever CI is"),
    Mutation("delta_sph_factor_1", "sphwave_cli/sph/diffusion.py",
             "    return form.delta_hc * 2.0 * (rho_b - rho_a)", "    return form.delta_hc * 1.0 * (rho_b - rho_a)",
             "delta-SPH without its factor 2"),
    Mutation("tensile_n_2", "sphwave_cli/sph/tensile.py",
             "(term.r[p.i] + term.r[p.j]) * fab2 * fab2 * p.f",
             "(term.r[p.i] + term.r[p.j]) * fab2 * p.f",
             "tensile correction with n = 2 instead of 4"),
    Mutation("fluid_inside_beach", "sphwave_cli/setup/geometry.py",
             "keep = signed_distance(xy, np.asarray(w.points, float), w.solid) >= 0.5 * dx - 1e-12",
             "keep = signed_distance(xy, np.asarray(w.points, float), w.solid) >= -0.5 * dx - 1e-12",
             "fluid kept up to dx/2 inside a wall polyline (a beach)"),
    Mutation("render_swallows_no_gl", "sphwave_cli/cli.py",
             "    check_offscreen()\n    if quiet:",
             "    try:\n        check_offscreen()\n    except Exception:\n        return\n    if quiet:",
             "`sphwave render` exits 0 and draws nothing where OpenGL is missing"),
    Mutation("xsph_off_as_zero", "sphwave_cli/solver/simulation.py",
             "xsph=XSPH(ph.xsph_eps) if ph.xsph_eps is not None else Off(),",
             "xsph=XSPH(ph.xsph_eps or 0.0),",
             "XSPH off passed to the pair loop as 0.0 (computed, not compiled out)"),
]}
TIGHTENED = [
    ("kernel_outer_shape", "test_terms.py::test_pressure_gradient_of_a_linear_field",
     "test_terms.py::test_pressure_gradient_of_a_linear_field"),
    ("kernel_outer_shape", "test_terms.py::test_continuity_of_a_linear_velocity_field",
     "test_terms.py::test_continuity_of_a_linear_velocity_field"),
    ("eta_0_001", "test_terms.py::test_laminar_viscosity_of_a_parabolic_profile",
     "test_terms.py::test_laminar_viscosity_of_a_parabolic_profile"),
    ("sps_k_term_dropped", "test_terms.py::test_sps_removes_kinetic_energy_from_a_shear_flow",
     "test_terms.py::test_sps_removes_kinetic_energy_from_a_shear_flow"),
    ("sps_k_term_dropped", "test_terms.py::test_sps_stress_has_the_sign_of_the_strain_rate",
     "test_terms.py::test_sps_stress_has_the_sign_of_the_strain_rate"),
    ("delta_sph_factor_1", "test_terms.py::test_density_diffusion_smooths_a_density_bump",
     "test_terms.py::test_density_diffusion_smooths_a_density_bump"),
    ("tensile_n_2", "test_terms.py::test_tensile_correction_repels_close_pairs_only",
     "test_terms.py::test_tensile_correction_repels_close_pairs_only"),
    ("walls_not_hydrostatic", "test_physics.py::test_still_water_pressure_is_hydrostatic",
     "test_physics.py::test_still_water_pressure_is_hydrostatic"),
    ("walls_not_hydrostatic", "test_physics.py::test_still_water_stays_still",
     "test_physics.py::test_still_water_stays_still"),
    ("fluid_inside_beach", "test_case.py::test_shipped_cases_load",
     "test_case.py::test_shipped_case_sets_up_and_steps"),
    ("render_swallows_no_gl", "test_viz.py::test_render_without_opengl_is_a_one_line_error",
     "test_viz.py::test_render_without_opengl_is_a_one_line_error"),
    ("xsph_off_as_zero", "test_physics.py::test_paper_physics_switches_change_the_result",
     "test_switches.py::test_switched_off_terms_get_a_specialisation_of_their_own"),
    ("filter_every_60", "test_physics.py::test_coarse_dam_break_front_between_start_and_ritter",
     "test_pins.py"),
    ("sps_ci_zero", "test_physics.py::test_coarse_dam_break_front_between_start_and_ritter",
     "test_pins.py"),
]


def _node(test):
    """'test_terms.py::name' -> the path of that file under tests/ (unit or regression)."""
    file, _, name = test.partition("::")
    for sub in ("unit", "regression"):
        if (ROOT / "tests" / sub / file).exists() or sub == "regression":
            path = f"tests/{sub}/{file}"
            if (ROOT / path).exists() or subprocess.run(
                    ["git", "cat-file", "-e", f"{BEFORE}:{path}"], cwd=ROOT, capture_output=True).returncode == 0:
                return path + (f"::{name}" if name else "")
    raise SystemExit(f"no test file {file}")


def tightened(args):
    """Run each (mutation, old test, new test) of TIGHTENED; write OUT_tightened.md."""
    rows = []
    work = Path(tempfile.mkdtemp(prefix="sphwave-mutation-"))
    try:
        for name, old, new in TIGHTENED:
            m = _BY_NAME.get(name) or EXTRA[name]
            verdicts = []
            for rev, test in ((BEFORE, old), (None, new)):
                dest = work / "tree"
                shutil.rmtree(dest, ignore_errors=True)
                dest.mkdir()
                copy_tree(dest, rev)
                apply(dest, m)
                failed, passed, error, seconds = run_tests(dest, [_node(test)], args.threads,
                                                           args.timeout, work / "cache" / m.name)
                verdict = "ERROR" if error else "fails (caught)" if failed else "passes (missed)"
                verdicts.append(verdict)
                print(f"{name:24s} {'before' if rev else 'now':6s} {test:70s} {verdict} ({seconds:.0f} s)", flush=True)
                if error:
                    print(error, flush=True)
            rows.append((m, old, new, *verdicts))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    out = Path(args.out + "_tightened")
    lines = ["# Tightened tests and the bugs they now catch", "",
             f"`python scripts/mutation_check.py --tightened` on {platform.machine()} {cpu_model()}: each "
             f"bug alone on a copy of the tree, the test as it was at {BEFORE} against the test now.",
             "", f"| bug | change | test at {BEFORE} | result | test now | result |", "|---|---|---|---|---|---|"]
    for m, old, new, v_old, v_new in rows:
        lines.append(f"| {m.name} | {m.why} | `{old}` | {v_old} | `{new}` | {v_new} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


def copy_tree(dest: Path, tests_from: str | None):
    """The working tree (tracked and untracked, not ignored) into dest; with ``tests_from``,
    tests/ replaced by that revision's."""
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT,
                           check=True, capture_output=True).stdout.decode().split("\0")
    for rel in filter(None, files):
        src = ROOT / rel
        if not src.is_file():
            continue  # deleted but still in the index
        if tests_from and rel.startswith("tests/"):
            continue
        (dest / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dest / rel)
    if tests_from:
        archive = subprocess.run(["git", "archive", tests_from, "tests"], cwd=ROOT, check=True,
                                 capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)


def apply(dest: Path, m: Mutation):
    path = dest / m.path
    text = path.read_text()
    n = text.count(m.old)
    if n != 1:
        raise SystemExit(f"{m.name}: the text to change occurs {n} times in {m.path} (must be once)")
    path.write_text(text.replace(m.old, m.new))


def source_tag(dest: Path) -> str:
    """sphwave's numba cache folder name for the sources in ``dest``."""
    code = "from sphwave_cli._numba_cache import source_tag; print(source_tag())"
    return subprocess.run([sys.executable, "-c", code], cwd=dest, env=dict(os.environ, PYTHONPATH=str(dest)),
                          check=True, capture_output=True, text=True).stdout.strip()


def _module(path: str) -> str:
    """'sphwave_cli/sph/xsph.py' -> 'sphwave_cli.sph.xsph'."""
    return path[:-3].replace("/", ".").removesuffix(".__init__")


def _imports(text: str) -> set[str]:
    """The sphwave_cli modules a source imports (``from M import a, b`` counts M and M.a, M.b:
    a name may be a module)."""
    found = set()
    for line in re.findall(r"^\s*(?:from\s+(sphwave_cli[\w.]*)\s+import\s+\(?([\w\s,]*)|"
                           r"import\s+(sphwave_cli[\w.]*))", text, flags=re.M):
        module, names, plain = line
        if plain:
            found.add(plain)
        else:
            found.add(module)
            found.update(f"{module}.{n.strip()}" for n in names.split(",") if n.strip())
    return found


def jit_free(m: Mutation, dest: Path) -> bool:
    """Whether no compiled code can hold what the mutated file says, so that the control's
    compiled kernels serve the mutated tree: a case file, or a module that defines no compiled
    code (no ``njit``, ``overload`` or jitable helper) and that no module defining some imports,
    directly or through others. (Numba keys a
    cached kernel on its own source file only: a kernel that inlines a term's ``overload``
    from another file, or reads a constant of another module, would load from the control's
    cache unchanged, and the mutation would seem to survive.)"""
    if m.path.endswith(".toml"):
        return True
    sources = {_module(str(f.relative_to(dest))): f.read_text()
               for f in (dest / "sphwave_cli").rglob("*.py")}

    def compiles(text):  # defines compiled code: a kernel, an overload, a jitable helper
        return any(word in text for word in ("njit", "overload", "jitable", "numba.jit"))

    if compiles(sources[_module(m.path)]):
        return False
    reached, frontier = {_module(m.path)}, [_module(m.path)]
    while frontier:  # every module that imports the mutated one, through any chain
        target = frontier.pop()
        for name, text in sources.items():
            if name not in reached and target in _imports(text):
                if compiles(text):
                    return False
                reached.add(name)
                frontier.append(name)
    return True


def run_tests(dest: Path, tests, threads, timeout, cache: Path, first_failure=False):
    """Run pytest on the copy; (failed test ids, passed count, error text, seconds). With
    ``first_failure`` it stops at the first failing test (a caught mutation then costs only
    the compiling its catcher needs)."""
    env = dict(os.environ, PYTHONPATH=str(dest), NUMBA_CACHE_DIR=str(cache),
               NUMBA_NUM_THREADS=str(threads), PYTHONDONTWRITEBYTECODE="1")
    junit = dest / "junit.xml"
    present = [t for t in tests if (dest / t.split("::")[0]).exists()]
    # one process (-n 0): the copy's numba cache, warmed once, serves every mutation's run
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-m", "not slow",
           "-n", "0", f"--junitxml={junit}", *(["-x"] if first_failure else []), *present]
    t0 = time.time()
    try:
        proc = subprocess.run(cmd, cwd=dest, env=env, capture_output=True, text=True, timeout=timeout)
        out = proc.stdout + proc.stderr
    except subprocess.TimeoutExpired:
        return ["(timed out)"], 0, f"timed out after {timeout} s", time.time() - t0
    seconds = time.time() - t0
    failed, passed = [], 0
    if junit.exists():
        for case in ET.parse(junit).getroot().iter("testcase"):
            parts = case.get("classname", "").split(".")
            module = [p for p in parts if p.startswith("test_")][-1:] or parts[-1:]
            cls = [parts[-1]] if parts and parts[-1][:1].isupper() else []
            name = "::".join(module + cls + [case.get("name")])
            if case.find("failure") is not None or case.find("error") is not None:
                failed.append(name)
            elif case.find("skipped") is None:
                passed += 1
    error = "" if failed or proc.returncode in (0, 1) else out[-2000:]
    return failed, passed, error, seconds


def short(test_id):
    return test_id


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", help="comma-separated mutation names")
    ap.add_argument("--list", action="store_true", help="list the mutations and stop")
    ap.add_argument("--tests", help="comma-separated test files (default: %s)" % ", ".join(DEFAULT_TESTS))
    ap.add_argument("--tests-from", help="take tests/ from this git revision")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--timeout", type=int, default=1800, help="seconds per test run")
    ap.add_argument("--no-control", action="store_true", help="skip the control run")
    ap.add_argument("--first-failure", action="store_true",
                    help="stop each mutation's tests at the first failure (pytest -x): the "
                         "verdict names the test that caught it, in a fraction of the time")
    ap.add_argument("--out", default=str(ROOT / "bench" / "mutations"))
    ap.add_argument("--merge", metavar="CSV[=LABEL],...",
                    help="no runs: one table (OUT.md, OUT.csv) of every mutation of the catalogue "
                         "from these results (a later file's verdict replaces an earlier's), "
                         "each row labelled with its file's LABEL (say, the commit it ran at)")
    ap.add_argument("--tightened", action="store_true",
                    help=f"run the bugs of TIGHTENED against each tightened test as it was at {BEFORE} "
                         "and as it is now -> OUT_tightened.md")
    args = ap.parse_args()
    if args.merge:
        return merge(args)
    if args.tightened:
        tightened(args)
        return 0
    chosen = MUTATIONS
    if args.only:
        names = args.only.split(",")
        unknown = set(names) - {m.name for m in MUTATIONS}
        if unknown:
            raise SystemExit(f"unknown mutation(s): {', '.join(sorted(unknown))}")
        chosen = [_BY_NAME[name] for name in dict.fromkeys(names)]  # in the order given
    if args.list:
        for m in MUTATIONS:
            print(f"{m.name:28s} {m.path}: {m.why}")
        return 0
    tests = args.tests.split(",") if args.tests else DEFAULT_TESTS
    rows = []
    started = time.time()
    runs = ([None] if not args.no_control else []) + chosen
    # one fixed folder for the copies (numba's cache is keyed on the source's path), removed at
    # the end; the control's compiled kernels are kept for the jit-free mutations
    work = Path(tempfile.mkdtemp(prefix="sphwave-mutation-"))
    dest = work / "tree"
    control_cache = None
    try:
        for m in runs:
            shutil.rmtree(dest, ignore_errors=True)
            dest.mkdir()
            copy_tree(dest, args.tests_from)
            cache = work / "cache" / (m.name if m else "control")
            if m is not None:
                apply(dest, m)
                if control_cache is not None and jit_free(m, dest):
                    shutil.copytree(control_cache, cache / source_tag(dest))
            # the mutation's own tests first: with --first-failure its catcher comes early
            own = list(dict.fromkeys((m.tests + [CATCHERS[m.name].split("::")[0]]) if m else []))
            failed, passed, error, seconds = run_tests(
                dest, own + [t for t in tests if t not in own], args.threads, args.timeout, cache,
                first_failure=args.first_failure and m is not None)
            if m is None:
                control_cache = cache / source_tag(dest)
            report(m, failed, passed, error, seconds, rows)
            # written after every run, so that a run stopped part way keeps its verdicts
            write(args, tests, rows, time.time() - started, quiet=True)
            if m is None and rows[-1][1] != "passes":
                print("the control run does not pass: stopping", flush=True)
                break
    finally:
        shutil.rmtree(work, ignore_errors=True)
    write(args, tests, rows, time.time() - started)
    return 0


def _failing(text):
    """The failing test ids of a results CSV's row (joined by spaces; an id may hold spaces in
    its parameters, so split before each ``test_<file>::``)."""
    return [t for t in re.split(r" (?=test_\w+::)", text) if t]


def merge(args):
    """One table of the whole catalogue from results CSVs (``--merge``): each mutation's latest
    verdict, with the run it came from; a mutation no file holds is listed as not run."""
    sources, latest, controls = [], {}, []
    for item in args.merge.split(","):
        path, _, label = item.partition("=")
        label = label or Path(path).stem
        sources.append((path, label))
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                row["run"] = label
                if row["mutation"] == "control":
                    controls.append(row)
                else:
                    latest[row["mutation"]] = row
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    cols = ["mutation", "file", "change", "verdict", "failed", "passed", "seconds", "run",
            "failing_tests"]
    rows = []
    for m in MUTATIONS:
        row = latest.get(m.name) or {"mutation": m.name, "file": m.path, "change": m.why,
                                     "verdict": "not run", "failed": "", "passed": "",
                                     "seconds": "", "run": "", "failing_tests": ""}
        rows.append(row)
    with open(out.with_suffix(".csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for row in controls + rows:
            w.writerow([row.get(c, "") for c in cols])
    counts = {}
    for row in rows:
        counts[row["verdict"]] = counts.get(row["verdict"], 0) + 1
    total_s = sum(float(r["seconds"] or 0) for r in controls + rows)
    cmd = "python scripts/mutation_check.py " + " ".join(sys.argv[1:])
    lines = ["# Mutation check: the whole catalogue", "",
             f"`{cmd.strip()}`: the {len(MUTATIONS)} mutations of the catalogue, each alone on a "
             "copy of the tree with its own numba cache and the tests it names (caught = at least "
             "one of them fails), from these runs:", ""]
    lines += [f"- `{label}`: `{path}`" for path, label in sources]
    lines += ["", "Controls (no edit; must pass): " + "; ".join(
        f"{r['run']} {r['verdict']} ({r['passed']} passed, {r['seconds']} s)" for r in controls)
              + f". Seconds in all: {total_s:.0f} ({total_s / 3600:.1f} h of one core).", "",
              "Verdicts: " + ", ".join(f"{n} {v}" for v, n in sorted(counts.items())) + ".", "",
              "| mutation | file | change | verdict | seconds | run | failing tests |",
              "|---|---|---|---|---|---|---|"]
    for row in rows:
        failing = _failing(row["failing_tests"])
        names = ", ".join(f"`{t}`" for t in failing[:4]) + (
            f" and {len(failing) - 4} more" if len(failing) > 4 else "")
        lines.append(f"| {row['mutation']} | `{row['file']}` | {row['change']} | {row['verdict']} "
                     f"| {row['seconds']} | {row['run']} | {names or '-'} |")
    left = [r["mutation"] for r in rows if r["verdict"] != "caught"]
    lines += ["", f"Not caught: {', '.join(left) if left else 'none'}."]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines[:12]))
    print(f"wrote {out.with_suffix('.md')} and .csv")
    return 0


def report(m, failed, passed, error, seconds, rows):
    name = m.name if m else "control (no edit)"
    verdict = ("ERROR" if error else "caught" if failed else "survived") if m else (
        "ERROR" if error or failed else "passes")
    print(f"{name:28s} {verdict:8s} {len(failed):3d} failed {passed:4d} passed  {seconds:6.0f} s  "
          + " ".join(short(f) for f in failed[:4]) + (" ..." if len(failed) > 4 else ""), flush=True)
    if error:
        print(error, flush=True)
    rows.append((m, verdict, failed, passed, seconds, error))


def write(args, tests, rows, total, quiet=False):
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out.with_suffix(".csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["mutation", "file", "change", "verdict", "failed", "passed", "seconds", "failing_tests"])
        for m, verdict, failed, passed, seconds, _ in rows:
            w.writerow([m.name if m else "control", m.path if m else "", m.why if m else "",
                        verdict, len(failed), passed, f"{seconds:.0f}", " ".join(failed)])
    cmd = "python scripts/mutation_check.py " + " ".join(a for a in sys.argv[1:])
    load = os.getloadavg()
    lines = [
        "# Mutation check",
        "",
        f"`{cmd.strip()}` on {platform.machine()} {cpu_model()}, {os.cpu_count()} cores, numba threads "
        f"{args.threads}, load {load[0]:.1f} at the end; {total / 60:.0f} min in all.",
        "",
        "Each mutation alone, on a copy of the working tree with its own numba cache; tests run: "
        + ", ".join(f"`{t}`" for t in tests) + (f" (as of {args.tests_from})" if args.tests_from else "")
        + " (default tier, `-m 'not slow'`"
        + ("; each mutation's tests stop at the first failure, `-x`, so a caught one names the "
           "test that caught it" if args.first_failure else "")
        + "). Caught = at least one test fails.",
        "",
        "| mutation | file | change | verdict | seconds | failing tests |",
        "|---|---|---|---|---|---|",
    ]
    for m, verdict, failed, passed, seconds, error in rows:
        names = ", ".join(f"`{short(t)}`" for t in failed[:6]) + (f" and {len(failed) - 6} more" if len(failed) > 6 else "")
        if m is None:
            lines.append(f"| control | | no edit | {verdict} ({passed} passed) | {seconds:.0f} | {names} |")
        else:
            lines.append(f"| {m.name} | `{m.path}` | {m.why} | {verdict} | {seconds:.0f} "
                         f"| {names or ('-' if not error else 'error')} |")
    survivors = [m.name for m, v, *_ in rows if m is not None and v == "survived"]
    lines += ["", f"Survivors: {', '.join(survivors) if survivors else 'none'}."]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    if not quiet:
        print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
