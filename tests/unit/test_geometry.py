"""Particles of the shipped geometries: counts, spacing, wall layers, hydrostatic start."""
import numpy as np
import pytest

from conftest import CASES
from sphwave_cli.case import load_case
from sphwave_cli.particles import Kind
from sphwave_cli.setup.geometry import build_scene, polyline_wall, signed_distance
from sphwave_cli.sph.eos import tait_density


def test_paper_dam_break_particles():
    case = load_case(CASES / "dambreak.toml")
    scene = build_scene(case)
    p = scene.particles
    fluid, wall = p.kind == Kind.FLUID, p.kind == Kind.WALL
    assert fluid.sum() == 20000  # 100 x 200, the paper's count
    assert scene.derived.h == pytest.approx(0.013) and scene.derived.r0 == 0.01
    assert scene.derived.D == pytest.approx(4 * 9.81 * 2.0)
    # fluid centres dx/2 inside the walls: the closest fluid-wall distance is exactly dx = r0
    fx, fy = p.x[fluid], p.y[fluid]
    assert fx.min() == pytest.approx(0.005) and fy.min() == pytest.approx(0.005)
    wx, wy = p.x[wall], p.y[wall]
    assert sorted(set(np.round(wx[wx < 0], 6))) == [-0.035, -0.025, -0.015, -0.005]  # 4 layers
    # Eq. 15 density for fluid, hydrostatic for the left wall beside it
    np.testing.assert_allclose(p.rho[fluid], tait_density(1000 * 9.81 * (2.0 - fy), 1000, 100, 7))
    left = wall & (p.x < 0) & (p.y > 0) & (p.y < 2)
    np.testing.assert_allclose(p.rho[left], tait_density(1000 * 9.81 * (2.0 - p.y[left]), 1000, 100, 7))
    far = wall & (p.x > 4)
    assert np.all(p.rho[far] == 1000.0)
    assert np.all(p.mass == pytest.approx(0.1))


def test_polyline_wall_spacing_and_side():
    pts = np.array([[0.0, 0.0], [2.0, 0.0], [4.0, 1.0]])
    layers = polyline_wall(pts, 3, "right", 0.05)
    # walking from (0,0) to the right, "right" is below the line
    assert layers[:, 1].max() < 1.0 and np.all(layers[layers[:, 0] < 1.9, 1] < 0)
    d = signed_distance(layers, pts, "right")
    assert np.all(d < 0)  # all on the solid side
    assert signed_distance(np.array([[1.0, 0.5]]), pts, "right")[0] == pytest.approx(0.5)


def test_beach_removes_fluid_under_it(tmp_path):
    text = (CASES / "still_water.toml").read_text() + """
[[geometry.walls]]
points = [[1.0, 0.0], [2.0, 0.5]]
layers = 3
"""
    path = tmp_path / "beach.toml"
    path.write_text(text)
    scene = build_scene(load_case(path))
    p = scene.particles
    fluid = p.kind == Kind.FLUID
    slope_y = (p.x[fluid] - 1.0) * 0.5
    assert np.all(p.y[fluid] - slope_y > 0.0)  # no fluid under the beach
    n_full = int(2.0 / 0.025) * int(1.0 / 0.025)
    assert n_full - fluid.sum() == pytest.approx(0.25 * n_full * 0.5 / 1.0, rel=0.1)


def _beach_scene(tmp_path, points, fill=True, extra=""):
    text = (CASES / "still_water.toml").read_text() + f"""
[[geometry.walls]]
points = {points}
layers = 3
""" + extra
    path = tmp_path / "beach.toml"
    path.write_text(text)
    return build_scene(load_case(path, [f"particles.fill_slopes={str(fill).lower()}"]))


