"""One run from a validated case: scene, paddle signal, simulation and writers, with clean stops.

This is what ``sphwave run`` does, without click, so scripts (benchmarks, validation) can run
cases the same way. Imports flow case -> setup -> solver -> output; only ``cli`` sits above.
"""
from __future__ import annotations

import math
import shutil
import signal
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sphwave_cli import __version__
from sphwave_cli.case import to_toml
from sphwave_cli.case.schema import Case
from sphwave_cli.errors import CaseError, OutputError
from sphwave_cli.output.checkpoint import CheckpointWriter
from sphwave_cli.output.files import write_atomic
from sphwave_cli.output.forces import force_summary, motion_summary
from sphwave_cli.output.gauges import GaugeWriter, build_gauges
from sphwave_cli.output.run_folder import RESOLVED, SUMMARY
from sphwave_cli.output.summary import FluidSpeedMonitor, SolidsMonitor, SummaryWriter
from sphwave_cli.output.vtu import SnapshotWriter
from sphwave_cli.particles import Kind
from sphwave_cli.setup.geometry import Scene, build_scene
from sphwave_cli.solver.integrators import INTEGRATORS
from sphwave_cli.solver.settings import run_settings
from sphwave_cli.solver.simulation import Simulation
from sphwave_cli.solver.timestep import time_step

# The cost estimate's calibration: whole runs as shipped (output on) on this 2-core machine
# (AMD EPYC VM, 2026-12-25), in particle-steps/s counted with the step count of the start's
# Eq. 12 dt, so the dt's fall over a run (more steps than at rest: x1.26 for the dam break,
# x1.05-1.11 for the flumes) is inside them. Per kernel, i.e. per shipped model: the cubic at
# h = 1.3 dx is the paper's model (cases/dambreak.toml: 46 154 start-dt steps of 25 664
# particles in 4 min 34 s on 2 threads -> 4.32 M, 8 min 28 s on 1 -> 2.33 M); the Wendland at
# h = 2 dx the wave model (2 threads: regular_wave 86 s -> 3.74 M, flap_wave 160 s -> 3.69 M,
# irregular_wave 17 min 57 s -> 4.12 M; 1 thread: regular_wave 136 s -> 2.36 M, irregular_wave
# 33 min 13 s -> 2.23 M): 3.85 M and 2.3 M land within 8 % of each. The pair count, and so the
# cost, grows as h^2 from the calibration's h. How it was measured: docs/performance.md.
CALIBRATION = {  # kernel: (h / dx measured at, {threads: start-dt particle-steps/s})
    "cubic": (1.3, {1: 2.33e6, 2: 4.3e6}),
    "wendland": (2.0, {1: 2.3e6, 2: 3.85e6}),
}


def prepare(case: Case, case_dir: Path, source=None) -> Scene:
    """The scene of a case, its bodies and the paddle's signal with it. A set-up error names
    ``source`` (the case file)."""
    try:
        return build_scene(case, case_dir)
    except CaseError as exc:
        raise (exc.located(source) if source is not None else exc) from None


@dataclass
class Estimate:
    particles: dict
    h: float
    dt: float
    dt_limit: str
    steps: int  # at the start's dt
    evaluations: int  # particle-step evaluations of the rates, pair-count weighted
    kernel: str

    def seconds_on(self, threads: int) -> float:
        """The run's rough wall time on ``threads`` threads (CALIBRATION; more threads than
        it was measured on count as the most it was)."""
        h_factor, rates = CALIBRATION[self.kernel]
        rate = rates[min(max(int(threads), 1), max(rates))]
        return self.evaluations / rate

    @property
    def seconds(self) -> float:
        """On one thread (a sweep's default per case)."""
        return self.seconds_on(1)


def estimate(case: Case, scene: Scene) -> Estimate:
    """The Eq. 12 step at the start (accelerations ~ g, every moving body at its top speed)
    and a rough cost of the whole run."""
    g = scene.derived.g
    nu = case.fluid.nu if case.physics.laminar_viscosity else 0.0
    h_wall, u_wall = body_wall_speed(scene, case.end_time)
    ts = case.time
    dt, which = time_step(scene.derived.h, case.fluid.c, g / scene.derived.h, nu, h_wall, u_wall,
                          ts.cfl_sound, ts.cfl_force, ts.cfl_viscous, ts.iota)
    steps = int(math.ceil(case.end_time / dt))
    n = len(scene.particles)
    evals = INTEGRATORS[ts.integrator].evaluations_per_step
    kinds, mass = scene.particles.kind, scene.particles.mass
    m0 = scene.derived.rho0 * scene.derived.dx ** 2
    counts = {"fluid": int((kinds == Kind.FLUID).sum()), "wall": int((kinds == Kind.WALL).sum()),
              "paddle": int((kinds == Kind.PADDLE).sum()), "body": int((kinds == Kind.BODY).sum()),
              "total": n,
              # fluid re-spaced down to a sloped bed (setup.geometry.fill_sloped_beds)
              "filled": int(((kinds == Kind.FLUID) & (np.abs(mass - m0) > 1e-9 * m0)).sum())}
    kernel = case.particles.kernel
    pairs = (case.particles.h_factor / CALIBRATION[kernel][0]) ** 2
    return Estimate(counts, scene.derived.h, dt, which, steps, steps * n * evals * pairs, kernel)


