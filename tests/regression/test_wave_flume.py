"""The wave flume end to end: the piston moves as imposed and limits dt (Eq. 12's iota term), a
regular wave reaches the gauges with the paddle's period and about the linear-theory height,
the elevation gauge reads a still surface, the shipped wave cases are what they say, and bad
wavemaker input is one keyed line with exit code 2.

The wave run is a coarse, shortened version of cases/regular_wave.toml (dx = d/10, flat bed
4.5 m, 1:5 beach, 7 s); scripts/check_regular_wave.py is the long check at the case's
resolution (bench/regular_wave.md). The analysis is sphwave_cli.analysis.waves's.
"""
import json
import math
import tomllib

import meshio
import numpy as np
import pytest
import tomli_w

from conftest import CASES, run_cli
from sphwave_cli.case import case_from_dict, load_case
from sphwave_cli.output.gauges import build_gauges
from sphwave_cli.output.run_folder import read_gauge_csv
from sphwave_cli.output.vtu import read_pvd
from sphwave_cli.particles import Kind
from sphwave_cli.run import prepare
from sphwave_cli.setup.geometry import build_scene, signed_distance
from sphwave_cli.solver.simulation import Simulation
from sphwave_cli.analysis.waves import regular_theory, regular_wave_rows
from sphwave_cli.wavemaker import max_speed
from sphwave_cli.setup.wavemaker import paddle_signal

REGULAR = CASES / "regular_wave.toml"
IRREGULAR = CASES / "irregular_wave.toml"


# The coarse flume: the shipped case at dx = d/10 with the beach moved in so that the run is
# short, yet the reflection from the beach (toe at 4.5 m, 1:5) reaches the 1.5 m gauge only
# after the waves counted there (about t = 7 s at the group speed 1.4 m/s).
# The coarse flume runs the paper's set-up with delta-SPH (four times cheaper than the wave
# model; the wave model's flume is in test_flume_lab.py and its damping in test_standing_wave.py)
COARSE = {
    "model": "paper",
    "physics": {"density_diffusion": 0.1},
    "end_time": 7.0,
    "particles": {"dx": 0.05},
    "geometry": {"tank": {"width": 7.25}, "blocks": [{"width": 7.25}],
                 "walls": [{"points": [[4.5, 0.0], [7.25, 0.55]]}]},
    "wavemaker": {"ramp_time": 1.5},
    "output": {"snapshot_interval": 0.5},
    "gauges": {"elevation_x": [1.5, 2.0]},
}


def _merge(doc, changes):
    for key, value in changes.items():
        if isinstance(value, dict):
            _merge(doc.setdefault(key, {}), value)
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            for item, change in zip(doc[key], value):
                _merge(item, change)
        else:
            doc[key] = value
    return doc


@pytest.fixture(scope="module")
def coarse_wave(tmp_path_factory):
    folder = tmp_path_factory.mktemp("wave")
    path = folder / "coarse_wave.toml"
    path.write_text(tomli_w.dumps(_merge(tomllib.loads(REGULAR.read_text()), COARSE)))
    out = folder / "out"
    res = run_cli("run", path, "--out", out, "-q")
    assert res.returncode == 0, res.stderr
    return path, out, json.loads((out / "summary.json").read_text())


def test_paddle_moves_as_imposed(coarse_wave):
    """Paddle particles sit at their rest column + signal.position(t) and carry
    signal.velocity(t) in every snapshot; fluid and walls are not dragged along."""
    path, out, _ = coarse_wave
    case = load_case(path)
    signal = paddle_signal(case, path.parent)
    entries = read_pvd(out / f"{case.name}.pvd")
    first = meshio.read(out / entries[0][1])
    rest = first.points[first.point_data["kind"] == Kind.PADDLE, 0]
    dx = case.particles.dx
    layers = sorted(set(np.round(rest, 9)))
    assert len(layers) == case.wavemaker.layers
    np.testing.assert_allclose(layers, [case.wavemaker.x0 - (k + 0.5) * dx for k in
                                        reversed(range(case.wavemaker.layers))])
    moved = 0.0
    for t, name in entries[1:]:
        mesh = meshio.read(out / name)
        paddle = mesh.point_data["kind"] == Kind.PADDLE
        np.testing.assert_allclose(mesh.points[paddle, 0] - rest, signal.position(t), atol=1e-9)
        np.testing.assert_allclose(mesh.point_data["velocity"][paddle, 0], signal.velocity(t),
                                   atol=1e-9)
        assert np.all(mesh.point_data["velocity"][paddle, 1] == 0.0)
        moved = max(moved, abs(signal.position(t)))
    assert moved > 0.8 * 0.5 * case.wavemaker.stroke


