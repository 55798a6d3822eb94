"""The Shepard density filter against its definition and its analytic properties."""
import numpy as np
import pytest

from conftest import CASES, lattice
from sphwave_cli.case import load_case
from sphwave_cli.setup.geometry import build_scene
from sphwave_cli.solver.density_filter import shepard_filter
from sphwave_cli.solver.simulation import Simulation
from sphwave_cli.sph.kernels import kernel_w
from sphwave_cli.sph.neighbours import CellGrid

DX = 0.01
H = 1.3 * DX
RHO0 = 1000.0


def filtered(x, y, rho, kind, h, mass, reach=2):
    n = len(x)
    pad = 3 * h.max()
    grid = CellGrid((x.min() - pad, x.max() + pad, y.min() - pad, y.max() + pad), 2 * h.max(), n,
                    reach=reach)
    grid.build(x, y)
    out = np.empty(n)
    shepard_filter(x, y, rho, mass, h, kind, grid.cell, grid.start, grid.index, grid.ncx,
                   grid.ncy, grid.reach, out)
    return out


def reference(x, y, rho, kind, h, mass):
    """sum_b m_b W_ab / sum_b (m_b / rho_b) W_ab over every particle b, for the fluid (O(N^2))."""
    out = rho.copy()
    for a in np.nonzero(kind == 0)[0]:
        hab = 0.5 * (h[a] + h)
        r = np.hypot(x[a] - x, y[a] - y)
        w = np.array([kernel_w(ri, hi) for ri, hi in zip(r, hab)])
        out[a] = (mass * w).sum() / (mass / rho * w).sum()
    return out


@pytest.fixture(scope="module")
def fluid_over_wall():
    """Fluid over a wall strip, with paddle-like particles of their own h at the left."""
    x, y = lattice(20, 20, DX)
    kind = np.where(y < 3 * DX, 1, 0).astype(np.int64)
    kind[(x < 2 * DX) & (y >= 3 * DX)] = 2
    h = np.where(kind == 2, 0.3 * DX, H)
    mass = np.full(x.size, RHO0 * DX * DX)
    return x, y, kind, h, mass


def test_matches_the_definition(fluid_over_wall):
    x, y, kind, h, mass = fluid_over_wall
    rng = np.random.default_rng(5)
    x = x + rng.normal(0, 0.1 * DX, x.size)
    y = y + rng.normal(0, 0.1 * DX, x.size)
    rho = RHO0 * (1 + rng.normal(0, 0.01, x.size))
    mass = mass * (1 + rng.uniform(-0.1, 0.1, x.size))
    for reach in (1, 2):
        np.testing.assert_allclose(filtered(x, y, rho, kind, h, mass, reach),
                                   reference(x, y, rho, kind, h, mass), rtol=1e-12)


def test_keeps_a_uniform_density_everywhere(fluid_over_wall):
    """Exact at the free surface and beside the walls too: the normalisation removes the
    truncated kernel."""
    x, y, kind, h, mass = fluid_over_wall
    rho = np.full(x.size, 1003.7)
    np.testing.assert_allclose(filtered(x, y, rho, kind, h, mass), 1003.7, rtol=1e-13)


def test_damps_particle_scale_noise_and_leaves_walls_alone(fluid_over_wall):
    x, y, kind, h, mass = fluid_over_wall
    checker = np.where((np.round(x / DX - 0.5) + np.round(y / DX - 0.5)) % 2 == 0, 1.0, -1.0)
    rho = RHO0 * (1 + 0.01 * checker)
    out = filtered(x, y, rho, kind, h, mass)
    fluid = kind == 0
    inner = fluid & (x > 6 * DX) & (x < 14 * DX) & (y > 7 * DX) & (y < 16 * DX)
    before = np.abs(rho[inner] - RHO0).max()
    after = np.abs(out[inner] - out[inner].mean()).max()
    assert after < 0.2 * before  # the checkerboard is mostly averaged away
    assert out[inner].mean() == pytest.approx(RHO0, rel=1e-4)
    np.testing.assert_array_equal(out[~fluid], rho[~fluid])


def test_keeps_the_hydrostatic_start():
    """On the still-water start (Eq. 15 density) one pass moves no fluid density by more than
    0.01 % (the bias at the surface, where the neighbours are all deeper, is O(h^2))."""
    case = load_case(CASES / "still_water.toml", ["particles.dx=0.05"])
    p = build_scene(case).particles
    out = filtered(p.x, p.y, p.rho, p.kind, p.h, p.mass)
    fluid = p.kind == 0
    assert np.abs(out[fluid] / p.rho[fluid] - 1).max() < 1e-4


def test_simulation_filters_every_n_steps_only():
    """The fluid density after a filter step is the filter's output; a run with the filter off
    differs from one with it on only from the first filter step on."""
    case_on = load_case(CASES / "dambreak_coarse.toml", ["physics.density_filter_every=5"])
    case_off = load_case(CASES / "dambreak_coarse.toml", ["physics.density_filter=none"])
    on, off = Simulation(case_on, build_scene(case_on)), Simulation(case_off, build_scene(case_off))
    assert on.physics.filter_every == 5 and off.physics.filter_every == 0
    for _ in range(5):
        on.step()
        off.step()
    # steps 0-4: no filter pass yet, and the Euler steps are the same (step 0 only)
    np.testing.assert_array_equal(on.fields()["rho"], off.fields()["rho"])
    fluid = on.kind == 0
    want = filtered(on.x, on.y, on.rho, on.kind, on.h, on.mass)
    on._filter_density()
    np.testing.assert_allclose(on.rho[fluid], want[fluid], rtol=1e-13)
