"""Bodies: motions against their closed forms, rigid placement, the parts a case makes, the
bodies at every stage of each integrator, and the loads' reduction."""
import math

import numpy as np
import pytest

from conftest import CASES
from sphwave_cli.case import load_case
from sphwave_cli.motions import RigidState
from sphwave_cli.motions.lift import Lift
from sphwave_cli.motions.table import Table, read_table
from sphwave_cli.motions.wavemaker import Flap
from sphwave_cli.particles import Kind
from sphwave_cli.setup.geometry import build_scene
from sphwave_cli.solver.bodies import FRAME_FIELDS, BodyLayout, new_frame, place_bodies


# ------------------------------------------------------------------------------ motions

def test_lift_law():
    """Uniform acceleration to the speed, then the speed, then a stop: the kinematics by hand."""
    lift = Lift(speed=3.0, accel_time=0.02, start=0.1, travel=0.5)
    a = 3.0 / 0.02
    assert lift.state(0.05) == RigidState()
    s = lift.state(0.11)
    assert (s.dy, s.v, s.ay) == pytest.approx((0.5 * a * 0.01 ** 2, a * 0.01, a))
    s = lift.state(0.2)  # 0.02 s accelerating (0.03 m), then 0.08 s at 3 m/s
    assert (s.dy, s.v, s.ay) == pytest.approx((0.03 + 0.24, 3.0, 0.0))
    s = lift.state(1.0)
    assert (s.dy, s.v) == (0.5, 0.0)
    assert lift.max_speed(1.0, 0.0) == pytest.approx(3.0)
    assert lift.travel(1.0)[1] == (0.0, 0.5)


def test_table_motion_passes_its_rows_with_spline_rates(tmp_path):
    t = np.linspace(0.0, 2.0, 41)
    x = 0.1 * np.sin(np.pi * t) ** 2
    y = 0.02 * t ** 3
    angle = 5.0 * np.sin(np.pi * t / 2.0) ** 2
    path = tmp_path / "motion.csv"
    path.write_text("time,x,y,angle_deg\n" + "".join(f"{a},{b},{c},{d}\n"
                                                   for a, b, c, d in zip(t, x, y, angle)))
    table = Table(read_table(path))
    for k in (0, 7, 20, 40):
        s = table.state(t[k])
        assert (s.dx, s.dy, s.angle) == pytest.approx((x[k], y[k], math.radians(angle[k])),
                                                      abs=1e-12)
    # the rates are the spline's derivatives: against the exact ones of the smooth motion
    s = table.state(0.73)
    assert s.u == pytest.approx(0.1 * np.pi * np.sin(2 * np.pi * 0.73), rel=2e-3)
    assert s.v == pytest.approx(0.06 * 0.73 ** 2, rel=2e-3)
    assert s.ax == pytest.approx(0.2 * np.pi ** 2 * np.cos(2 * np.pi * 0.73), rel=2e-2)
    # beyond its last row it holds still there
    s = table.state(3.0)
    assert (s.u, s.v, s.omega) == (0.0, 0.0, 0.0) and s.dy == pytest.approx(0.16)


@pytest.mark.parametrize("text, why", [
    ("", "is empty"),
    ("t,x,y,angle_deg\n0,0,0,0\n1,0,0,0\n", "must start with the header"),
    ("time,x,y,angle_deg\n0,0,0,0\n1,0,zero,0\n", "line 3: not a number"),
    ("time,x,y,angle_deg\n0,0,0,0\n1,0,0,0\n1,0,0,0\n", "line 4: time must increase"),
    ("time,x,y,angle_deg\n0,0.1,0,0\n1,0,0,0\n", "the first row must be the rest position"),
    ("time,x,y,angle_deg\n0,0,0,0\n", "at least two rows"),
])
def test_bad_tables_are_refused_naming_the_line(tmp_path, text, why):
    path = tmp_path / "m.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=why):
        read_table(path)