def test_wall_term_limits_dt_while_the_paddle_moves(coarse_wave):
    """Eq. 12's iota h_w / |u_w|. With the paper's paddle (model = paper: h_w = 0.3 dx) it is,
    step by step, exactly the step while the paddle moves fast; with the wave model the paddle
    particles have the fluid's h (adami walls), the term is 1 / 0.3 times larger and never
    limits the shipped case; a paddle at rest does not limit."""
    path, _, summary = coarse_wave  # the paper's set-up
    limited = summary["dt_limited_by"]
    assert limited["wall"] > 0.2 * summary["steps"]
    assert limited["wall"] + limited["sound"] == summary["steps"]
    # no ramp: the paddle starts at its top speed A omega = 0.21 m/s
    case = load_case(path, ["wavemaker.ramp_time=0.0", "end_time=1.0"])
    scene = prepare(case, path.parent)
    signal = scene.paddle_signal
    sim = Simulation.from_case(case, scene)
    h_w = scene.derived.h_paddle
    assert h_w == pytest.approx(0.3 * 0.05)
    for _ in range(5):
        t0 = sim.t
        sim.step()
        assert sim.dt_limit == "wall"
        assert sim.t - t0 == pytest.approx(case.time.iota * h_w / abs(signal.velocity(t0)), rel=1e-9)
    case = load_case(path, ["model=wave", "physics.density_diffusion=0.1", "wavemaker.ramp_time=0.0",
                            "end_time=1.0"])
    scene = prepare(case, path.parent)
    signal = scene.paddle_signal
    assert scene.derived.h_paddle == pytest.approx(2.0 * 0.05)
    sim = Simulation.from_case(case, scene)
    sim.step()
    assert sim.dt_limit == "sound"
    # with the ramp the paddle starts at rest: the first step is the acoustic one
    case = load_case(path)
    scene = prepare(case, path.parent)
    signal = scene.paddle_signal
    sim = Simulation.from_case(case, scene)
    sim.step()
    assert signal.velocity(0.0) == 0.0 and sim.dt_limit == "sound"


def test_no_particle_lost(coarse_wave):
    path, out, summary = coarse_wave
    case = load_case(path)
    assert summary["status"] == "finished" and summary["sim_time"] == pytest.approx(case.end_time)
    scene = build_scene(case)
    n_fluid = int((scene.particles.kind == Kind.FLUID).sum())
    assert summary["particles"]["fluid"] == n_fluid
    last = meshio.read(out / read_pvd(out / f"{case.name}.pvd")[-1][1])
    fluid = last.point_data["kind"] == Kind.FLUID
    x, y = last.points[fluid, 0], last.points[fluid, 1]
    assert np.isfinite(last.points).all() and fluid.sum() == n_fluid
    tank = case.geometry.tank
    assert x.min() > case.wavemaker.x0 - 0.5 * case.wavemaker.stroke
    assert x.max() < tank.x0 + tank.width and y.min() > tank.y0 and y.max() < tank.height
    beach = case.geometry.walls[0]
    assert np.all(signed_distance(np.column_stack([x, y]), np.asarray(beach.points), beach.solid) > 0)
    assert summary["max_density_deviation_pct"] < 3.0


