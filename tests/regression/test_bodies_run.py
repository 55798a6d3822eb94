"""Bodies in runs: the loads' files and summary, a moving body resumed bit for bit, the
hydrostatic loads of the shipped cases, and bad body input (one keyed line, exit code 2)."""
import json

import numpy as np
import pytest

from conftest import CASES, run_cli
from sphwave_cli.output.run_folder import read_run_folder

GATE = """
[[bodies]]
name = "gate"
shape = "box"
x0 = 1.0
y0 = 0.0
width = 0.08
height = 1.2
motion = { kind = "lift", speed = 2.0, accel_time = 0.02 }
forces = true
"""


def gate_case(tmp_path):
    """The coarse dam break with a gate lifted at 2 m/s in front of the column's face."""
    path = tmp_path / "gate.toml"
    path.write_text((CASES / "dambreak_coarse.toml").read_text() + GATE)
    return path


@pytest.mark.slow  # three runs of the CLI (34 s cold): the default tier's largest item; the
# floating box's resume test below keeps a body's resume and loads in the default tier
def test_a_lifted_gate_resumes_bit_for_bit_and_writes_its_loads(tmp_path):
    case = gate_case(tmp_path)
    args = ["--end-time", "0.06", "-q", "--set", "output.snapshot_interval=0.02",
            "--set", "geometry.tank.forces=['right']"]
    whole, part = tmp_path / "whole", tmp_path / "part"
    assert run_cli("run", case, "--out", whole, *args).returncode == 0
    assert run_cli("run", case, "--out", part, "--max-steps", "200", *args).returncode == 0
    res = run_cli("run", "--resume", part, "-q")
    assert res.returncode == 0, res.stderr
    for name in ("forces_gate.csv", "body_gate.csv", "forces_right.csv", "gauges_surge.csv"):
        assert (whole / name).read_text() == (part / name).read_text(), name
    folder = read_run_folder(whole)
    header, data = folder.forces("gate")
    assert header == ["time", "Fx_pairs", "Fy_pairs", "Mz_pairs", "Fx_face", "Fy_face",
                      "Mz_face", "power_pairs"]
    assert np.isnan(data[0, 1]) and np.all(np.isfinite(data[1:, 1:]))  # no evaluation at t = 0
    # the column leans on the gate (x = 1.0, its face to the water at the left): pushed to +x
    assert data[-1, 1] > 0 and data[-1, 4] > 0
    _, state = folder.body_state("gate")
    assert state[-1, 2] == pytest.approx(0.6 + 0.5 * 2.0 * 0.02 + 2.0 * (0.06 - 0.02), abs=1e-9)
    summary = json.loads((whole / "summary.json").read_text())
    gate = summary["forces"]["gate"]
    assert gate["reference"] == pytest.approx([1.04, 0.6])
    assert gate["Fx_pairs"]["mean"] > 0 and set(gate["Fx_face"]) == {"peak", "peak_t", "mean"}
    assert summary["particles"]["body"] == folder.summary()["particles"]["body"] > 0


@pytest.mark.parametrize("model", ["paper", "wave"])
def test_a_gate_at_rest_holds_the_column_by_both_methods(tmp_path, model):
    """The coarse dam break's column (H = 2 m) held by a gate two dx thick whose lift has not
    begun: its thrust rho g H^2 / 2 = 19 620 N/m within 3 % by both methods, and by the faces
    no vertical load (its foot stands on the bed, no water under it). The faces read the water
    in front of each face only: before, the dry face read the column through the gate (Fx by
    the faces 1 and 18 N/m in all) and the foot the bed's pressure beside it (1 547 and 1 638
    N/m upward)."""
    path = tmp_path / "gate.toml"
    gate = GATE.replace("height = 1.2", "height = 2.2").replace(
        "accel_time = 0.02", "accel_time = 0.02, start = 10.0")
    path.write_text((CASES / "dambreak_coarse.toml").read_text() + gate)
    out = tmp_path / "run"
    res = run_cli("run", path, "--out", out, "-q", "--end-time", "0.5",
                  "--set", f"model='{model}'", "--set", "output.snapshots=false")
    assert res.returncode == 0, res.stderr
    header, data = read_run_folder(out).forces("gate")
    col = dict(zip(header, data[data[:, 0] >= 0.25].T))
    for m in ("pairs", "face"):
        assert col[f"Fx_{m}"].mean() == pytest.approx(19620.0, rel=0.03), m
    assert abs(col["Fy_face"].mean()) < 1e-3 * 19620.0