def test_flap_face_crosses_the_still_water_at_the_signal():
    class Signal:
        def state(self, t):
            return 0.05 * math.sin(t), 0.05 * math.cos(t)

    flap = Flap(Signal(), lever=0.5)
    t = 0.8
    s = flap.state(t)
    # the face, rotated about the hinge by the angle, crosses y = lever at x = X(t)
    assert 0.5 * math.tan(-s.angle) == pytest.approx(0.05 * math.sin(t))
    # omega is d(angle)/dt: against a central difference of the angle
    d = 1e-6
    assert s.omega == pytest.approx((flap.state(t + d).angle - flap.state(t - d).angle) / (2 * d),
                                    rel=1e-6)


# ------------------------------------------------------------------------------ placement

def test_particles_are_placed_rigidly():
    """Any frame: every distance between particles kept, velocity U + omega z x r, and the
    centroid where the reference point's motion takes it."""
    rng = np.random.default_rng(1)
    local = rng.normal(0.0, 0.1, (50, 2))
    local -= local.mean(axis=0)  # the reference point at the centroid
    n_fluid = 3
    layout = BodyLayout(np.array([0, 0]), np.array([0, 50]), np.array([1]),
                        np.ones(50, np.int64), local[:, 0].copy(), local[:, 1].copy())
    frame = new_frame(np.zeros((len(FRAME_FIELDS), 2)))
    frame.x[1], frame.y[1], frame.angle[1] = 2.0, -1.0, 0.7
    frame.u[1], frame.v[1], frame.omega[1] = 0.3, -0.2, 1.5
    x, y, vx, vy = (np.full(n_fluid + 50, 9.0) for _ in range(4))
    place_bodies(*layout[:3], layout.local_x, layout.local_y, frame.rows, n_fluid, x, y, vx, vy)
    assert np.all(x[:n_fluid] == 9.0)  # the fluid untouched
    xy = np.column_stack([x[n_fluid:], y[n_fluid:]])
    d_now = np.linalg.norm(xy[:, None] - xy[None], axis=2)
    d_rest = np.linalg.norm(local[:, None] - local[None], axis=2)
    np.testing.assert_allclose(d_now, d_rest, atol=1e-14)
    np.testing.assert_allclose(xy.mean(axis=0), (2.0, -1.0), atol=1e-14)
    r = xy - (2.0, -1.0)
    np.testing.assert_allclose(vx[n_fluid:], 0.3 - 1.5 * r[:, 1], atol=1e-14)
    np.testing.assert_allclose(vy[n_fluid:], -0.2 + 1.5 * r[:, 0], atol=1e-14)
    c, s = math.cos(0.7), math.sin(0.7)
    np.testing.assert_allclose(r, local @ np.array([[c, s], [-s, c]]), atol=1e-14)


# ------------------------------------------------------------------------------ the parts

def test_tank_walls_are_parts_with_their_corners_in_the_side_walls():
    """The dam break's tank (4 m x 3 m, lid, 4 layers at dx = 0.01): each side wall has its
    300 rows of 4 plus the two 4 x 4 corners, floor and lid their 400 columns of 4."""
    scene = build_scene(load_case(CASES / "dambreak.toml"))
    counts = {p.name: p.count for p in scene.parts}
    assert counts == {"left": 4 * 300 + 32, "floor": 4 * 400, "right": 4 * 300 + 32,
                      "top": 4 * 400}
    body = scene.particles.body
    assert np.all(body[scene.particles.kind == Kind.FLUID] == -1)
    assert all(np.count_nonzero(body == k) == p.count for k, p in enumerate(scene.parts))


@pytest.mark.parametrize("dx, expect", [(0.025, 16 * 8), (0.0125, 32 * 16 - 24 * 8)])
def test_box_particles_fill_or_line_it(tmp_path, dx, expect):
    """The submerged box (0.4 m x 0.2 m, 4 layers): filled when 8 rows span it, a ring of
    4 layers inside its outline when it is 32 x 16 spacings."""
    case = load_case(CASES / "submerged_box.toml", [f"particles.dx={dx}"])
    scene = build_scene(case)
    box = scene.part("box")
    assert box.count == expect and box.area == pytest.approx(0.08)
    xy = np.column_stack([scene.particles.x, scene.particles.y])[scene.particles.body ==
                                                                  scene.parts.index(box)]
    assert xy[:, 0].min() == pytest.approx(0.8 + 0.5 * dx) and xy[:, 1].max() == pytest.approx(0.5 - 0.5 * dx)
    fluid = scene.particles.kind == Kind.FLUID
    assert fluid.sum() == round(2.0 / dx) * round(1.0 / dx) - round(0.08 / dx ** 2)