def test_regular_wave_period_and_height_at_the_gauges(coarse_wave):
    """At dx = d/10 the wave has the paddle's period within 5 % and a height within 20 % of
    linear theory. The height bound is looser than the issue's 10 % (scripts/check_regular_
    wave.py) because at d/10 a wave 0.108 m high spans only about two particles: numerical
    damping takes 5-15 % off it (measured -7 % at 1.5 m and -12 % at 2 m, periods within
    2.2 %; at dx = d/25 -8 % and -12 % at 1.5 and 2.5 m, bench/regular_wave.md)."""
    path, out, _ = coarse_wave
    case = load_case(path)
    header, data = read_gauge_csv(out / "gauges_elevation.csv")
    theory, rows = regular_wave_rows(data[:, 0], data[:, 1:], case.gauges.elevation_x, case)
    assert theory.height == pytest.approx(0.1082, abs=1e-4)
    assert header == ["time", "eta_x1.5", "eta_x2"]
    # one row per gauge interval, taken at the first step at or after each mark
    marks = np.arange(len(data)) * case.output.gauge_interval
    assert np.all(data[:, 0] - marks >= -1e-6) and np.all(data[:, 0] - marks < 1e-3)
    assert np.all(np.abs(data[data[:, 0] < 0.5, 1:]) < 0.005)  # still before the wave arrives
    for row in rows:
        assert row["waves"] >= 2, row
        assert abs(row["T_err_pct"]) < 5.0, row
        assert abs(row["H_err_pct"]) < 20.0, row


# ----------------------------------------------------------------------------- still surface

def test_elevation_gauge_reads_a_still_surface():
    """Water at rest in a tank: the gauge returns the depth (datum 0) within 0.1 dx at the start
    and after a short run."""
    dx = 0.05
    case = case_from_dict({
        "name": "still", "end_time": 0.5, "fluid": {"c": 32.0}, "particles": {"dx": dx},
        "geometry": {"tank": {"width": 1.0, "height": 0.8},
                     "blocks": [{"x0": 0.0, "y0": 0.0, "width": 1.0, "height": 0.5}]},
        "gauges": {"elevation_x": [0.1, 0.5, 0.9], "datum": 0.0}})
    scene = build_scene(case)
    sim = Simulation.from_case(case, scene)
    (gauges,) = build_gauges(case, scene)
    assert gauges.filename == "gauges_elevation.csv"
    np.testing.assert_allclose(gauges.measure(sim), 0.5, atol=0.1 * dx)
    sim.run()
    assert sim.t == pytest.approx(0.5)
    np.testing.assert_allclose(gauges.measure(sim), 0.5, atol=0.1 * dx)


def test_elevation_gauge_is_zero_at_the_datum():
    """With the default datum (the still-water level) a still surface reads eta = 0."""
    case = load_case(REGULAR, ["particles.dx=0.05"])
    scene = prepare(case, REGULAR.parent)
    sim = Simulation.from_case(case, scene)
    (gauges,) = [g for g in build_gauges(case, scene) if g.filename == "gauges_elevation.csv"]
    np.testing.assert_allclose(gauges.measure(sim), 0.0, atol=0.1 * 0.05)


# ----------------------------------------------------------------------------- shipped cases

def test_irregular_case_is_the_papers_set_up():
    """The paper's flume, gauges and signal; the wave model by default, and the paper's own
    set-up (h = 1.3 dx, the paddle's 0.3 dx, no diffusion) one --set away."""
    case = load_case(IRREGULAR, ["model=paper"])
    scene = prepare(case, IRREGULAR.parent)
    signal = scene.paddle_signal
    kinds = scene.particles.kind
    n_fluid = int((kinds == Kind.FLUID).sum())
    assert 38000 <= n_fluid <= 42000  # the paper: 40000 fluid (+ 3236 wall = 43236)
    assert case.fluid.c == 35.7 and case.physics.xsph_eps == 0.03
    assert case.particles.h_factor == 1.3 and case.wavemaker.h_factor is None
    h = scene.particles.h
    assert np.allclose(h[kinds == Kind.PADDLE], 0.3 * case.particles.dx)
    assert np.allclose(h[kinds != Kind.PADDLE], 1.3 * case.particles.dx)
    assert case.gauges.elevation_x == [7.0, 8.0, 9.0, 10.0]
    assert case.wavemaker.signal == "segments" and len(case.wavemaker.t_start) >= 3
    assert case.physics.artificial_alpha == 0.0 and case.physics.density_diffusion == 0.0
    assert case.physics.density_filter == "none" and case.boundary.model == "dynamic"
    assert case.particles.kernel == "cubic" and case.time.integrator == "verlet"
    wave = load_case(IRREGULAR)
    assert (wave.particles.kernel, wave.particles.h_factor, wave.boundary.model,
            wave.physics.density_diffusion_form, wave.physics.density_diffusion,
            wave.time.integrator) == ("wendland", 2.0, "adami", "fourtakas", 0.1, "pec")
    # what the wave model leaves out, measured (bench/irregular_ingredients.md), and its backstop
    assert (wave.physics.sps, wave.physics.xsph_eps, wave.physics.laminar_viscosity) == (
        False, 0.0, False)
    assert wave.boundary.repulsive is True
    # the largest orbital / breaking speeds (~ celerity sqrt(g (d + H)) < 3 m/s) stay below c/10
    assert math.sqrt(9.81 * (scene.derived.still_water_depth + 0.3)) < case.fluid.c / 10
    assert max_speed(signal, case.end_time) < 0.5


