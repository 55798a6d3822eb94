"""Case files: every shipped case loads; each kind of bad input gets a one-line, keyed error."""
import tomllib

import numpy as np
import pytest

from conftest import CASES
from sphwave_cli.case import case_from_dict, load_case, to_toml
from sphwave_cli.errors import CaseError

DAMBREAK = CASES / "dambreak.toml"


def errors_of(text, tmp_path, overrides=()):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(CaseError) as info:
        load_case(path, overrides)
    return info.value.messages


def base_text():
    return DAMBREAK.read_text()


@pytest.mark.parametrize("path", sorted(CASES.glob("*.toml")), ids=lambda p: p.name)
def test_shipped_case_sets_up_and_steps(path):
    """Every file in cases/ (globbed: a new case is covered without editing this) loads, comes
    back unchanged from its resolved TOML, sets up (its paddle signal, read relative to the
    case file, and its particles) and takes three steps from rest: no numerical failure, no
    fluid speed above 1 % of the speed of sound, no fluid particle moved by dx / 100 and no
    density 1 % from rho0. Measured: at most 0.33 % of c (at the irregular case's beach toe and
    the green-water deck; 0.16 % at the dam-break's free corner; the standing wave starts
    moving), 0.0025 dx, 0.6 % (the hydrostatic start):
    fluid placed inside a wall, a start out of balance or a jumping paddle would show."""
    from sphwave_cli.run import prepare
    from sphwave_cli.solver.simulation import Simulation

    case = load_case(path)
    doc = tomllib.loads(to_toml(case))
    assert case_from_dict(doc) == case
    scene = prepare(case, path.parent)
    assert (scene.paddle_signal is None) == (case.wavemaker is None)
    p = scene.particles
    fluid = p.kind == 0
    m0 = case.fluid.rho0 * case.particles.dx ** 2
    assert fluid.sum() > 0 and np.all(p.mass[~fluid] == pytest.approx(m0))
    # a particle filled down to a beach's face carries its spacing's share (0.75-1.5 dx)
    filled = fluid & (np.abs(p.mass - m0) > 1e-9 * m0)
    assert not filled.any() or (case.particles.fill_slopes and case.geometry.walls)
    assert np.all((p.mass[filled] >= 0.75 * m0 * (1 - 1e-9)) & (p.mass[filled] <= 1.5 * m0 * (1 + 1e-9)))
    sim = Simulation.from_case(case, scene)
    assert sim.run(max_steps=3) == "max_steps" and sim.stats.steps == 3 and sim.t > 0
    f = sim.fields()
    speed = np.hypot(f["vx"], f["vy"])[fluid]
    moved = np.hypot(f["x"] - p.x, f["y"] - p.y)[fluid]
    assert speed.max() < 0.01 * case.fluid.c
    assert moved.max() < 0.01 * case.particles.dx
    assert sim.stats.max_density_deviation < 0.01


def test_dambreak_case_is_the_papers():
    case = load_case(DAMBREAK)
    assert case.particles.dx == 0.01 and case.particles.h_factor == 1.3
    assert case.fluid.c == 100.0 and case.fluid.rho0 == 1000.0 and case.fluid.gamma == 7.0
    assert case.physics.xsph_eps == 0.03 and case.physics.sps and case.physics.sps_cs == 0.12
    assert case.physics.laminar_viscosity and case.fluid.nu == 1e-6
    assert case.physics.artificial_alpha == 0.0 and case.physics.density_diffusion == 0.0
    assert case.end_time == 1.5 and case.geometry.tank.width == 4.0 and case.geometry.tank.layers == 4
    (block,) = case.geometry.blocks
    assert (block.width, block.height) == (1.0, 2.0)
    assert case.gauges.surge_front and case.gauges.column_height


def test_schema_defaults_are_the_papers_and_sphysics():
    """What a case does not state comes from the cited sources, not from whatever the code
    holds: Coelho et al. (the paper) give rho0 = 1000, gamma = 7 (Eq. 7), h = 1.3 dx, XSPH
    eps = 0.03 (Eq. 13), Eq. 12's 0.25, 0.25, 0.125 and iota = 0.005, Cs = 0.12 (Violeau &
    Issa 2006), a wavemaker h of 0.3 dx, 4 wall layers; water's nu = 1e-6 m^2/s at 20 C;
    SPHysics' Yoshizawa CI = 0.0066 and density filter every 30 steps (docs/physics.md);
    Verlet's Euler step every 40 (DualSPHysics' default). Off by default: artificial
    viscosity, delta-SPH, the tensile correction (beyond the paper)."""
    from sphwave_cli.case import schema

    assert (schema.Fluid.rho0, schema.Fluid.gamma, schema.Fluid.nu) == (1000.0, 7.0, 1.0e-6)
    assert schema.Particles.h_factor == 1.3 and schema.Tank.layers == 4
    ph = schema.Physics
    assert (ph.laminar_viscosity, ph.sps, ph.sps_cs, ph.sps_ci, ph.xsph_eps) == (True, True, 0.12, 0.0066, 0.03)
    assert (ph.density_filter, ph.density_filter_every) == ("mls", 30)
    assert (ph.artificial_alpha, ph.density_diffusion, ph.tensile_correction) == (0.0, 0.0, False)
    ts = schema.TimeStepping
    assert (ts.integrator, ts.cfl_sound, ts.cfl_force, ts.cfl_viscous, ts.iota) == ("verlet", 0.25, 0.25, 0.125, 0.005)
    assert ts.verlet_euler_every == 40
    # the paddle's h: unset means the paper's 0.3 dx with dynamic walls
    from sphwave_cli.case.derived import PADDLE_H_FACTOR_DYNAMIC
    assert schema.Wavemaker.h_factor is None and PADDLE_H_FACTOR_DYNAMIC == 0.3
    assert schema.Wavemaker.layers == 4
    assert schema.Boundary.clamp_wall_density is True
    assert schema.Fluid().gravity == [0.0, -9.81]