def test_circle_particles_are_rings():
    from types import SimpleNamespace

    from sphwave_cli.setup.bodies import body_particles

    body = SimpleNamespace(shape="circle", center=(0.0, 0.0), radius=0.1, layers=3)
    xy = body_particles(body, None, 0.02)
    r = np.hypot(xy[:, 0], xy[:, 1])
    np.testing.assert_allclose(np.unique(np.round(r, 12)), [0.05, 0.07, 0.09])
    assert len(xy) == sum(int(round(2 * math.pi * r0 / 0.02)) for r0 in (0.05, 0.07, 0.09))


# ------------------------------------------------------------------------------ the stages

LIFT_CASE = """
name = "lift"
end_time = 0.05
{model}
[fluid]
c = 20.0
[particles]
dx = 0.05
[geometry.tank]
width = 1.0
height = 1.0
[[geometry.blocks]]
x0 = 0.0
y0 = 0.0
width = 0.4
height = 0.4
[[bodies]]
name = "gate"
x0 = 0.6
y0 = 0.0
width = 0.1
height = 0.6
motion = {{ kind = "lift", speed = 1.5, accel_time = 0.01 }}
forces = true
"""


@pytest.mark.parametrize("integrator, model", [("verlet", ""), ("symplectic", ""),
                                               ("pec", 'model = "wave"')])
def test_a_moving_body_is_where_its_motion_says_at_every_stage(tmp_path, integrator, model):
    """Every evaluation sees the gate's particles at the motion's place and velocity at the
    evaluation's own time (Verlet: the step's start; the symplectic scheme: its start and
    middle; PEC: the middle), and every step ends with them at its end time."""
    from sphwave_cli.solver.simulation import Simulation

    path = tmp_path / "lift.toml"
    path.write_text(LIFT_CASE.format(model=model))
    case = load_case(path, [f"time.integrator='{integrator}'"])
    scene = build_scene(case)
    sim = Simulation.from_case(case, scene)
    gate = [p.name for p in scene.parts].index("gate")
    sel = np.flatnonzero(sim.body == gate)
    rest = np.column_stack([sim.x[sel], sim.y[sel]])
    motion = scene.parts[gate].motion
    seen = []
    evaluate = sim.evaluate

    def spy(x, y, vx, vy, rho, frame):
        seen.append((y[sel].copy(), vy[sel].copy(), vx[sel].copy(), x[sel].copy()))
        return evaluate(x, y, vx, vy, rho, frame)

    sim.evaluate = spy
    for _ in range(6):
        t0 = sim.t
        n0 = len(seen)
        sim.step()
        dt = sim.t - t0
        times = {"verlet": [t0], "symplectic": [t0, t0 + 0.5 * dt],
                 "pec": [t0 + 0.5 * dt]}[integrator]
        if integrator == "pec" and n0 == 0:  # its first step evaluates at the start too
            times = [t0, t0 + 0.5 * dt]
        assert len(seen) - n0 == len(times)
        for (y, vy, vx, x), t in zip(seen[n0:], times):
            s = motion.state(t)
            np.testing.assert_allclose(y, rest[:, 1] + s.dy, rtol=0, atol=1e-13)
            np.testing.assert_allclose(vy, s.v, rtol=0, atol=1e-13)
            np.testing.assert_allclose(x, rest[:, 0], rtol=0, atol=1e-13)
            np.testing.assert_allclose(vx, 0.0, atol=1e-13)
        s = motion.state(sim.t)
        np.testing.assert_allclose(sim.y[sel], rest[:, 1] + s.dy, rtol=0, atol=1e-13)
        np.testing.assert_allclose(sim.vy[sel], s.v, rtol=0, atol=1e-13)
        assert sim.bodies.now.y[gate] == pytest.approx(scene.parts[gate].reference[1] + s.dy,
                                                       abs=1e-13)


