"""The progress line: no rate and no ETA until a step after the first (compiling) one has been
timed; then the ETA is the remaining simulated time over the rate measured since that step."""
from __future__ import annotations

import io
from types import SimpleNamespace

import pytest

from sphwave_cli.output import progress
from sphwave_cli.output.progress import ProgressWriter


class FakeSim:
    def __init__(self):
        self.t, self.n, self.dt_limit = 0.0, 1000, "sound"
        self.stats = SimpleNamespace(steps=0, dt_max=1e-3)


@pytest.fixture
def clock(monkeypatch):
    now = {"t": 100.0}
    monkeypatch.setattr(progress.time, "perf_counter", lambda: now["t"])
    return now


def step(sim, writer, clock, wall, dt, n=1):
    """n steps of dt, ending at wall-clock ``wall``; the writer sees each (as Simulation.run)."""
    for _ in range(n):
        sim.t += dt
        sim.stats.steps += 1
    clock["t"] = wall
    writer.due(sim.t)


def test_no_eta_before_a_rate(clock):
    sim, w = FakeSim(), ProgressWriter(1.0, stream=io.StringIO())
    w.start(sim)
    assert "ETA --" in w.line(sim) and "-- steps/s" in w.line(sim)  # step 0
    # the first step compiles for 600 s: still no rate (it would read ETA 166:40:00)
    step(sim, w, clock, 700.0, 1e-3)
    assert "ETA --" in w.line(sim)
    assert w.rates(sim) is None


def test_eta_from_the_rate_after_the_first_step(clock):
    sim, w = FakeSim(), ProgressWriter(1.0, stream=io.StringIO())
    w.start(sim)
    step(sim, w, clock, 700.0, 1e-3)           # compile: t = 0.001 s at wall 700 s
    step(sim, w, clock, 702.0, 1e-3, n=20)     # 20 steps in 2 s: t = 0.021 s
    # by hand: 10 steps/s, 0.020 s / 2 s = 0.01 simulated s per s; (1 - 0.021) / 0.01 = 97.9 s
    steps_per_s, sim_rate = w.rates(sim)
    assert steps_per_s == pytest.approx(10.0)
    assert sim_rate == pytest.approx(0.01)
    line = w.line(sim)
    assert line.endswith("ETA 1:38")
    assert "10 steps/s" in line and "0.01 M particle-steps/s" in line


def test_written_line_at_step_zero(clock):
    out = io.StringIO()
    sim, w = FakeSim(), ProgressWriter(2.0, stream=out)
    w.start(sim)
    w.write(sim)
    assert out.getvalue().rstrip().endswith("ETA --")