def test_floor_runs_under_the_paddle_on_the_fluid_columns():
    """Without a left wall the floor reaches under the paddle at its most backward position
    plus a wall's thickness, on the columns of the fluid lattice (x = (i + 1/2) dx)."""
    case = load_case(IRREGULAR, ["particles.dx=0.03"])
    scene = prepare(case, IRREGULAR.parent)
    signal = scene.paddle_signal
    p, dx, wm = scene.particles, case.particles.dx, case.wavemaker
    floor = (p.kind == Kind.WALL) & (p.y < 0) & (p.x < 1.0)
    phase = (p.x[floor] / dx - 0.5) % 1.0
    assert np.all(np.minimum(phase, 1.0 - phase) < 1e-6)
    t = np.linspace(0.0, case.end_time, 20001)
    back = wm.x0 + signal.position(t).min() - wm.layers * dx  # the paddle's back face
    assert p.x[floor].min() - 0.5 * dx <= back - case.geometry.tank.layers * dx + 1e-9
    assert p.x[floor].min() - 0.5 * dx > back - (case.geometry.tank.layers + 1) * dx


def test_regular_case_is_intermediate_depth():
    case = load_case(REGULAR)
    theory = regular_theory(case)
    assert 0.3 < theory.kh < 3.0  # intermediate depth (pi/10 < kd < pi)
    assert theory.depth == 0.5 and theory.period == 1.5 and theory.stroke == 0.1
    gauges = [(x - case.wavemaker.x0) / theory.depth for x in case.gauges.elevation_x]
    assert sum(3.0 <= g <= 5.0 for g in gauges) >= 2
    assert case.end_time > case.wavemaker.ramp_time + 2.5 / theory.group_speed + 4 * theory.period
    assert case.geometry.walls  # the absorbing beach


# ----------------------------------------------------------------------------- bad input

def _bad(tmp_path, old, new, extra_files=()):
    text = REGULAR.read_text()
    assert old in text, old
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, 1))
    for name, content in extra_files:
        (tmp_path / name).write_text(content)
    return path


SEGMENTS = 'signal = "segments"\nt_start = [0.0, 2.0, 1.0]\namplitude = [0.02, 0.03, 0.02]\nomega = [4.0, 3.0, 4.0]'