# ------------------------------------------------------------------------------ the loads

def test_pair_loads_are_the_fluids_reaction_to_the_body():
    """The loads the pair loop sums for a body are minus what the fluid gains from it: the
    fluid's m a with the body's particles, less that without them (dynamic walls: each
    solid's contribution to the fluid is its pairs alone), with the moment of each pair's
    reaction at the solid particle, and the same on 1 and 2 threads."""
    from pairloop import pair_rates
    from sphwave_cli.sph.kernels import CubicSpline

    rng = np.random.default_rng(4)
    dx = 0.02
    gx, gy = np.meshgrid(np.arange(12) * dx, np.arange(10) * dx, indexing="ij")
    fx, fy = gx.ravel() + rng.normal(0, 0.1 * dx, gx.size), gy.ravel() + dx
    bx, by = np.arange(-4, 16) * dx, np.full(20, 0.0)  # a row of body particles under them
    x, y = np.concatenate([fx, bx]), np.concatenate([fy, by])
    n_f = fx.size
    kind = np.r_[np.zeros(n_f, int), np.full(20, Kind.BODY)]
    rho = 1000.0 * (1.0 + rng.normal(0, 0.01, x.size))
    pterm = (20.0 ** 2 * (rho - 1000.0)) / rho ** 2
    vx, vy = rng.normal(0, 0.1, x.size), rng.normal(0, 0.1, x.size)
    h, mass = np.full(x.size, 1.3 * dx), np.full(x.size, 1000 * dx * dx)
    # the paper's terms (so the loop is the one the shipped paper-model runs compile), with an
    # SPS stress (Eq. 11): the one pair force not along x_ab, so the moment sees where each
    # pair's reaction acts (for central forces the fluid's end and the body's give the same)
    kw = dict(nu=1e-6, xsph=0.03, repulsive=(dx, 10.0), walls="dynamic", reach=2)
    stress = tuple(rng.normal(0.0, 5e-3, x.size) for _ in range(3))
    slot = np.r_[np.full(n_f, -1), np.zeros(20, int)]
    args = (CubicSpline(), x, y, vx, vy, rho, kind, pterm, h, mass)
    with_body = pair_rates(*args, load_slot=slot, stress=stress, **kw)
    alone = pair_rates(CubicSpline(), fx, fy, vx[:n_f], vy[:n_f], rho[:n_f], kind[:n_f],
                       pterm[:n_f], h[:n_f], mass[:n_f], stress=tuple(a[:n_f] for a in stress),
                       **kw)
    gained = mass[:n_f, None] * np.column_stack([with_body["ax"][:n_f] - alone["ax"],
                                                 with_body["ay"][:n_f] - alone["ay"]])
    fx_b, fy_b, m0 = with_body["loads"][0]
    np.testing.assert_allclose([fx_b, fy_b], -gained.sum(axis=0), rtol=1e-12,
                               atol=1e-12 * np.abs(gained).sum())
    assert abs(fy_b) > 1.0  # the test is not vacuous: the body carries a load
    # the moment: each body particle's own reaction (the body with that particle alone) at it
    moment = 0.0
    per_x, per_y = np.zeros(20), np.zeros(20)  # each body particle's own reaction
    for b in range(20):
        keep = np.r_[np.arange(n_f), n_f + b]
        one = pair_rates(CubicSpline(), *(a[keep] for a in (x, y, vx, vy, rho, kind, pterm, h,
                                                            mass)),
                         stress=tuple(a[keep] for a in stress), **kw)
        f = -(mass[:n_f, None] * np.column_stack([one["ax"][:n_f] - alone["ax"],
                                                  one["ay"][:n_f] - alone["ay"]])).sum(axis=0)
        moment += bx[b] * f[1] - by[b] * f[0]
        per_x[b], per_y[b] = f
    assert m0 == pytest.approx(moment, rel=1e-10, abs=1e-10 * abs(fy_b) * dx)
    two = pair_rates(*args, load_slot=slot, threads=2, stress=stress, **kw)
    one = pair_rates(*args, load_slot=slot, threads=1, stress=stress, **kw)
    assert np.array_equal(one["loads"], two["loads"])
    # a corner's split (solver.bodies.WallShares): the horizontal reaction of every body
    # particle to slot 0, the vertical to slot 1, each with its own part of the moment
    split = np.column_stack([slot, np.where(slot >= 0, 1, -1)])
    parts = pair_rates(*args, load_slot=split, stress=stress, **kw)["loads"]
    np.testing.assert_allclose(parts[:, :2], [[fx_b, 0.0], [0.0, fy_b]], rtol=1e-12,
                               atol=1e-12 * abs(fy_b))
    np.testing.assert_allclose(parts[:, 2], [-np.dot(by, per_x), np.dot(bx, per_y)],
                               rtol=1e-10, atol=1e-10 * abs(fy_b) * dx)


