"""The command line: bad input gets one keyed line and exit code 2; a run writes every output
and it reads back; a numerical failure exits 3 and keeps the last good snapshot."""
import json
import math
import tomllib

import meshio
import numpy as np
import pytest

from conftest import CASES, run_cli
from sphwave_cli.case import load_case
from sphwave_cli.output.run_folder import read_gauge_csv
from sphwave_cli.output.vtu import read_pvd

COARSE = CASES / "dambreak_coarse.toml"


def lattice_counts(path):
    """(fluid, wall) particles of a tank case counted from the numbers in its file: each fluid
    block a lattice of width/dx by height/dx; the tank's side walls ``layers`` columns of
    height/dx each; its floor and lid ``layers`` rows across the inner width and the side walls'
    thickness (the corners filled). Independent of setup/geometry.py."""
    doc = tomllib.loads(path.read_text())
    dx = doc["particles"]["dx"]
    tank = doc["geometry"]["tank"]
    layers, walls = tank.get("layers", 4), tank.get("walls", ["left", "bottom", "right"])
    fluid = sum(round(b["width"] / dx) * round(b["height"] / dx) for b in doc["geometry"]["blocks"])
    sides = sum(w in walls for w in ("left", "right"))
    span = round(tank["width"] / dx) + layers * sides
    wall = (layers * round(tank["height"] / dx) * sides
            + layers * span * sum(w in walls for w in ("bottom", "top")))
    return fluid, wall


COARSE_FLUID, COARSE_WALL = lattice_counts(COARSE)
COARSE_TOTAL = COARSE_FLUID + COARSE_WALL


def test_lattice_counts_of_the_coarse_case():
    """The count above, by hand for the coarse case: a 1 m x 2 m block at dx = 0.04 is 25 x 50;
    4 layers of 75 on each side wall (3 m), 4 rows of 100 + 8 on the floor and on the lid."""
    assert (COARSE_FLUID, COARSE_WALL) == (25 * 50, 2 * 4 * 75 + 2 * 4 * 108)


def bad_case(tmp_path, old, new):
    text = COARSE.read_text()
    assert old in text
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize("old,new,expect", [
    ("[fluid]", "[fluid", "TOML syntax error"),
    ("h_factor = 1.3", "h_facto = 1.3", "particles.h_facto: unknown key (did you mean 'h_factor'?)"),
    ("c = 100.0", "c = true", "fluid.c: must be a number"),
    ("c = 100.0\n", "", "fluid.c: missing; required"),
    ("dx = 0.04", "dx = -0.04", "particles.dx: must be > 0"),
    ("h_factor = 1.3", "h_factor = 0.1", "particles.h_factor: must be >= 0.5"),
    ("end_time = 1.5", "end_time = -1.0", "end_time: must be > 0"),
    ("c = 100.0", "c = 0.0", "fluid.c: must be > 0"),
    ("x0 = 0.0\ny0 = 0.0\nwidth = 1.0", "x0 = -0.5\ny0 = 0.0\nwidth = 1.0", "is outside or overlaps the walls"),
])
def test_bad_case_is_one_line_and_exit_2(tmp_path, old, new, expect):
    path = bad_case(tmp_path, old, new)
    for args in (("check", path), ("run", path, "--out", tmp_path / "out", "-q")):
        res = run_cli(*args)
        assert res.returncode == 2, res.stderr
        assert "Traceback" not in res.stderr
        lines = [ln for ln in res.stderr.splitlines() if ln.startswith("sphwave: error:")]
        assert len(lines) == 1 and str(path) in lines[0] and expect in lines[0], res.stderr


def test_low_speed_of_sound_warns(tmp_path):
    res = run_cli("check", COARSE, "--set", "fluid.c=30")
    assert res.returncode == 0 and "warning" in res.stderr and "below 10x" in res.stderr


def test_usage_errors_exit_2(tmp_path):
    assert run_cli("run").returncode == 2
    res = run_cli("run", tmp_path / "missing.toml")
    assert res.returncode == 2 and "no such case file" in res.stderr
    res = run_cli("run", COARSE, "--set", "particles.dx")
    assert res.returncode == 2 and "expected key.path=value" in res.stderr


def test_check_prints_the_estimate():
    """The paper's case: 100 x 200 fluid (the paper's 20 000), the walls counted from the tank;
    h = 1.3 dx; at rest Eq. 12's acoustic term 0.25 h / c limits the step (its force term
    0.25 sqrt(h / g) = 9.1e-3 s and viscous term 0.125 h^2 / nu = 21 s are far larger)."""
    path = CASES / "dambreak.toml"
    fluid, wall = lattice_counts(path)
    assert fluid == 20000
    h, c, end = 1.3 * 0.01, 100.0, 1.5
    dt = 0.25 * h / c
    res = run_cli("check", path)
    assert res.returncode == 0, res.stderr
    assert f"particles: {fluid + wall} ({fluid} fluid, {wall} wall)" in res.stdout
    assert f"h = {h:.4g} m, c = {c:g} m/s" in res.stdout
    assert f"dt at the start = {dt:.4g} s (limited by sound)" in res.stdout
    assert f"about {math.ceil(end / dt)} steps" in res.stdout