def test_still_water_thrust_and_buoyancy_at_coarse_spacing(tmp_path):
    """The shipped still water (the paper's walls) and submerged box (the wave model) at
    dx = 0.05 m, 0.5 s: the right wall's thrust within 3 % of rho g d^2 / 2 = 4905 N/m and the
    box's buoyancy within 5 % of rho g V = 784.8 N/m by both methods, its horizontal force
    within 2 % of the buoyancy (bench/bodies.md has the dx ladder)."""
    for name in ("still_water", "submerged_box"):
        out = tmp_path / name
        res = run_cli("run", CASES / f"{name}.toml", "--out", out, "-q", "--end-time", "0.5",
                      "--set", "particles.dx=0.05", "--set", "output.snapshots=false")
        assert res.returncode == 0, res.stderr
    header, data = read_run_folder(tmp_path / "still_water").forces("right")
    late = data[:, 0] >= 0.25
    col = dict(zip(header, data[late].T))
    for m in ("Fx_pairs", "Fx_face"):
        assert col[m].mean() == pytest.approx(4905.0, rel=0.03), m
    header, data = read_run_folder(tmp_path / "submerged_box").forces("box")
    late = data[:, 0] >= 0.25
    col = dict(zip(header, data[late].T))
    for m in ("pairs", "face"):
        assert col[f"Fy_{m}"].mean() == pytest.approx(784.8, rel=0.05), m
        assert abs(col[f"Fx_{m}"].mean()) < 0.02 * 784.8, m
        # its moment about the reference point 0.1 m left of the centre: the buoyancy's
        assert col[f"Mz_{m}"].mean() == pytest.approx(78.48, rel=0.1), m


def test_the_paddle_at_rest_feels_the_still_water_thrust(tmp_path):
    """The regular-wave flume at dx = 0.05 m over its first 0.6 s (the ramp has moved the
    paddle less than 3 mm): the paddle's force within 2 % of rho g d^2 / 2 = 1226.2 N/m by
    both methods (by the pairs it lacked 9 % while the floor under its foot kept the corner's
    horizontal reaction: solver.bodies.WallShares), its moment about its foot on the bed within
    5 % of rho g d^3 / 6 = 204.4 N m/m (the push to -x above the foot turns it counter-clockwise)."""
    out = tmp_path / "paddle"
    res = run_cli("run", CASES / "regular_wave.toml", "--out", out, "-q", "--end-time", "0.6",
                  "--set", "particles.dx=0.05", "--set", "output.snapshots=false",
                  "--set", "wavemaker.forces=true")
    assert res.returncode == 0, res.stderr
    header, data = read_run_folder(out).forces("paddle")
    col = dict(zip(header, data[data[:, 0] >= 0.3].T))
    for m in ("pairs", "face"):
        assert -col[f"Fx_{m}"].mean() == pytest.approx(1226.2, rel=0.02), m
        assert col[f"Mz_{m}"].mean() == pytest.approx(204.4, rel=0.05), m  # counter-clockwise