def test_the_floor_under_a_piston_counts_its_horizontal_reaction_for_the_paddle():
    """The regular-wave flume at dx = 0.05 m with the paddle's and the floor's forces: the floor
    particles behind the paddle's face (where it is now, within its region 24 dx deep) give
    the paddle their horizontal reaction and the floor their vertical one; a side wall's
    corner below the bed gives the floor its vertical one. The share follows the paddle."""
    from sphwave_cli.solver.simulation import Simulation

    case = load_case(CASES / "regular_wave.toml", ["particles.dx=0.05", "wavemaker.forces=true",
                                                   "geometry.tank.forces=['floor', 'right']"])
    scene = build_scene(case)
    sim = Simulation.from_case(case, scene)
    names = [p.name for p in scene.parts]
    paddle, floor, right = (sim.force_parts.index(names.index(n))
                            for n in ("paddle", "floor", "right"))
    n_f = sim.n_fluid
    body, xs, ys = sim.body[n_f:], sim.x[n_f:], sim.y[n_f:]
    slot = sim.loads.slot
    on_floor = body == names.index("floor")

    def behind(face):  # counted independently of the region's polygon: 24 dx behind the face
        return on_floor & (xs < face) & (xs > face - 24 * 0.05)

    for shift in (0.0, 0.07, -0.12):
        frame = sim.bodies.now.copy()
        frame.x[names.index("paddle")] += shift
        sim.wall_shares.assign(slot, frame)
        under = behind(case.wavemaker.x0 + shift)
        assert np.count_nonzero(under) >= 4 * 4  # the floor reaches under the paddle's layers
        assert np.all(slot[under, 0] == paddle) and np.all(slot[on_floor & ~under, 0] == floor)
        assert np.all(slot[on_floor, 1] == floor)
    corner = (body == names.index("right")) & (ys < scene.bed_y)
    assert np.count_nonzero(corner) == 16  # 4 x 4
    assert np.all(slot[corner, 0] == right) and np.all(slot[corner, 1] == floor)
    side = (body == names.index("right")) & ~corner
    assert np.all(slot[side] == right)


@pytest.mark.parametrize("hinge, shared", [(0.0, True), (0.15, False)])
def test_a_flap_takes_the_floors_corner_only_when_hinged_on_the_bed(hinge, shared):
    """The flap flume at dx = 0.05 m: hinged on the bed its face meets the bed and the floor
    behind it counts its horizontal reaction for the flap; hinged 0.15 m up, the fixed base
    below the hinge has that face, and the floor keeps it."""
    from sphwave_cli.solver.simulation import Simulation

    case = load_case(CASES / "flap_wave.toml", ["particles.dx=0.05", "wavemaker.forces=true",
                                                f"wavemaker.hinge={hinge}"])
    scene = build_scene(case)
    sim = Simulation.from_case(case, scene)
    names = [p.name for p in scene.parts]
    paddle = sim.force_parts.index(names.index("paddle"))
    n_f = sim.n_fluid
    behind = ((sim.body[n_f:] == names.index("floor"))
              & (sim.x[n_f:] < case.wavemaker.x0) & (sim.x[n_f:] > case.wavemaker.x0 - 0.2))
    assert np.count_nonzero(behind) >= 16
    sim.wall_shares.assign(sim.loads.slot, sim.bodies.now)  # as before each evaluation
    assert np.all((sim.loads.slot[behind, 0] == paddle) == shared)