@pytest.mark.parametrize("old,new,files,expect", [
    ('signal = "regular"', 'signal = "sinus"', (), "wavemaker.signal: 'sinus' is not allowed"),
    ("period = 1.5", "period = -1.5", (), "wavemaker.period: must be > 0 s"),
    ('signal = "regular"\nstroke = 0.1', SEGMENTS, (), "wavemaker.t_start: segments must start in "
                                                        "increasing time order"),
    ("elevation_x = [", "elevation_x = [12.0, ", (), "gauges.elevation_x: gauge at x = 12 is "
                                                     "outside the tank"),
    ("elevation_x = [", "elevation_x = [-1.0, ", (), "gauges.elevation_x: gauge at x = -1 is "
                                                     "outside the tank"),
    ('signal = "regular"', 'signal = "series"\nfile = "nowhere.csv"', (),
     "wavemaker.file: paddle signal file"),
    ('signal = "regular"', 'signal = "series"\nfile = "empty.csv"', (("empty.csv", "time,x\n"),),
     "wavemaker.file: paddle signal file"),
])
def test_bad_wavemaker_input_is_one_line_and_exit_2(tmp_path, old, new, files, expect):
    path = _bad(tmp_path, old, new, files)
    for args in (("check", path), ("run", path, "--out", tmp_path / "out", "-q")):
        res = run_cli(*args)
        assert res.returncode == 2, res.stderr
        assert "Traceback" not in res.stderr
        lines = [ln for ln in res.stderr.splitlines() if ln.startswith("sphwave: error:")]
        assert len(lines) == 1, res.stderr
        assert lines[0].startswith(f"sphwave: error: {path}: ") and expect in lines[0], res.stderr
    assert not (tmp_path / "out" / "summary.json").exists()


def test_missing_and_empty_series_file_say_which(tmp_path):
    path = _bad(tmp_path, 'signal = "regular"', 'signal = "series"\nfile = "nowhere.csv"')
    res = run_cli("check", path)
    assert f"{tmp_path / 'nowhere.csv'}: file not found" in res.stderr
    path = _bad(tmp_path, 'signal = "regular"', 'signal = "series"\nfile = "empty.csv"',
                (("empty.csv", "# nothing\ntime,x\n"),))
    res = run_cli("check", path)
    assert res.returncode == 2 and "empty.csv: no data rows" in res.stderr


# ----------------------------------------------------------------------------- motion

@pytest.mark.parametrize("case_file", [REGULAR, IRREGULAR])
def test_motion_csv_velocity_is_the_derivative_of_position(tmp_path, case_file):
    out = tmp_path / "motion.csv"
    res = run_cli("motion", case_file, "--dt", "0.001", "--out", out)
    assert res.returncode == 0, res.stderr
    header, data = read_gauge_csv(out)
    assert header == ["time", "x", "u"]
    case = load_case(case_file)
    t, x, u = data.T
    assert t[0] == 0.0 and t[-1] == pytest.approx(case.end_time)
    assert x[0] == pytest.approx(0.0, abs=1e-9) and np.abs(x).max() > 0.02
    dxdt = (x[2:] - x[:-2]) / (t[2:] - t[:-2])
    assert np.abs(dxdt - u[1:-1]).max() < 2e-3 * np.abs(u).max()
    printed = run_cli("motion", case_file, "--dt", "0.5")
    assert printed.returncode == 0 and printed.stdout.startswith("time,x,u\n")
    rows = printed.stdout.strip().splitlines()[1:]
    assert len(rows) == int(case.end_time / 0.5) + 1
    np.testing.assert_allclose([float(r.split(",")[1]) for r in rows], x[::500], atol=1e-7)


def test_still_water_over_the_beach_stays_at_its_level(tmp_path):
    """cases/regular_wave.toml in still water (a micrometre's stroke) at dx = d/10, 2.5 s: the
    mean level at every gauge, in 0.5 s means, stays within 2 mm of the still water (measured:
    1.3 mm at most). On the bare lattice the fluid settled into the dx/2 gap above the 1:10
    beach and the level at 4 m was down 8 mm by 2-2.5 s (10 mm by 3 s; at the shipped dx,
    11.7 mm by 6 s: bench/flume_still_beach.md)."""
    out = tmp_path / "still"
    res = run_cli("run", REGULAR, "--out", out, "--quiet", "--threads", "1", "--end-time", "2.5",
                  "--set", "particles.dx=0.05", "--set", "wavemaker.stroke=1e-6",
                  "--set", "output.snapshots=false")
    assert res.returncode == 0, res.stderr
    header, data = read_gauge_csv(out / "gauges_elevation.csv")
    t = data[:, 0]
    for a in np.arange(0.0, 2.5, 0.5):
        window = (t >= a) & (t < a + 0.5)
        levels = data[window, 1:].mean(axis=0)
        assert np.all(np.abs(levels) < 0.002), (a, dict(zip(header[1:], levels)))
