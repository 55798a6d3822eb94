"""Pressure-extrapolated (Adami) walls: the wall state against its definition and the
hydrostatic answer, for both kernels."""

import numpy as np
import pytest

from conftest import lattice
from pairloop import extrapolated_walls
from sphwave_cli.sph.eos import tait_pressure
from sphwave_cli.sph.kernels import CubicSpline, WendlandC2

DX = 0.01
RHO0 = 1000.0
C = 20.0
B = RHO0 * C * C / 7.0
G = 9.81
KERNELS = {"cubic": (CubicSpline(), 1.3), "wendland": (WendlandC2(), 2.0)}


def tank_corner(h_factor):
    """Fluid 20 x 15 spacings over a 4-layer floor, beside a 4-layer left wall."""
    fx, fy = lattice(20, 15, DX)
    bx, by = lattice(24, 4, DX, x0=-4 * DX, y0=-4 * DX)
    lx, ly = lattice(4, 15, DX, x0=-4 * DX)
    x = np.concatenate([fx, bx, lx])
    y = np.concatenate([fy, by, ly])
    kind = np.concatenate([np.zeros(fx.size), np.ones(bx.size + lx.size)]).astype(np.int64)
    h = np.full(x.size, h_factor * DX)
    return x, y, kind, h


def extrapolate(kernel, x, y, kind, h, pressure, rho, vx=None, vy=None, gravity=(0.0, -G),
                paddle_ax=0.0, clamp=False, no_slip=True):
    n = x.size
    vx = np.zeros(n) if vx is None else vx
    vy = np.zeros(n) if vy is None else vy
    mass = np.full(n, RHO0 * DX * DX)
    out = extrapolated_walls(kernel, x, y, vx, vy, rho, kind, pressure, h, mass, gravity=gravity,
                             paddle_ax=paddle_ax, rho0=RHO0, tait_b=B, inv_gamma=1.0 / 7.0,
                             clamp=clamp, no_slip=no_slip)
    out.update(mass=mass, solids=np.flatnonzero(kind != 0))
    return out


@pytest.mark.parametrize("name", list(KERNELS))
def test_hydrostatic_pressure_is_extrapolated_exactly(name):
    """With p_f = rho0 g (H - y_f) and rho_f = rho0 the numerator is rho0 g (H - y_w) sum W:
    every wall particle with fluid in reach gets its own hydrostatic pressure, however
    one-sided its kernel sum (the floor, the wall, the corner). The plain Shepard average of
    the fluid pressure (the same without the g term) would be low by rho0 g (y_f - y_w)."""
    kernel, hf = KERNELS[name]
    x, y, kind, h = tank_corner(hf)
    depth = 15 * DX
    fluid = kind == 0
    p = np.where(fluid, RHO0 * G * (depth - y), 0.0)
    out = extrapolate(kernel, x, y, kind, h, p, np.full(x.size, RHO0))
    s = out["solids"]
    reached = np.array([np.any(fluid & (np.hypot(x - x[i], y - y[i]) < 2 * h[i])) for i in s])
    want = RHO0 * G * (depth - y[s])
    np.testing.assert_allclose(out["p"][s][reached], want[reached], rtol=1e-10)
    assert np.all(out["p"][s][~reached] == 0.0) and np.all(out["rho"][s][~reached] == RHO0)
    # the fluid is left alone
    np.testing.assert_array_equal(out["p"][fluid], p[fluid])


def test_density_volume_and_pressure_term_follow_the_eos():
    kernel, hf = KERNELS["wendland"]
    x, y, kind, h = tank_corner(hf)
    fluid = kind == 0
    p = np.where(fluid, RHO0 * G * (0.15 - y), 0.0)
    out = extrapolate(kernel, x, y, kind, h, p, np.full(x.size, RHO0))
    s = out["solids"]
    back = np.array([tait_pressure(r, RHO0, B, 7.0, 7) for r in out["rho"][s]])
    np.testing.assert_allclose(back, out["p"][s], rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(out["pterm"][s], out["p"][s] / out["rho"][s] ** 2, rtol=1e-14)
    np.testing.assert_allclose(out["vol"][s], out["mass"][s] / out["rho"][s], rtol=1e-14)


def test_paddle_acceleration_enters_as_minus_a_dot_x():
    """A paddle column left of still fluid (no gravity) at uniform pressure P: accelerating
    into the fluid at a raises its pressure by a rho0 (x_f - x_w), Shepard-averaged over the
    neighbours; the fixed wall below is unaffected."""
    kernel, hf = KERNELS["cubic"]
    x, y, kind, h = tank_corner(hf)
    kind = np.where((kind == 1) & (x < 0) & (y > 0), 2, kind)  # the left wall becomes a paddle
    fluid = kind == 0
    P, a = 500.0, 2.0
    p = np.where(fluid, P, 0.0)
    rest = extrapolate(kernel, x, y, kind, h, p, np.full(x.size, RHO0), gravity=(0.0, 0.0))
    moving = extrapolate(kernel, x, y, kind, h, p, np.full(x.size, RHO0), gravity=(0.0, 0.0),
                         paddle_ax=a)
    checked = 0
    for i in np.flatnonzero(kind == 2):
        r = np.hypot(x - x[i], y - y[i])
        near = fluid & (r < 2 * h[i])
        if not near.any():
            continue
        checked += 1
        q = r[near] / h[i]
        w = np.where(q < 1, 1 - 1.5 * q ** 2 + 0.75 * q ** 3, 0.25 * (2 - q) ** 3)
        mean_x = (w * x[near]).sum() / w.sum()
        assert moving["p"][i] == pytest.approx(P + a * RHO0 * (mean_x - x[i]), rel=1e-10)
        assert rest["p"][i] == pytest.approx(P, rel=1e-12)
    assert checked >= 15 * 2  # the two columns within 2h of the fluid
    floor = (kind == 1) & (y < 0)
    np.testing.assert_array_equal(moving["p"][floor], rest["p"][floor])


def test_no_slip_mirrors_the_fluid_velocity_and_clamp_keeps_pressure_non_negative():
    kernel, hf = KERNELS["wendland"]
    x, y, kind, h = tank_corner(hf)
    fluid = kind == 0
    vx = np.where(fluid, 0.7, 0.0)
    vy = np.where(fluid, -0.2, 0.0)
    suction = np.where(fluid, -300.0, 0.0)
    free = extrapolate(kernel, x, y, kind, h, suction, np.full(x.size, RHO0), vx=vx, vy=vy,
                       gravity=(0.0, 0.0))
    clamped = extrapolate(kernel, x, y, kind, h, suction, np.full(x.size, RHO0), vx=vx, vy=vy,
                          gravity=(0.0, 0.0), clamp=True)
    s = free["solids"]
    reached = free["p"][s] != 0.0
    assert reached.sum() > 50
    np.testing.assert_allclose(free["p"][s][reached], -300.0, rtol=1e-12)
    assert np.all(clamped["p"][s] == 0.0) and np.all(clamped["rho"][s] == RHO0)
    # 2 u_wall - u_fluid with the wall at rest: minus the fluid's (uniform) velocity
    ns = free["no_slip"]
    np.testing.assert_allclose(ns[0][s][reached], -0.7, rtol=1e-12)
    np.testing.assert_allclose(ns[1][s][reached], 0.2, rtol=1e-12)
