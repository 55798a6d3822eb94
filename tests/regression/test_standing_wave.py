"""The standing wave (cases/standing_wave.toml) at dx = d/10 for two periods: the scheme's own
damping of a linear sloshing mode, the quantity that decides how far a flume carries a wave.

Linear theory (Lamb 1932, Sec. 348): water's own viscosity damps this mode (d = 0.5 m,
k = pi / 1.6 m) at gamma = 2 nu k^2 = 8e-6 1/s, nothing in two periods; its period is
T = 2 pi / sqrt(g k tanh(k d)) = 1.649 s. Whatever decay is measured is the scheme's.

Measured with scripts/standing_wave.py --dx 0.05 --periods 2 (2026-12-17): the paper's
set-up of the wave cases (cubic h = 1.3 dx, dynamic walls, delta-SPH 0.1) loses 23.7 % of the
amplitude per period; the wave model (Wendland h = 2 dx, adami walls, Fourtakas diffusion,
symplectic) 1.4 %. The band (< 5 % per period) is the accuracy a flume needs to carry a wave
ten wavelengths within about a third of its height lost; the old set-up fails it by a factor 5.
"""
import math

import pytest

from conftest import CASES
from sphwave_cli.analysis.flow import standing_wave_decay
from sphwave_cli.case import load_case
from sphwave_cli.output.run_folder import read_gauge_csv
from sphwave_cli.run import run_case

CASE = CASES / "standing_wave.toml"
DX, PERIODS = 0.05, 2.0
WAVE_MODEL = ["particles.kernel=wendland", "particles.h_factor=2.0", "boundary.model=adami",
              "physics.density_diffusion_form=fourtakas", "time.integrator=symplectic"]
MAX_DECAY_PER_PERIOD = 0.05


def _linear_mode(case):
    g = math.hypot(*case.fluid.gravity)
    k = case.standing_wave.mode * math.pi / case.geometry.tank.width
    depth = case.geometry.blocks[0].height
    return k, 2.0 * math.pi / math.sqrt(g * k * math.tanh(k * depth))


def _decay(tmp_path, name, overrides):
    base = load_case(CASE, [f"particles.dx={DX}"])
    k, period = _linear_mode(base)
    assert period == pytest.approx(1.649, abs=1e-3)  # the case file's comment, independently
    case = load_case(CASE, overrides + [f"particles.dx={DX}", f"end_time={PERIODS * period}"])
    out = tmp_path / name
    run_case(case, CASE, out, threads=1)
    _, data = read_gauge_csv(out / "gauges_energy.csv")
    return standing_wave_decay(data[:, 0], data[:, 1], period, k, t_min=0.1 * period), period, data


def test_the_wave_model_keeps_the_standing_wave(tmp_path):
    decay, period, data = _decay(tmp_path, "wave_model", WAVE_MODEL)
    assert decay.peaks >= 3
    assert 0.0 <= decay.per_period < MAX_DECAY_PER_PERIOD, decay
    # the kinetic energy peaks twice a period: its mean peak spacing is T/2 of linear theory
    from sphwave_cli.analysis.flow import oscillation_peaks

    tp, ep = oscillation_peaks(data[:, 0], data[:, 1])
    tp = tp[(tp > 0.1 * period) & (ep > 0.5 * ep.max())]  # not the acoustic ripple at the troughs
    spacing = (tp[-1] - tp[0]) / (len(tp) - 1)
    assert spacing == pytest.approx(0.5 * period, rel=0.05)


@pytest.mark.slow  # the control of the band above: the paper's set-up compiled and run (12 s)
def test_the_papers_set_up_fails_the_same_band(tmp_path):
    """The band is not one every scheme meets: the shipped cubic set-up damps the mode far
    faster (so a change that makes the wave model as dissipative fails the test above)."""
    decay, _, _ = _decay(tmp_path, "paper_setup", [])
    assert decay.per_period > 3 * MAX_DECAY_PER_PERIOD, decay