def body_wall_speed(scene: Scene, t_end) -> tuple[float, float]:
    """(h, top speed) of the moving body that limits Eq. 12's moving-wall term most over the
    run (the smallest h / speed), (0, 0) when none moves."""
    best, out = math.inf, (0.0, 0.0)
    h = scene.particles.h
    for k, part in enumerate(scene.parts):
        if not part.moves:
            continue
        speed = part.motion.max_speed(t_end, part.radius)
        h_part = float(h[scene.particles.body == k][0])
        if speed > 0.0 and h_part / speed < best:
            best, out = h_part / speed, (h_part, speed)
    return out


def prepare_output(out_dir: Path, est: Estimate, case: Case) -> None:
    """Create the output folder and fail early (OutputError) if it is not writable or the disk
    cannot hold the run's snapshots."""
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        probe = out_dir / ".sphwave-write-test"
        probe.write_bytes(b"x" * 4096)
        probe.unlink()
    except OSError as exc:
        raise OutputError(f"{out_dir}: output folder is not writable ({exc.strerror or exc})") from None
    if case.output.snapshots:
        n_snap = int(case.end_time / case.output.snapshot_interval) + 2
        bytes_per = est.particles["total"] * (4 if case.output.float32 else 8) * 9 + 4096
        need = n_snap * bytes_per
        free = shutil.disk_usage(out_dir).free
        if need > free:
            raise OutputError(f"{out_dir}: the run needs about {need / 1e6:.0f} MB for {n_snap} "
                              f"snapshots but only {free / 1e6:.0f} MB are free (raise "
                              f"output.snapshot_interval or set output.float32 = true)")


def resolved_extra(case, scene, est, threads, case_dir) -> dict:
    return {"sphwave": {"version": __version__},
            "derived": {"case_dir": str(Path(case_dir).resolve()), **scene.derived.as_table(),
                        "dt_start": est.dt, "dt_start_limited_by": est.dt_limit,
                        "particles_fluid": est.particles["fluid"],
                        "particles_wall": est.particles["wall"],
                        "particles_paddle": est.particles["paddle"],
                        "particles_body": est.particles["body"],
                        "domain_bounds": list(scene.bounds), "threads": threads}}


class StopOnSignal:
    """SIGINT/SIGTERM ask the simulation to stop after the current step (so the writers close
    on a consistent state) instead of killing it mid-write."""

    EXIT_CODES = {signal.SIGINT: 130, signal.SIGTERM: 143}

    def __init__(self, sim):
        self.sim = sim
        self.received = None
        self._old = {}

    def __enter__(self):
        for sig in self.EXIT_CODES:
            try:
                self._old[sig] = signal.signal(sig, self._handle)
            except ValueError:  # not the main thread
                pass
        return self

    def _handle(self, signum, frame):
        self.received = signal.Signals(signum)
        self.sim.stop_request = self.received.name

    def __exit__(self, *exc):
        for sig, old in self._old.items():
            signal.signal(sig, old)
        return False

    @property
    def exit_code(self):
        return self.EXIT_CODES.get(self.received, 1)


def run_case(case: Case, case_path: Path, out_dir: Path, *, progress=None, max_steps=None,
             threads=None, snapshots=None):
    """Run a case into ``out_dir``. Returns (simulation, status, stopper); lets
    ``NumericalFailure`` propagate after the writers closed on the last good state."""
    scene = prepare(case, case_path.parent, source=case_path)
    est = estimate(case, scene)
    prepare_output(out_dir, est, case)
    write_atomic(out_dir / RESOLVED,
                 to_toml(case, resolved_extra(case, scene, est, threads, case_path.parent)))
    sim = Simulation(run_settings(case, scene), scene)
    return _run(sim, case, out_dir, case_path.parent, progress, max_steps, threads, snapshots)


