"""The flume laboratory end to end, on a coarse short flume (a few hundred steps): active
absorption and the damping zone in the time loop, their state through checkpoints (a resumed
run is bit for bit the uninterrupted one), the linear prediction written beside the gauges and
plotted with them, and bad input to all of it as one keyed line with exit code 2.

The measurements (reflection coefficients, second harmonics, long runs) are scripts/flume_lab.py's.
"""
import json
import math
import tomllib

import meshio
import numpy as np
import pytest
import tomli_w

from conftest import CASES, run_cli
from sphwave_cli.case import load_case
from sphwave_cli.output.run_folder import read_gauge_csv
from sphwave_cli.output.run_folder import read_run_folder
from sphwave_cli.output.vtu import read_pvd
from sphwave_cli.particles import Kind
from sphwave_cli.run import prepare
from sphwave_cli.solver.simulation import Simulation
from sphwave_cli.setup.wavemaker import paddle_signal

REGULAR = CASES / "regular_wave.toml"
DAMBREAK = CASES / "dambreak_coarse.toml"

# A 3 m flume at dx = d/10 with a vertical far wall, a damping zone and an absorbing paddle; the
# ramp is short so that the paddle moves (and the controller acts) within the few hundred steps.
SHORT = {
    "name": "short_flume", "end_time": 0.5,
    "particles": {"dx": 0.05},
    "wavemaker": {"ramp_time": 0.4},
    "absorption": {"drift_time": 5.0},
    "damping": {"length": 1.0},
    "output": {"snapshot_interval": 0.1, "gauge_interval": 0.01},
    "gauges": {"elevation_x": [0.6, 1.0, 1.4]},
}


def short_flume(tmp_path, **changes):
    doc = tomllib.loads(REGULAR.read_text())
    for key, value in {**SHORT, **changes}.items():
        if isinstance(value, dict) and isinstance(doc.get(key), dict):
            doc[key].update(value)
        else:
            doc[key] = value
    doc["geometry"]["tank"]["width"] = doc["geometry"]["blocks"][0]["width"] = 3.0
    doc["geometry"]["walls"] = []  # no beach: a vertical far wall
    path = tmp_path / "short.toml"
    path.write_text(tomli_w.dumps(doc))
    return path


def final(out):
    entries = read_pvd(out / "short_flume.pvd")
    return entries, meshio.read(out / entries[-1][1])


@pytest.fixture(scope="module")
def flume_runs(tmp_path_factory):
    """The short flume run straight through, and the same stopped after 400 steps and resumed."""
    folder = tmp_path_factory.mktemp("flume")
    path = short_flume(folder)
    whole, part = folder / "whole", folder / "part"
    res = run_cli("run", path, "--out", whole, "-q", "--threads", "1")
    assert res.returncode == 0, res.stderr
    res = run_cli("run", path, "--out", part, "-q", "--threads", "1", "--max-steps", "400")
    assert res.returncode == 0 and "max_steps" in res.stderr, res.stderr
    res = run_cli("run", "--resume", part, "-q", "--threads", "1")
    assert res.returncode == 0, res.stderr
    return path, whole, part


def test_absorbing_run_resumes_bit_for_bit(flume_runs):
    """The controller's filters and held correction travel in the checkpoint: the resumed
    run's particles, paddle record and gauges are the uninterrupted run's, bit for bit."""
    _, whole, part = flume_runs
    (ea, a), (eb, b) = final(whole), final(part)
    assert ea[-1][0] == eb[-1][0]
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.point_data["velocity"], b.point_data["velocity"])
    for name in ("gauges_paddle.csv", "gauges_elevation.csv", "gauges_elevation_linear.csv",
                 "gauges_elevation_order2.csv"):
        assert (whole / name).read_text() == (part / name).read_text(), name
    s_whole = json.loads((whole / "summary.json").read_text())
    s_part = json.loads((part / "summary.json").read_text())
    assert s_part["resumed"] and s_part["steps"] == s_whole["steps"] > 400