@pytest.mark.parametrize("extra, expect", [
    ("[[bodies]]\nname = 'b2'\nx0 = 0.9\ny0 = 0.35\nwidth = 0.2\nheight = 0.1\ndisplace = true\n",
     "bodies[1]: 'b2' overlaps bodies[0] ('box')"),
    ("", "bodies[0]: overlaps the initial fluid of geometry.blocks[0]"),
    ("[[bodies]]\nname = 'out'\nx0 = 1.9\ny0 = 1.2\nwidth = 0.3\nheight = 0.1\n",
     "bodies[1]: the body [1.9, 2.2] x [1.2, 1.3] is outside the tank"),
    ("[[bodies]]\nname = 'dot'\nx0 = 1.5\ny0 = 1.2\nwidth = 0.01\nheight = 0.01\n",
     "bodies[1] ('dot'): no particles at dx = 0.025 m"),
    ("[[bodies]]\nname = 'g'\nx0 = 1.5\ny0 = 1.1\nwidth = 0.1\nheight = 0.1\nmotion = 'fly'\n",
     "bodies[1].motion.kind: 'fly' is not allowed; allowed: fixed, table, lift"),
    ("[[bodies]]\nname = 'g'\nx0 = 1.5\ny0 = 1.1\nwidth = 0.1\nheight = 0.1\n"
     "motion = { kind = 'table', file = 'none.csv' }\n",
     "bodies[1].motion.file: the motion table"),
    ("[[bodies]]\nname = 'g'\nx0 = 1.5\ny0 = 1.1\nwidth = 0.1\nheight = 0.1\n"
     "motion = { kind = 'lift', speed = 5.0 }\n",
     "bodies[1].motion: 'g' moves at up to 5 m/s, more than a tenth of fluid.c (4.5 m/s)"),
    ("[[bodies]]\nname = 'g'\nx0 = 1.5\ny0 = 1.1\nwidth = 0.1\nheight = 0.1\n"
     "motion = { kind = 'lift', speed = 1.0, accel_time = 0.1 }\n",
     "bodies[1].motion: the motion takes 'g' to"),
    ("[[bodies]]\nname = 'right'\nx0 = 1.5\ny0 = 1.1\nwidth = 0.1\nheight = 0.1\n",
     "bodies[1].name: 'right' is already the name of a tank wall"),
    ("[[bodies]]\nname = 'c'\nshape = 'circle'\nx0 = 1.5\ncenter = [1.5, 1.2]\nradius = 0.05\n",
     "bodies[1].x0: not a key of shape = 'circle'"),
])
def test_bad_body_input_is_one_line_and_exit_2(tmp_path, extra, expect):
    base = (CASES / "submerged_box.toml").read_text()
    if expect and expect.startswith("bodies[0]: overlaps"):
        base = base.replace("displace = true", "displace = false")
    path = tmp_path / "bad.toml"
    path.write_text(base + extra)
    lid = ["--set", "geometry.tank.walls=['left', 'bottom', 'right', 'top']"]
    res = run_cli("check", path, *(lid if "takes 'g'" in expect else []))
    assert res.returncode == 2, res.stdout + res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"sphwave: error: {path}: "), lines
    assert expect in lines[0], lines
    assert "Traceback" not in res.stderr


@pytest.mark.parametrize("override, expect", [
    ("bodies.0.motion.density=0.0", "bodies[0].motion.density: must be > 0 kg/m^3, got 0"),
    ("bodies.0.motion.density=-5.0", "bodies[0].motion.density: must be > 0 kg/m^3, got -5"),
    ("bodies.0.motion={kind='free', mass=0.0}", "bodies[0].motion.mass: must be > 0 kg/m"),
    ("bodies.0.motion={kind='free', density=500.0, spring={anchor=[1.0, 0.0], stiffness=-1.0}}",
     "bodies[0].motion.spring.stiffness: must be >= 0 N/m/m, got -1"),
    ("bodies.0.motion={kind='free', density=500.0, dofs=[]}",
     "bodies[0].motion.dofs: every degree of freedom is fixed"),
    ("bodies.0.y0=-0.05", "bodies[0]: the body [0.85, 1.15] x [-0.05, 0.15] is outside the tank"),
])
def test_bad_floating_input_is_one_line_and_exit_2(override, expect):
    """Issue 26's bad input on the shipped floating box: a density or mass of zero or below, a
    spring of negative stiffness, no degree of freedom left, a box starting in the bed."""
    res = run_cli("check", CASES / "floating_box.toml", "--set", override)
    assert res.returncode == 2, res.stdout + res.stderr
    lines = res.stderr.strip().splitlines()
    path = CASES / "floating_box.toml"
    assert len(lines) == 1 and lines[0].startswith(f"sphwave: error: {path}: "), lines
    assert expect in lines[0], lines


def test_dynamic_walls_without_the_repulsive_force_check():
    """``boundary.repulsive = false`` with dynamic walls (DualSPHysics' DBC): check names it."""
    res = run_cli("check", CASES / "dambreak_coarse.toml", "--set", "boundary.repulsive=false")
    assert res.returncode == 0 and "dynamic walls (no repulsive force)" in res.stdout