# ------------------------------------------------------------------------------ free bodies

FREE_CASE = """
name = "flight"
end_time = 10.0
model = "wave"
[fluid]
c = 20.0
gravity = {gravity}
[particles]
dx = 0.05
[geometry.tank]
width = 4.0
height = 4.0
[[geometry.blocks]]
x0 = 0.0
y0 = 0.0
width = 0.3
height = 0.3
[[bodies]]
name = "box"
x0 = 2.0
y0 = 2.5
width = 0.4
height = 0.3
motion = {{ kind = "free", density = 500.0, velocity = [0.3, -0.1], angular_velocity = 0.8 }}
"""


@pytest.mark.parametrize("integrator", ["pec", pytest.param("symplectic", marks=pytest.mark.slow),
                                        pytest.param("verlet", marks=pytest.mark.slow)])
@pytest.mark.parametrize("gravity", [[0.0, 0.0], [0.0, -9.81]], ids=["flight", "fall"])
def test_a_free_body_without_fluid_moves_exactly(tmp_path, integrator, gravity):
    """Far from the water (no fluid within reach, no wall touched), 1000 steps of a free
    box: its centre at x0 + u t, y0 + v t + g t^2 / 2, its angle omega t, to round-off; every
    particle where the rigid motion of its rest position puts it, and their centroid the
    stored centre (DualSPHysics #74, bodies-notes.md)."""
    from sphwave_cli.solver.simulation import Simulation

    path = tmp_path / "flight.toml"
    path.write_text(FREE_CASE.format(gravity=gravity))
    case = load_case(path, [f"time.integrator='{integrator}'"] +
                     (["model='paper'"] if integrator == "verlet" else []))
    scene = build_scene(case)
    sim = Simulation.from_case(case, scene)
    b = [p.name for p in scene.parts].index("box")
    sel = np.flatnonzero(sim.body == b)
    rest = np.column_stack([sim.x[sel], sim.y[sel]]) - (2.2, 2.65)
    for _ in range(1000):
        sim.step()
    t, g = sim.t, gravity[1]
    f = sim.bodies.now
    assert t > 0.05
    assert f.x[b] == pytest.approx(2.2 + 0.3 * t, abs=1e-12)
    assert f.y[b] == pytest.approx(2.65 - 0.1 * t + 0.5 * g * t * t, abs=1e-12)
    assert f.angle[b] == pytest.approx(0.8 * t, abs=1e-12)
    assert (f.u[b], f.v[b], f.omega[b]) == pytest.approx((0.3, -0.1 + g * t, 0.8), abs=1e-12)
    c, s = math.cos(f.angle[b]), math.sin(f.angle[b])
    want = np.column_stack([f.x[b] + c * rest[:, 0] - s * rest[:, 1],
                            f.y[b] + s * rest[:, 0] + c * rest[:, 1]])
    np.testing.assert_allclose(np.column_stack([sim.x[sel], sim.y[sel]]), want, atol=1e-12)
    np.testing.assert_allclose([sim.x[sel].mean(), sim.y[sel].mean()], [f.x[b], f.y[b]],
                               atol=1e-12)