def test_the_paddle_follows_its_target_plus_the_correction(flume_runs):
    """gauges_paddle.csv: the paddle's velocity is the target's plus the correction du, its
    displacement the target's plus the accumulated correction (within the steps' hold), and the
    correction is not zero: the controller acted."""
    path, whole, _ = flume_runs
    case = load_case(path)
    target = paddle_signal(case, path.parent)
    header, data = read_gauge_csv(whole / "gauges_paddle.csv")
    assert header == ["time", "x_paddle", "u_paddle", "eta_probe", "eta_target", "du"]
    t, x, u, _, _, du = data.T
    np.testing.assert_allclose(u, target.velocity(t) + du, atol=2e-6)
    assert np.abs(du).max() > 1e-4
    offset = x - target.position(t)
    assert np.abs(offset).max() > 1e-6
    # the offset is the integral of du (held per step): trapezoid on the 0.01 s records
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (du[1:] + du[:-1]) * np.diff(t))])
    assert np.abs(offset - integral).max() < 0.1 * np.abs(offset).max() + 1e-6
    # and the paddle particles are where the record says
    entries, last = final(whole)
    paddle = last.point_data["kind"] == Kind.PADDLE
    rest = case.wavemaker.x0 - 0.5 * case.particles.dx  # the face column's rest x
    assert last.points[paddle, 0].max() - rest == pytest.approx(x[-1], abs=1e-6)


def test_the_prediction_is_written_beside_the_gauges(flume_runs):
    """gauges_elevation_linear.csv has the measured file's columns, one row per gauge
    interval, and is what `sphwave motion --predict` prints for the case."""
    path, whole, _ = flume_runs
    h_meas, _ = read_gauge_csv(whole / "gauges_elevation.csv")
    h_pred, pred = read_gauge_csv(whole / "gauges_elevation_linear.csv")
    assert h_pred == h_meas == ["time", "eta_x0.6", "eta_x1", "eta_x1.4"]
    assert len(pred) == 51 and pred[-1, 0] == pytest.approx(0.5)
    res = run_cli("motion", path, "--predict", "--dt", "0.01")
    assert res.returncode == 0, res.stderr
    assert res.stdout == (whole / "gauges_elevation_linear.csv").read_text()
    folder = read_run_folder(whole)
    assert folder.prediction is not None and "gauges_elevation_linear.csv" not in folder.gauges
    # its second-order sibling: the same layout, what `--predict --order 2` prints
    h2, pred2 = read_gauge_csv(whole / "gauges_elevation_order2.csv")
    assert h2 == h_meas and pred2.shape == pred.shape
    res = run_cli("motion", path, "--predict", "--order", "2", "--dt", "0.01")
    assert res.returncode == 0, res.stderr
    assert res.stdout == (whole / "gauges_elevation_order2.csv").read_text()
    assert folder.prediction_order2 is not None
    assert "gauges_elevation_order2.csv" not in folder.gauges
    assert 0 < np.abs(pred2[:, 1:] - pred[:, 1:]).max() < 0.5 * np.abs(pred[:, 1:]).max()


def test_plot_overlays_the_prediction_and_draws_the_spectra(flume_runs, tmp_path):
    _, whole, _ = flume_runs
    res = run_cli("plot", whole, "--out", tmp_path, "--size", "600", "400")
    assert res.returncode == 0, res.stderr
    names = {p.stem for p in tmp_path.glob("*.png")}
    assert {"gauges_elevation", "gauges_elevation_spectra", "wavemaker"} <= names
    from matplotlib.image import imread

    img = imread(tmp_path / "gauges_elevation.png")[:, :, :3]
    orange = (img[:, :, 0] > 0.8) & (img[:, :, 1] > 0.4) & (img[:, :, 1] < 0.65) & (img[:, :, 2] < 0.3)
    assert orange.sum() > 50  # the dashed prediction lines (tab:orange)
    green = (img[:, :, 1] > 0.45) & (img[:, :, 0] < 0.3) & (img[:, :, 2] < 0.3)
    assert green.sum() > 50  # the dotted second-order lines (tab:green)