def test_resolved_case_round_trips():
    case = load_case(DAMBREAK)
    doc = tomllib.loads(to_toml(case, {"sphwave": {"version": "x"}}))
    doc.pop("sphwave")
    assert case_from_dict(doc) == case


def test_unknown_key_with_did_you_mean(tmp_path):
    (msg,) = errors_of(base_text().replace("h_factor = 1.3", "h_fator = 1.3"), tmp_path)
    assert "bad.toml: particles.h_fator: unknown key (did you mean 'h_factor'?)" in msg


def test_wrong_type(tmp_path):
    (msg,) = errors_of(base_text().replace("c = 100.0", 'c = "fast"'), tmp_path)
    assert "fluid.c: must be a number, got a string ('fast')" in msg


def test_missing_required(tmp_path):
    (msg,) = errors_of(base_text().replace("c = 100.0\n", ""), tmp_path)
    assert "fluid.c: missing; required" in msg


@pytest.mark.parametrize("old,new,key,why", [
    ("dx = 0.01", "dx = -0.01", "particles.dx", "must be > 0"),
    ("dx = 0.01", "dx = 0", "particles.dx", "must be > 0"),
    ("h_factor = 1.3", "h_factor = 7.0", "particles.h_factor", "must be <= 3"),
    ("end_time = 1.5", "end_time = 0", "end_time", "must be > 0"),
    ("c = 100.0", "c = -5.0", "fluid.c", "must be > 0"),
    ("layers = 4", "layers = 2.5", "geometry.tank.layers", "must be an integer"),
])
def test_non_physical_values(tmp_path, old, new, key, why):
    messages = errors_of(base_text().replace(old, new, 1), tmp_path)
    assert any(f"bad.toml: {key}: {why}" in m for m in messages), messages


def test_fluid_outside_the_tank(tmp_path):
    (msg,) = errors_of(base_text().replace("width = 1.0", "width = 4.5"), tmp_path)
    assert "geometry.blocks[0]: fluid [0, 4.5] x [0, 2] is outside or overlaps the walls" in msg


def test_toml_syntax_error_names_the_line(tmp_path):
    (msg,) = errors_of(base_text().replace("[fluid]", "[fluid"), tmp_path)
    assert "bad.toml: TOML syntax error" in msg and "line" in msg


def test_all_errors_are_collected(tmp_path):
    text = base_text().replace("dx = 0.01", "dx = -1").replace("c = 100.0", "c = 0")
    assert len(errors_of(text, tmp_path)) == 2


def test_overrides_apply_and_are_checked(tmp_path):
    case = load_case(DAMBREAK, ["particles.dx=0.02", "physics.sps=false", "end_time=0.1"])
    assert case.particles.dx == 0.02 and not case.physics.sps and case.end_time == 0.1
    case = load_case(DAMBREAK, ["geometry.blocks.0.width=0.5", "time.integrator=symplectic"])
    assert case.geometry.blocks[0].width == 0.5 and case.time.integrator == "symplectic"
    with pytest.raises(CaseError, match="particles.dxx: unknown key"):
        load_case(DAMBREAK, ["particles.dxx=0.02"])
    with pytest.raises(CaseError, match="expected key.path=value"):
        load_case(DAMBREAK, ["particles.dx"])
    with pytest.raises(CaseError, match="'sympletic' is not allowed .did you mean 'symplectic'"):
        load_case(DAMBREAK, ["time.integrator=sympletic"])


def test_missing_file(tmp_path):
    with pytest.raises(CaseError, match="no such case file"):
        load_case(tmp_path / "nope.toml")


def test_long_undamped_run_warns_and_damping_silences_it():
    """The paper's model as printed gains energy over many steps: a run of more than
    UNDAMPED_STEPS with no density filter and neither damping term gets a warning; a short one,
    or one with the default Shepard filter or either term, does not."""
    from sphwave_cli.case import case_warnings
    from sphwave_cli.case.checks import UNDAMPED_STEPS

    printed = ["physics.density_filter=none"]
    paper = load_case(CASES / "dambreak.toml", printed)
    steps = paper.end_time * paper.fluid.c / (paper.time.cfl_sound * paper.particles.h_factor
                                              * paper.particles.dx)
    assert steps > UNDAMPED_STEPS
    assert any("density_filter" in w for w in case_warnings(paper))
    assert not any("density_filter" in w for w in case_warnings(load_case(CASES / "dambreak.toml")))
    short = load_case(CASES / "dambreak.toml", printed + ["end_time=0.1"])
    assert not any("density_filter" in w for w in case_warnings(short))
    for damped in ("physics.density_diffusion=0.1", "physics.artificial_alpha=0.01"):
        case = load_case(CASES / "dambreak.toml", printed + [damped])
        assert not any("density_filter" in w for w in case_warnings(case)), damped
