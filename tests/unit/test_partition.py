"""The pair loop's partition: stripes along the side the fluid spans, shared among as many lanes
as there are threads, the work balance computed from the partition, and the same bits whatever
the thread count."""
import dataclasses

import numba
import numpy as np
import pytest

from conftest import CASES
from sphwave_cli.case import load_case
from sphwave_cli.case.schema import TimeStepping
from sphwave_cli.setup.geometry import build_scene
from sphwave_cli.solver import simulation
from sphwave_cli.solver.integrators import INTEGRATORS
from sphwave_cli.solver.rates import balance
from sphwave_cli.solver.simulation import Simulation
from sphwave_cli.sph.neighbours import BandGrid


def _rows(counts):
    """A cell list's ``start`` for one cell per band-row with the given particle counts."""
    return np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)


def test_balance_counts_the_two_passes_largest_runs():
    """Eight stripes of 10 particles, even ones then odd ones: two threads take two stripes
    each in both passes (perfect, 1.0); three threads cannot split four stripes evenly, the
    largest run has two (20 particles) against 80 / 3 per thread: 40 / 26.7 = 1.5; one thread
    is always 1.0."""
    start = _rows([10] * 8)
    assert balance(start, 8, 1, 1, 1) == pytest.approx(1.0)
    assert balance(start, 8, 1, 1, 2) == pytest.approx(1.0)
    assert balance(start, 8, 1, 1, 3) == pytest.approx(40 / (80 / 3))
    # all the particles in one stripe: every other thread idles
    start = _rows([0, 0, 80, 0, 0, 0, 0, 0])
    assert balance(start, 8, 1, 1, 4) == pytest.approx(80 / 20)


def test_the_stripes_run_along_the_side_the_fluid_spans():
    """A tall column (x in [0, 0.2], y in [0, 1]) in a wide tank: stripes along y; once the
    same fluid lies flat along the tank (x in [0, 1], y in [0, 0.2]): along x."""
    grid = BandGrid((0.0, 2.0, 0.0, 1.2), 0.1, 200, 0, reach=2)
    rng = np.random.default_rng(0)
    tall_x, tall_y = rng.uniform(0, 0.2, 200), rng.uniform(0, 1.0, 200)
    grid.orient(tall_x, tall_y)
    # cells of 0.05 m: 40 along x, 24 along y; the band-rows (a) run across the stripes
    assert not grid.along_x and (grid.n_a, grid.n_b) == (24, 40)
    grid.orient(tall_y, tall_x)
    assert grid.along_x and (grid.n_a, grid.n_b) == (40, 24)


@pytest.fixture(scope="module")
def flume():
    return load_case(CASES / "regular_wave.toml", ["particles.dx=0.05", "time.integrator='pec'"])


def _state_after(case, steps, threads):
    before = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        sim = Simulation.from_case(case, build_scene(case))
        for _ in range(steps):
            sim.step()
        return sim.fields()
    finally:
        numba.set_num_threads(before)


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs two threads")
def test_the_wave_model_gives_the_same_bits_on_one_and_two_threads(flume):
    """One lane per thread: the partition changes with the thread count, the sums do not (every
    particle sums its pairs in the same order whatever the lanes)."""
    one, two = _state_after(flume, 60, 1), _state_after(flume, 60, 2)
    for key in ("x", "y", "vx", "vy", "rho"):
        assert np.array_equal(one[key], two[key]), key


@pytest.mark.parametrize("integrator, calls, extra", [
    ("pec", 11, []), ("symplectic", 20, []),
    ("verlet", 10, ["model='paper'"])])  # the paper's own scheme (and the pins' compiled loop)
def test_pec_evaluates_the_forces_once_a_step(monkeypatch, flume, integrator, calls, extra):
    """PEC predicts with the last step's midpoint rates: 10 steps take 11 evaluations (the
    first step has none to reuse); the symplectic scheme takes two a step, Verlet one. The
    cost estimate's evaluations a step (``evaluations_per_step``) is the count after the
    first step."""
    count = []
    real = simulation.compute_rates
    monkeypatch.setattr(simulation, "compute_rates", lambda *a: (count.append(1), real(*a)))
    case = load_case(CASES / "regular_wave.toml",
                     ["particles.dx=0.05", f"time.integrator='{integrator}'", *extra])
    sim = Simulation.from_case(case, build_scene(case))
    sim.step()
    first = len(count)
    for _ in range(9):
        sim.step()
    assert len(count) == calls
    assert len(count) - first == 9 * INTEGRATORS[integrator].evaluations_per_step


def test_every_integrator_the_case_allows_is_built():
    """``time.integrator``'s choices (the case schema) and the solver's schemes are one list."""
    field = next(f for f in dataclasses.fields(TimeStepping) if f.name == "integrator")
    choices = field.metadata["choices"]
    assert set(choices) == set(INTEGRATORS)