def test_a_free_body_gets_its_mass_and_inertia_from_its_shape():
    """m = rho A and I = m (a^2 + b^2) / 12 for a box, at any dx (DualSPHysics #72, #236)."""
    from sphwave_cli.case import case_from_dict
    from sphwave_cli.case.parse import read_case_file

    for dx in (0.05, 0.02):
        doc = read_case_file(CASES / "floating_box.toml")
        doc["particles"]["dx"] = dx
        scene = build_scene(case_from_dict(doc))
        m = scene.part("box").motion
        a, b = 0.3, 0.2
        assert m.mass == pytest.approx(500.0 * a * b, rel=1e-12)
        assert m.inertia == pytest.approx(500.0 * a * b * (a * a + b * b) / 12.0, rel=1e-12)


def test_a_body_on_a_spring_oscillates_at_its_natural_period(tmp_path):
    """Far from the water and without gravity, the box held by a spring of stiffness k to an
    anchor 0.1 m to the left of its reference point, released there at rest: x(t) - x_anchor
    = 0.1 cos(w t),
    w = sqrt(k / m), to second order in dt (the stages take the spring's force where the
    fluid's is taken: a scheme that corrected with the start's force would be first order and
    off by percents)."""
    from sphwave_cli.solver.simulation import Simulation

    text = FREE_CASE.format(gravity=[0.0, 0.0]).replace(
        'motion = { kind = "free", density = 500.0, velocity = [0.3, -0.1], angular_velocity = 0.8 }',
        'motion = { kind = "free", density = 500.0, dofs = ["surge"], '
        'spring = { anchor = [2.15, 2.65], stiffness = 60.0 } }')
    text = text.replace("x0 = 2.0\n", "x0 = 2.05\n")
    path = tmp_path / "spring.toml"
    path.write_text(text)
    case = load_case(path)
    scene = build_scene(case)
    sim = Simulation.from_case(case, scene)
    b = [p.name for p in scene.parts].index("box")
    m = scene.parts[b].motion.mass
    omega = math.sqrt(60.0 / m)
    x0 = sim.bodies.now.x[b]
    assert x0 == pytest.approx(2.25)
    sim.run(end_time=0.5 * 2 * math.pi / omega)  # half a period
    assert sim.bodies.now.x[b] - 2.15 == pytest.approx(0.1 * math.cos(omega * sim.t), abs=2e-5)
    header_spring = sim.bodies.free_loads[b]["spring"]
    assert header_spring[0] == pytest.approx(-60.0 * (sim.bodies.now.x[b] - 2.15), rel=1e-3)


def test_a_free_body_comes_to_rest_on_the_floor(tmp_path):
    """A box dropped 0.05 m onto the floor, far from the water: the penalty contact of its
    lower corners stops it at the floor's face (each corner takes half its weight at
    CONTACT_PENETRATION dx) and holds it there at rest, level."""
    from sphwave_cli.motions.free import CONTACT_PENETRATION
    from sphwave_cli.solver.simulation import Simulation

    text = FREE_CASE.format(gravity=[0.0, -9.81]).replace(
        'motion = { kind = "free", density = 500.0, velocity = [0.3, -0.1], angular_velocity = 0.8 }',
        'motion = { kind = "free", density = 500.0 }').replace("y0 = 2.5\n", "y0 = 0.05\n")
    path = tmp_path / "drop.toml"
    path.write_text(text)
    case = load_case(path)
    sim = Simulation.from_case(case, build_scene(case))
    b = [p.name for p in sim.scene.parts].index("box")
    sim.run(end_time=0.8)  # at rest by 0.5 s; the corner's water reaches it after 0.9 s
    f = sim.bodies.now
    bottom = f.y[b] - 0.15
    dx = case.particles.dx
    assert bottom == pytest.approx(-CONTACT_PENETRATION * dx, abs=0.005 * dx)
    assert abs(f.v[b]) < 1e-3 and abs(f.angle[b]) < 1e-6 and abs(f.u[b]) < 1e-9


# ------------------------------------------------------------------------------ free dynamics