def test_the_estimate_counts_the_evaluations():
    """The cost is the start-dt steps times the particles times the rate evaluations a step
    (one for Verlet, two for the symplectic scheme), weighted by h^2 from the calibration's
    h; one thread costs more than two."""
    from sphwave_cli.run import estimate, prepare

    fluid, wall = lattice_counts(CASES / "dambreak.toml")
    steps = math.ceil(1.5 / (0.25 * 1.3 * 0.01 / 100.0))
    for overrides, evals, h_weight in (([], 1, 1.0), (["time.integrator=symplectic"], 2, 1.0),
                                       (["particles.h_factor=2.6"], 1, 4.0)):
        case = load_case(CASES / "dambreak.toml", overrides)
        est = estimate(case, prepare(case, CASES))
        assert est.steps == math.ceil(1.5 / est.dt)
        if h_weight == 1.0:  # the same lattice, the same start dt
            assert est.steps == steps and est.particles["total"] == fluid + wall
        assert est.evaluations == pytest.approx(est.steps * est.particles["total"] * evals
                                                * h_weight)
        assert est.seconds_on(1) > est.seconds_on(2) > 0


@pytest.fixture(scope="module")
def coarse_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "out"
    res = run_cli("run", COARSE, "--out", out, "--end-time", "0.1", "--set",
                  "output.snapshot_interval=0.04", "--set", "output.gauge_interval=0.01")
    assert res.returncode == 0, res.stderr
    return out, res


def test_run_writes_every_output(coarse_run):
    out, res = coarse_run
    assert "t = " in res.stderr  # progress (a log line or the final line)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "finished" and summary["sim_time"] == pytest.approx(0.1)
    assert summary["particles"] == {"total": COARSE_TOTAL, "fluid": COARSE_FLUID,
                                    "wall": COARSE_WALL, "paddle": 0, "body": 0}
    assert summary["steps"] > 100 and summary["particle_steps_per_s"] > 0
    assert 0 < summary["dt_min"] <= summary["dt_max"] < 2e-4
    assert 0 < summary["max_density_deviation_pct"] < 5
    resolved = tomllib.loads((out / "case.resolved.toml").read_text())
    assert resolved["sphwave"]["version"] and resolved["end_time"] == 0.1
    assert resolved["physics"]["sps_cs"] == 0.12 and resolved["derived"]["h"] == pytest.approx(0.052)


def test_vtu_and_pvd_read_back(coarse_run):
    out, _ = coarse_run
    entries = read_pvd(out / "dambreak_coarse.pvd")
    times = [t for t, _ in entries]
    assert len(entries) == 4 and times[0] == 0.0 and times[-1] == pytest.approx(0.1)
    assert all(b > a for a, b in zip(times, times[1:]))
    first = meshio.read(out / entries[0][1])
    last = meshio.read(out / entries[-1][1])
    for mesh in (first, last):
        assert mesh.points.shape == (COARSE_TOTAL, 3)
        assert {"velocity", "pressure", "density", "kind", "id"} <= set(mesh.point_data)
        assert mesh.point_data["velocity"].shape == (COARSE_TOTAL, 3)
    np.testing.assert_array_equal(first.point_data["id"], np.arange(COARSE_TOTAL))
    fluid = last.point_data["kind"] == 0
    assert fluid.sum() == COARSE_FLUID
    # walls did not move, fluid did
    walls = ~fluid
    np.testing.assert_array_equal(first.points[walls], last.points[walls])
    assert np.abs(last.points[fluid] - first.points[fluid]).max() > 0.01


def test_gauge_csv(coarse_run):
    out, _ = coarse_run
    header, data = read_gauge_csv(out / "gauges_surge.csv")
    assert header == ["time", "front_x", "column_height"]
    assert len(data) == 11 and data[0, 0] == 0.0
    assert data[0, 1] == pytest.approx(1.0, abs=0.04)  # front at the column's face
    assert data[0, 2] == pytest.approx(2.0, abs=0.04)
    assert np.all(np.diff(data[:, 1]) >= -2e-3) and data[-1, 1] > data[0, 1]


def test_existing_results_are_not_overwritten(coarse_run):
    out, _ = coarse_run
    res = run_cli("run", COARSE, "--out", out, "--end-time", "0.01", "-q")
    assert res.returncode == 2 and "--overwrite" in res.stderr


def test_numerical_failure_exits_3_and_keeps_the_last_good_state(tmp_path):
    out = tmp_path / "fail"
    res = run_cli("run", COARSE, "--out", out, "-q", "--set", "guard.max_density_deviation=0.005")
    assert res.returncode == 3, res.stderr
    assert "numerical failure at step" in res.stderr and "Traceback" not in res.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed" and "numerical failure" in summary["message"]
    entries = read_pvd(out / "dambreak_coarse.pvd")
    last = meshio.read(out / entries[-1][1])
    assert np.isfinite(last.points).all()
    assert entries[-1][0] == pytest.approx(summary["sim_time"])
    assert not list(out.rglob("*.tmp"))


def test_check_says_how_much_fluid_was_filled_down_to_the_beach():
    """The regular flume (wave model): the beach's 200 lattice columns (x = 6-11 m at dx =
    0.025 m) each re-space their lowest 3 particles and the gap below into 3 or 4; with
    fill_slopes off, and in the dam break (no sloped bed), no such line."""
    import re

    res = run_cli("check", CASES / "regular_wave.toml")
    assert res.returncode == 0, res.stderr
    line = re.search(r"fluid filled down to the sloped beds \(particles.fill_slopes\): (\d+) "
                     r"particles re-spaced", res.stdout)
    assert line is not None, res.stdout
    assert 3 * 180 <= int(line.group(1)) <= 4 * 200
    off = run_cli("check", CASES / "regular_wave.toml", "--set", "particles.fill_slopes=false")
    assert off.returncode == 0 and "filled down" not in off.stdout
    assert "filled down" not in run_cli("check", CASES / "dambreak.toml").stdout