def resume_case(out_dir: Path, *, end_time=None, progress=None, max_steps=None, threads=None):
    """Continue the run in ``out_dir`` from its checkpoint (to ``end_time``, default the case's)."""
    from sphwave_cli.output.run_folder import (CHECKPOINT, read_checkpoint, read_run_folder,
                                               read_summary)

    ckpt = out_dir / CHECKPOINT
    for path in (out_dir / RESOLVED, ckpt):
        if not path.exists():
            raise OutputError(f"{out_dir}: cannot resume: {path.name} is missing (the run wrote "
                              "no checkpoint yet, or this is not a sphwave output folder)")
    folder = read_run_folder(out_dir, end_time=end_time)
    case, case_dir, resolved = folder.case, folder.case_dir, folder.resolved_path
    state, meta = read_checkpoint(ckpt)
    scene = prepare(case, case_dir, source=resolved)
    sim = Simulation(run_settings(case, scene), scene)
    try:
        sim.load_state(state)
    except (ValueError, KeyError) as exc:
        raise OutputError(f"{ckpt}: does not match {resolved.name} ({exc})") from None
    if sim.t >= case.end_time * (1 - 1e-12):
        raise OutputError(f"{out_dir}: the run already reached t = {sim.t:g} s; give a later "
                          "--end-time to go on")
    previous = read_summary(out_dir, strict=True) or {}
    return _run(sim, case, out_dir, case_dir, progress, max_steps, threads, None,
                entries=meta["snapshots"], rows=meta["gauges"], previous=previous)


def write_prediction(case, case_dir, out_dir):
    """``gauges_elevation_linear.csv`` and ``gauges_elevation_order2.csv``: the linear and the
    second-order prediction of every elevation gauge at the gauge interval over the run
    (``wavemaker.prediction``, ``wavemaker.second_order``), beside the measured
    ``gauges_elevation.csv`` and in its layout (NaN at a gauge over a beach, where the
    constant-depth theory does not apply); nothing without a wavemaker or gauges. Returns the
    linear file's path (None when nothing was written)."""
    from sphwave_cli.output.gauges import csv_text, elevation_column
    from sphwave_cli.output.run_folder import PREDICTION, PREDICTION_ORDER2
    from sphwave_cli.setup.wavemaker import predict_case_gauges

    n = int(math.floor(case.end_time / case.output.gauge_interval + 1e-9)) + 1
    t = case.output.gauge_interval * np.arange(n)
    written = None
    for order, name in ((1, PREDICTION), (2, PREDICTION_ORDER2)):
        if order == 2 and case.wavemaker.kind != "piston":
            continue  # the second-order theory is a piston's
        try:
            predicted = predict_case_gauges(case, case_dir, t, order=order)
        except ValueError as exc:
            raise CaseError(f"wavemaker: {exc}") from None
        if predicted is None:
            return None
        xs, eta = predicted
        path = Path(out_dir) / name
        write_atomic(path, csv_text([elevation_column(x) for x in xs],
                                    [[a] + list(row) for a, row in zip(t, eta)]))
        written = written or path
    return written


def _run(sim, case, out_dir, case_dir, progress, max_steps, threads, snapshots, entries=None,
         rows=None, previous=None):
    write_prediction(case, case_dir, out_dir)
    speed = FluidSpeedMonitor(previous=(previous or {}).get("max_fluid_speed"))
    solids = SolidsMonitor(case, case.output.snapshot_interval, previous=previous)
    writers = [speed, solids]  # first: the summary written after the same step has their samples
    gauges = build_gauges(case, sim.scene)
    gauge_writer = GaugeWriter(out_dir, gauges, case.output.gauge_interval, rows=rows) if gauges else None
    if gauge_writer:
        writers.append(gauge_writer)
    snap_writer = None
    if case.output.snapshots if snapshots is None else snapshots:
        snap_writer = SnapshotWriter(out_dir, case.name, case.output.snapshot_interval,
                                     case.output.compression, case.output.float32, entries=entries)
        writers.append(snap_writer)
    bodies = None
    if gauge_writer is not None and any(p.forces or p.moves for p in sim.scene.parts):
        def bodies():
            return {"forces": force_summary(sim.scene, gauge_writer.rows),
                    "motions": motion_summary(sim.scene, gauge_writer.rows)}
    writers.append(SummaryWriter(out_dir / SUMMARY, case, previous=previous, speed=speed,
                                 solids=solids, bodies=bodies,
                                 extra={"threads": threads, "version": __version__}))
    interval = case.output.checkpoint_interval or case.output.snapshot_interval
    writers.append(CheckpointWriter(out_dir, interval, snap_writer, gauge_writer, case_dir))
    if progress is not None:
        writers.append(progress)
    with StopOnSignal(sim) as stopper:
        status = sim.run(writers, max_steps=max_steps)
    return sim, status, stopper