def test_the_damping_zone_takes_the_energy_out_of_moving_water():
    """Still water set moving at 0.1 m/s: with a zone over the whole tank the kinetic energy
    after 100 steps is a small fraction of that without (the hook in the time loop is on)."""
    def kinetic(with_zone):
        extra = ["damping.length=0.9", "damping.x0=0.0", "damping.strength=200.0"] if with_zone else []
        case = load_case(CASES / "still_water.toml", ["particles.dx=0.05", *extra])
        scene = prepare(case, CASES)
        sim = Simulation.from_case(case, scene)
        fluid = sim.kind == Kind.FLUID
        sim.vx[fluid] = 0.1
        sim.integrator.reset_history(sim)  # Verlet's u^{n-1} moves too
        for _ in range(100):
            sim.step()
        fluid = sim.kind == Kind.FLUID
        return float(np.sum(sim.vx[fluid] ** 2 + sim.vy[fluid] ** 2)), sim.t

    (free, t), (damped, _) = kinetic(False), kinetic(True)
    assert damped < 0.2 * free
    assert damped > free * math.exp(-2 * 200.0 * t) * 0.5  # not more than the zone can take


# ----------------------------------------------------------------------------- bad input

def _one_line(res, path, expect):
    assert res.returncode == 2, res.stderr
    assert "Traceback" not in res.stderr
    lines = [ln for ln in res.stderr.splitlines() if ln.startswith("sphwave: error:")]
    assert len(lines) == 1, res.stderr
    assert str(path) in lines[0] and expect in lines[0], res.stderr


@pytest.mark.parametrize("sets,expect", [
    (["wavemaker.signal=\"segments\"", "wavemaker.t_start=[0.0]", "wavemaker.amplitude=[0.05]",
      "wavemaker.omega=[4.0]", "wavemaker.order=2"],
     "wavemaker.order: 2 (Madsen's second-order generation) is for signal = 'regular' only"),
    (["wavemaker.order=2", "wavemaker.stroke=0.4", "wavemaker.period=4.0"],
     "wavemaker.order: second-order generation (Madsen 1971) holds for H L^2 / d^3 < 8 pi^2 / 3"),
    (["damping.length=12.0"], "damping.length: the zone (12 m) is longer than the flume (11.5 m"),
    (["damping.length=2.0", "damping.x0=10.5"], "damping.x0: the zone [10.5, 12.5] m must lie inside"),
    (["absorption.probe_x=20.0"], "absorption.probe_x: the probe at 20 m ahead of the paddle"),
    # the default probe at dx = d/10 (4 h = 0.4 m) is k probe_x = 1.66 out for a 1 s wave: with
    # phase = 'design' the loop rings (the coarse paddle flume sent back 15 times what came)
    (["absorption={}", "particles.dx=0.05", "wavemaker.period=1.0"],
     "absorption.probe_x: the probe 0.4 m (the default, max(d/5, 4 h)) ahead of the paddle is "
     "k probe_x = 1.66 rad out for the design period 1 s, more than pi/3"),
    # issue 19: the probe over the dry part of the beach (waterline x = 11 m), and a damping
    # zone over the paddle's travel (its face moves over [-0.05, 0.05] m)
    (["absorption.probe_x=11.2"], "absorption.probe_x: the probe at 11.2 m ahead of the paddle "
     "(x = 11.2 m) is outside the fluid: geometry.walls[0] is at y = 0.52 m there"),
    (["damping.x0=0.0", "damping.length=2.0"], "damping.x0: the damping zone [0, 2] m reaches "
     "over the paddle, whose face travels over [-0.05, 0.05] m"),
    (["damping.length=11.48"], "damping.length: the damping zone [0.02, 11.5] m reaches over "
     "the paddle"),
])
def test_bad_flume_input_is_one_line_and_exit_2(tmp_path, sets, expect):
    args = [a for s in sets for a in ("--set", s)]
    res = run_cli("check", REGULAR, *args)
    _one_line(res, REGULAR, expect)