def _free_box(dofs=("surge", "heave", "roll"), spring=None, force=(0.0, 0.0), centre=(0.0, 0.0)):
    """A 0.2 m x 0.1 m box of 10 kg/m, its reference point at the origin, inertia 0.5."""
    from sphwave_cli.motions.free import Free, Params, Spring

    params = Params(mass=10.0, dofs=list(dofs), force=list(force),
                    spring=Spring(**spring) if spring else None)
    outline = np.array([[-0.1, -0.05], [0.1, -0.05], [0.1, 0.05], [-0.1, 0.05]])
    return Free(params, 10.0, 0.5, centre, (0.0, 0.0), outline, (0.0, -9.81), 0.01)


def _accelerations(body, state, fluid=(0.0, 0.0, 0.0), faces=np.zeros((0, 2, 2))):
    from sphwave_cli.motions.free import face_table, free_accelerations

    external = np.full((2, 3), np.nan)
    acc = free_accelerations(body.packed(), np.ascontiguousarray(body.outline_rel),
                             face_table(faces), *state, *fluid, external)
    return np.array(acc), external


def test_free_accelerations_are_newtons_laws():
    """Weight, a constant force and the fluid's load over the mass; the fluid's moment and the
    weight's moment about a hinge away from the centre of mass over the inertia; a fixed degree
    of freedom has none."""
    box = _free_box(force=(2.0, 3.0))
    acc, ext = _accelerations(box, (1.0, 2.0, 0.0, 0.0, 0.0, 0.0), fluid=(5.0, 60.0, 0.7))
    np.testing.assert_allclose(acc, [(5.0 + 2.0) / 10.0, (60.0 + 3.0) / 10.0 - 9.81, 0.7 / 0.5],
                               rtol=1e-14)
    np.testing.assert_array_equal(ext, 0.0)  # no spring, no face
    # turned by 90 degrees about a hinge 0.1 m left of the centre of mass: the centre is then
    # 0.1 m above the hinge, and the weight has no moment; at 0 degrees its moment is
    # r x F = 0.1 * (-98.1)
    hinged = _free_box(dofs=("roll",), centre=(0.1, 0.0))
    acc0, _ = _accelerations(hinged, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    acc90, _ = _accelerations(hinged, (0.0, 0.0, math.pi / 2, 0.0, 0.0, 0.0))
    np.testing.assert_allclose(acc0, [0.0, 0.0, 0.1 * 10.0 * -9.81 / 0.5], rtol=1e-14)
    np.testing.assert_allclose(acc90, [0.0, 0.0, 0.0], atol=1e-12)


def test_free_spring_and_contact_loads():
    """A spring stretched 0.5 m past its rest length pulls k * 0.5 towards its anchor, less the
    dashpot's c * v along it; a corner 1 mm behind the floor's face is pushed out of it by
    contact_k * 1 mm along the face's normal (more when it moves in), and a body clear of
    every face feels no contact."""
    box = _free_box(spring={"anchor": [1.0, 0.0], "stiffness": 10.0, "damping": 2.0,
                            "rest_length": 0.5})
    acc, ext = _accelerations(box, (0.0, 0.0, 0.0, -0.3, 0.0, 0.0))
    np.testing.assert_allclose(ext[0], [10.0 * 0.5 - 2.0 * -0.3, 0.0, 0.0], atol=1e-12)
    assert acc[0] == pytest.approx((5.0 + 0.6) / 10.0)
    floor = np.array([[[-5.0, 0.0], [5.0, 0.0]]])  # fluid on its left: above
    free = _free_box()
    # the box 1 mm into the floor: its two lower corners at y = -0.001, at rest
    acc, ext = _accelerations(free, (0.0, 0.049, 0.0, 0.0, 0.0, 0.0), faces=floor)
    np.testing.assert_allclose(ext[1], [0.0, 2 * free.contact_k * 0.001, 0.0], rtol=1e-9,
                               atol=1e-9)
    _, sinking = _accelerations(free, (0.0, 0.049, 0.0, 0.0, -0.01, 0.0), faces=floor)
    assert sinking[1, 1] == pytest.approx(2 * (free.contact_k * 0.001 + free.contact_c * 0.01))
    _, clear = _accelerations(free, (0.0, 0.2, 0.0, 0.0, -0.01, 0.0), faces=floor)
    np.testing.assert_array_equal(clear[1], 0.0)