@pytest.mark.slow  # a pair-loop variant of its own to compile (about 11 s cold)
def test_dynamic_walls_without_the_repulsive_force_run(tmp_path):
    """... and a run works (it crashed with a TypeError before)."""
    res = run_cli("run", CASES / "dambreak_coarse.toml", "--out", tmp_path / "o", "-q",
                  "--max-steps", "5", "--set", "boundary.repulsive=false")
    assert res.returncode == 0, res.stderr


def test_check_lists_the_bodies_and_names_adami_walls():
    res = run_cli("check", CASES / "submerged_box.toml")
    assert res.returncode == 0
    assert "adami walls (no-slip, Eq. 14 backstop" in res.stdout and "dynamic" not in res.stdout
    assert "body 'box': 128 particles, area 0.08 m^2; fixed, forces written" in res.stdout
    assert "body 'right': 256 particles; fixed, forces written" in res.stdout


def test_a_floating_box_resumes_bit_for_bit_and_floats(tmp_path):
    """The floating box at dx = 0.05 m: a run resumed from its checkpoint writes the same
    motion and loads bit for bit as one run straight through; the same on one thread; and it
    floats (its weight carried by the fluid within 10 %, its centre within dx of its start)."""
    case = CASES / "floating_box.toml"
    args = ["--end-time", "0.15", "-q", "--set", "particles.dx=0.05",
            "--set", "output.snapshot_interval=0.05"]
    whole, part, one = tmp_path / "whole", tmp_path / "part", tmp_path / "one"
    assert run_cli("run", case, "--out", whole, *args).returncode == 0
    assert run_cli("run", case, "--out", part, "--max-steps", "100", *args).returncode == 0
    res = run_cli("run", "--resume", part, "-q")
    assert res.returncode == 0, res.stderr
    assert run_cli("run", case, "--out", one, "--threads", "1", *args).returncode == 0
    for name in ("body_box.csv", "forces_box.csv"):
        text = (whole / name).read_text()
        assert text == (part / name).read_text() == (one / name).read_text(), name
    folder = read_run_folder(whole)
    header, data = folder.body_state("box")
    col = dict(zip(header, data[1:].T))
    assert np.mean(col["Fy_fluid"]) == pytest.approx(500.0 * 0.06 * 9.81, rel=0.1)
    assert np.abs(col["y"] - 0.5).max() < 0.05 and np.abs(col["x"] - 1.0).max() < 0.05
    summary = json.loads((whole / "summary.json").read_text())
    assert set(summary["motions"]["box"]) >= {"x", "y", "angle_deg", "max_speed"}


def test_forces_on_a_wall_the_tank_lacks_is_one_line_and_exit_2():
    res = run_cli("check", CASES / "regular_wave.toml", "--set", "geometry.tank.forces=['left']")
    assert res.returncode == 2
    (line,) = res.stderr.strip().splitlines()
    assert "geometry.tank.forces: 'left' is not a wall of this tank" in line


def test_each_body_writes_its_own_loads(tmp_path):
    """A free body listed before a fixed one that writes its forces (the loads' slots follow
    the bodies in order, free ones always summed): the fixed box's file holds its own
    buoyancy, not the floater's."""
    text = (CASES / "submerged_box.toml").read_text().replace("[[bodies]]", """[[bodies]]
name = "floater"
x0 = 0.2
y0 = 0.9
width = 0.2
height = 0.2
displace = true
motion = { kind = "free", density = 500.0, dofs = ["heave"] }

[[bodies]]""", 1)
    path = tmp_path / "two.toml"
    path.write_text(text)
    out = tmp_path / "out"
    res = run_cli("run", path, "--out", out, "-q", "--end-time", "0.2", "--set", "particles.dx=0.05",
                  "--set", "output.snapshots=false")
    assert res.returncode == 0, res.stderr
    header, data = read_run_folder(out).forces("box")
    col = dict(zip(header, data[1:].T))
    assert np.mean(col["Fy_pairs"]) == pytest.approx(784.8, rel=0.1)  # the box's buoyancy