def test_misplaced_absorbers_stop_a_run_before_it_starts(tmp_path):
    """The same checks through ``run``: one line, exit 2, no output folder written."""
    for sets in (["absorption.probe_x=11.2"], ["damping.x0=0.0", "damping.length=2.0"]):
        args = [a for s in sets for a in ("--set", s)]
        res = run_cli("run", REGULAR, *args, "--out", tmp_path / "o", "-q")
        _one_line(res, REGULAR, sets[0].split("=")[0])
        assert not (tmp_path / "o" / "summary.json").exists()


def test_absorption_without_a_wavemaker(tmp_path):
    res = run_cli("check", DAMBREAK, "--set", "absorption={}")
    _one_line(res, DAMBREAK, "absorption: active absorption corrects the motion of a wavemaker's "
                             "paddle, and the case has no [wavemaker]")
    res = run_cli("run", DAMBREAK, "--set", "damping={}", "--out", tmp_path / "o", "-q")
    _one_line(res, DAMBREAK, "damping.length: required here (the case has no [wavemaker]")


def test_design_tuning_needs_a_period(tmp_path):
    """A series signal states no period: the 'design' gain and delay need absorption.period
    (one line, exit 2); with it, or with the long-wave tuning, the case checks."""
    motion = tmp_path / "motion.csv"
    motion.write_text("time,x\n0,0\n1,0.01\n2,0\n3,-0.01\n4,0\n")
    series = ["--set", 'wavemaker.signal="series"', "--set", f'wavemaker.file="{motion}"']
    res = run_cli("check", REGULAR, *series, "--set", "absorption={drift_time=5.0}")
    _one_line(res, REGULAR, "absorption.period: required with signal = 'series' and gain or "
                            "phase = 'design'")
    for table in ("{drift_time=5.0, period=1.5}",
                  "{drift_time=5.0, gain='shallow', phase='lowpass'}"):
        res = run_cli("check", REGULAR, *series, "--set", f"absorption={table}")
        assert res.returncode == 0, res.stderr


def test_prediction_outside_the_flume():
    res = run_cli("motion", REGULAR, "--predict", "--at", "1.5,12")
    _one_line(res, REGULAR, "--at: the point x = 12 m is outside the flume")
    res = run_cli("motion", REGULAR, "--predict", "--at", "8")
    _one_line(res, REGULAR, "--at: the point x = 8 m lies over a wall polyline")
    res = run_cli("motion", REGULAR, "--at", "2")
    assert res.returncode == 2 and "--at goes with --predict" in res.stderr


@pytest.mark.parametrize("value", ["3", "0", "1.5", "two"])
def test_prediction_order_other_than_1_or_2(value):
    res = run_cli("motion", REGULAR, "--predict", "--order", value)
    _one_line(res, REGULAR, f"--order: must be 1 (linear) or 2 (second order), got '{value}'")
    res = run_cli("motion", REGULAR, "--order", "2")
    assert res.returncode == 2 and "--order goes with --predict" in res.stderr


def test_an_empty_common_window_stops_the_irregular_study_before_it_runs(tmp_path):
    """scripts/flume_lab.py irregular with gauges the beach's reflection reaches before the
    waves reach the farthest: one line naming the case file and gauges.elevation_x, exit 2,
    and nothing run."""
    import subprocess
    import sys

    from conftest import ROOT

    res = subprocess.run([sys.executable, str(ROOT / "scripts" / "flume_lab.py"), "irregular",
                          "--set", "gauges.elevation_x=[7.0, 17.0]", "--runs", str(tmp_path / "r"),
                          "--bench", str(tmp_path / "b")], capture_output=True, text=True,
                         cwd=ROOT, timeout=120)
    assert res.returncode == 2, res.stderr
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, res.stderr
    assert lines[0].startswith("flume_lab: error: cases/irregular_wave.toml: gauges.elevation_x: "
                               "the window common to the gauges at x = 7, 17 m is empty")
    assert not (tmp_path / "r" / "irregular").exists()