def test_filled_beach_column_holds_the_water_between_face_and_surface(tmp_path):
    """Above a 1:2 beach from (1, 0) to (2, 0.5), each lattice column's particles (their heights,
    area dx x spacing) add up to the water between the face, y = (x - 1) / 2, and the surface
    at 1 m; the lowest one stands half its spacing above the face. Off the beach (x < 1) and
    without fill_slopes the lattice is what it was."""
    dx = 0.025
    scene = _beach_scene(tmp_path, "[[1.0, 0.0], [2.0, 0.5]]")
    p = scene.particles
    fluid = p.kind == Kind.FLUID
    x, y, spacing = p.x[fluid], p.y[fluid], p.mass[fluid] / (1000.0 * dx)
    columns = np.unique(x)
    assert len(columns) == 80
    checked = 0
    for xc in columns:
        col = x == xc
        face = max(0.0, (xc - 1.0) * 0.5)
        if xc < 1.0:
            np.testing.assert_allclose(spacing[col], dx)
            np.testing.assert_allclose(np.sort(y[col]), (np.arange(40) + 0.5) * dx)
            continue
        assert spacing[col].sum() == pytest.approx(1.0 - face, abs=1e-12)
        low = np.argmin(y[col])
        assert y[col][low] - face == pytest.approx(0.5 * spacing[col][low], abs=1e-12)
        assert 0.875 * dx - 1e-12 <= spacing[col].min() and spacing[col].max() <= 7 / 6 * dx + 1e-12
        checked += 1
    assert checked == 40
    # the whole water: 2 m x 1 m less the beach's triangle under it, 0.25 m2
    assert (spacing * dx).sum() == pytest.approx(2.0 - 0.25, abs=1e-12)
    unfilled = _beach_scene(tmp_path, "[[1.0, 0.0], [2.0, 0.5]]", fill=False).particles
    uf = unfilled.kind == Kind.FLUID
    np.testing.assert_allclose(unfilled.mass[uf], 1000.0 * dx * dx)
    # without the fill the strip next to the face is missing: dx/2 on average, 40 columns
    missing = 2.0 - 0.25 - uf.sum() * dx * dx
    assert missing == pytest.approx(40 * dx * 0.5 * dx, rel=0.15)


def test_fill_leaves_steep_walls_and_fluid_clear_of_the_face_alone(tmp_path):
    """A 2:1 wall (steeper than 1:1) is cut as before, and a block whose bottom stands above
    the beach (no gap at the face) keeps its lattice."""
    dx = 0.025
    steep = _beach_scene(tmp_path, "[[1.5, 0.0], [2.0, 1.0]]").particles
    f = steep.kind == Kind.FLUID
    np.testing.assert_allclose(steep.mass[f], 1000.0 * dx * dx)
    raised = _beach_scene(tmp_path, "[[1.0, -0.5], [2.0, -0.4]]").particles
    f = raised.kind == Kind.FLUID
    np.testing.assert_allclose(raised.mass[f], 1000.0 * dx * dx)
    assert f.sum() == 80 * 40


def test_the_wave_flume_holds_its_still_water_volume():
    """cases/regular_wave.toml (wave model: fill_slopes on): its fluid's area is the water's,
    6 m x 0.5 m of flat bed plus the 1:10 beach's 5 m under the still water, 1.25 m2, short by
    the shoreline's wedge where the water is thinner than dx (no lattice point there: 10 dx
    long, dx / 2 x 10 dx). The bare lattice lacks the strip of dx/2 along the 5 m of beach as
    well."""
    case = load_case(CASES / "regular_wave.toml")
    dx = case.particles.dx
    assert case.particles.fill_slopes
    p = build_scene(case).particles
    fluid = p.kind == Kind.FLUID
    water = 6.0 * 0.5 + 0.5 * 5.0 * 0.5
    area = float(np.sum(p.mass[fluid]) / 1000.0)  # the sum of dx x spacing
    wedge = 0.5 * (dx / 0.1) * dx
    assert water - area == pytest.approx(wedge, rel=0.1)
    lattice = build_scene(load_case(CASES / "regular_wave.toml", ["particles.fill_slopes=false"]))
    n = int(np.count_nonzero(lattice.particles.kind == Kind.FLUID))
    assert water - n * dx * dx == pytest.approx(5.0 * 0.5 * dx + wedge, rel=0.05)
