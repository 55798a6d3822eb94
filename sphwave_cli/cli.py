"""The ``sphwave`` command line (click). The only module that imports click.

Exit codes: 0 done, 2 bad case file or usage, 3 numerical failure, 130/143 stopped by
SIGINT/SIGTERM (after writing a final snapshot and summary), 1 anything else.
"""
from __future__ import annotations

import os
import shutil
import sys
import traceback
from pathlib import Path

import click

from sphwave_cli import __version__
from sphwave_cli.errors import SphwaveError

CASE_ARG = click.argument("case_file", metavar="CASE.toml",
                          type=click.Path(dir_okay=False, path_type=Path))
SET_OPT = click.option("--set", "overrides", multiple=True, metavar="KEY.PATH=VALUE",
                       help="Override one case value, e.g. --set particles.dx=0.02 "
                            "(repeatable; the value is read as TOML, a bare word as a string).")


def _fail(exc: SphwaveError):
    for line in str(exc).splitlines():
        click.echo(f"sphwave: error: {line}", err=True)
    sys.exit(exc.exit_code)


def _guarded(fn):
    """Turn expected failures into one-line messages and exit codes, never tracebacks."""
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except SphwaveError as exc:
            _fail(exc)
        except click.ClickException:  # usage errors: click prints them, exit 2
            raise
        except KeyboardInterrupt:
            click.echo("sphwave: interrupted", err=True)
            sys.exit(130)
        except BrokenPipeError:  # the reader went away (`sphwave check ... | head`): as a pipe
            # stage should, stop quietly, and keep Python from reporting the closed stdout again
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            sys.exit(141)
        except Exception as exc:  # a bug: say so plainly, traceback only on request
            if os.environ.get("SPHWAVE_DEBUG"):
                traceback.print_exc()
            click.echo(f"sphwave: internal error: {type(exc).__name__}: {exc} "
                       "(set SPHWAVE_DEBUG=1 for the traceback)", err=True)
            sys.exit(1)
    wrapper.__name__ = fn.__name__
    wrapper.__doc__ = fn.__doc__
    return wrapper


def _load(case_file, overrides, end_time=None):
    from sphwave_cli.case import case_warnings, load_case

    overrides = list(overrides)
    if end_time is not None:
        overrides.append(f"end_time={end_time!r}")
    case = load_case(case_file, overrides)
    for w in case_warnings(case):
        click.echo(f"sphwave: warning: {case_file}: {w}", err=True)
    return case


def _set_threads(threads):
    import numba

    if threads is not None:
        if threads < 1:
            raise click.BadParameter("must be >= 1", param_hint="--threads")
        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    return numba.get_num_threads()


@click.group(context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(__version__, prog_name="sphwave")
def main():
    """sphwave: 2D weakly compressible SPH for free-surface water flows.

    Describe a scene in a TOML case file (see cases/), then run it:

    \b
        sphwave check cases/dambreak.toml     # validate, count particles, estimate cost
        sphwave run cases/dambreak.toml       # write VTU/PVD snapshots, gauge CSVs, summary

    Open OUT/<name>.pvd in ParaView; gauges are CSV files with a header row.
    """


@main.command()
@click.argument("case_file", metavar="[CASE.toml]", required=False,
                type=click.Path(dir_okay=False, path_type=Path))
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path),
              help="Output folder (default: out/<case name>).")
@click.option("--end-time", type=float, help="Simulated time to stop at (overrides end_time).")
@SET_OPT
@click.option("--resume", "resume_dir", type=click.Path(file_okay=False, path_type=Path),
              help="Continue the stopped, interrupted or finished run in this folder from its "
                   "checkpoint (with --end-time to go further); bit for bit the same as an "
                   "uninterrupted run.")
@click.option("--quiet", "-q", is_flag=True, help="No progress display.")
@click.option("--threads", type=int, help="Threads for the kernels (default: all cores).")
@click.option("--max-steps", type=int, help="Stop after this many steps (for smoke tests).")
@click.option("--overwrite", is_flag=True, help="Replace the results of an earlier run in the folder.")
@_guarded
def run(case_file, out_dir, end_time, overrides, resume_dir, quiet, threads, max_steps, overwrite):
    """Run CASE.toml and write its results.

    The output folder gets case.resolved.toml (every default filled in), snapshots/*.vtu and
    <name>.pvd (ParaView), gauges_*.csv, summary.json (particles, steps, wall time,
    throughput, dt range, density deviation, how the run ended) and checkpoint.npz (for
    --resume; written every output.checkpoint_interval and at the end).

    Exit codes: 0 done, 2 bad case or usage, 3 numerical failure (the last good state is
    kept as the final snapshot), 130/143 stopped by Ctrl-C/SIGTERM (final snapshot,
    checkpoint and summary written first; continue with --resume OUT_DIR).
    """
    from sphwave_cli.errors import NumericalFailure
    from sphwave_cli.output.progress import ProgressWriter, format_duration
    from sphwave_cli.output.run_folder import read_summary
    from sphwave_cli.run import resume_case, run_case

    if (case_file is None) == (resume_dir is None):
        raise click.UsageError("give a CASE.toml to run, or --resume OUT_DIR to continue a run")
    n_threads = _set_threads(threads)
    if resume_dir is not None:
        if overrides or out_dir:
            raise click.UsageError("--resume continues a run as it was: --set and --out do not apply")
        out_dir = resume_dir
        end = end_time

        def start(progress):
            return resume_case(resume_dir, end_time=end, progress=progress, max_steps=max_steps,
                               threads=n_threads)
    else:
        case = _load(case_file, overrides, end_time)
        out_dir = out_dir or Path("out") / case.name
        _claim_output(out_dir, overwrite)
        end = case.end_time

        def start(progress):
            return run_case(case, case_file, out_dir, progress=progress, max_steps=max_steps,
                            threads=n_threads)
    progress = None if quiet else ProgressWriter(end)
    try:
        sim, status, stopper = start(progress)
    except NumericalFailure as exc:
        click.echo(f"sphwave: error: {exc}", err=True)
        click.echo(f"sphwave: the last good state is the final snapshot in {out_dir}", err=True)
        sys.exit(exc.exit_code)
    if progress is not None:
        progress.end_time = sim.stepping.end_time
    summary = read_summary(out_dir, strict=True)
    if not quiet or status != "finished":
        rate = summary["particle_steps_per_s"] or 0.0
        click.echo(f"{summary['case']}: {status} at t = {sim.t:.6g} s after {summary['steps']} "
                   f"steps, {format_duration(summary['wall_time_s'])} wall, {rate / 1e6:.2f} M "
                   f"particle-steps/s; max density deviation "
                   f"{summary['max_density_deviation_pct']:.2f} %; results in {out_dir}", err=True)
    _warn_inside_solids(summary, out_dir)
    if status == "interrupted":
        sys.exit(stopper.exit_code)


def _warn_inside_solids(summary: dict, out_dir: Path) -> None:
    """One warning line when fluid went through a wall (``summary.json``'s guard counts), or
    else when it went past a wall's first layer of particles."""
    end, most = summary.get("fluid_inside_solids"), summary.get("max_fluid_inside_solids")
    if end or most:
        click.echo(f"sphwave: warning: {end} fluid particle(s) inside solids at the end, at most "
                   f"{most} at the samples, first at t = "
                   f"{summary.get('fluid_inside_solids_first_t'):.4g} s (more than dx behind a "
                   f"wall's face: fluid went through a wall; fluid_inside_solids in "
                   f"{out_dir / 'summary.json'})", err=True)
        return
    deep, where = summary.get("max_wall_penetration_dx") or 0.0, summary.get("deepest_at")
    if deep > 0.5 and where:
        click.echo(f"sphwave: warning: fluid went {deep:.2f} dx behind a wall's face, past its "
                   f"first layer of particles (0.5 dx), at ({where[0]:.4g}, {where[1]:.4g}) m, "
                   f"t = {where[2]:.4g} s; at most {summary.get('max_fluid_past_first_layer')} "
                   f"particle(s) past it at once (max_wall_penetration_dx in "
                   f"{out_dir / 'summary.json'})", err=True)


def _claim_output(out_dir: Path, overwrite: bool):
    from sphwave_cli.errors import OutputError
    from sphwave_cli.output.run_folder import SUMMARY

    if (out_dir / SUMMARY).exists():
        if not overwrite:
            raise OutputError(f"{out_dir}: holds the results of an earlier run; use --overwrite "
                              "to replace them or --out for another folder")
        shutil.rmtree(out_dir / "snapshots", ignore_errors=True)
        for old in (list(out_dir.glob("gauges_*.csv")) + list(out_dir.glob("forces_*.csv"))
                    + list(out_dir.glob("body_*.csv")) + list(out_dir.glob("*.pvd"))):
            old.unlink()


@main.command()
@CASE_ARG
@SET_OPT
@_guarded
def check(case_file, overrides):
    """Validate CASE.toml without running it.

    Prints the particle counts, h, c, the Eq. 12 time step at the start, the estimated number
    of steps and a rough run time on one thread and on all (calibrated on whole runs of the
    shipped cases on a 2-core machine; another machine scales it by its speed).
    """
    from sphwave_cli.output.progress import format_duration
    from sphwave_cli.run import estimate, prepare

    case = _load(case_file, overrides)
    scene = prepare(case, case_file.parent, source=case_file)
    signal_ = scene.paddle_signal
    est = estimate(case, scene)
    p = est.particles
    click.echo(f"{case_file}: case {case.name!r} is valid")
    solids = [f"{p[k]} {k}" for k in ("wall", "paddle", "body") if p[k]]
    click.echo(f"  particles: {p['total']} ({p['fluid']} fluid, {', '.join(solids)})")
    d = scene.derived
    if p["filled"]:
        click.echo(f"  fluid filled down to the sloped beds (particles.fill_slopes): "
                   f"{p['filled']} particles re-spaced, masses 0.75-1.5 rho0 dx^2")
    click.echo(f"  dx = {d.dx:g} m, {case.particles.kernel} kernel, h = {d.h:.4g} m, "
               f"c = {case.fluid.c:g} m/s, {_wall_model_text(case, d)}")
    click.echo(f"  Eq. 12 dt at the start = {est.dt:.4g} s (limited by {est.dt_limit})")
    import numba

    threads = numba.config.NUMBA_NUM_THREADS
    on_all = f", {format_duration(est.seconds_on(threads))} on {threads}" if threads > 1 else ""
    click.echo(f"  end time {case.end_time:g} s: about {est.steps} steps at that dt; roughly "
               f"{format_duration(est.seconds)} on one thread{on_all} (as measured on 2 cores, "
               "docs/performance.md)")
    if signal_ is not None:
        click.echo(f"  wavemaker: {signal_.describe()}")
    for line in _absorber_lines(case, scene, signal_):
        click.echo(f"  {line}")
    for line in _body_lines(scene):
        click.echo(f"  {line}")


def _wall_model_text(case, d):
    """The wall model in words: dynamic walls with or without Eq. 14, or adami walls with their
    slip and the Eq. 14 backstop when on."""
    if case.boundary.model == "dynamic":
        force = (f"r0 = {d.r0:.4g} m, D = {d.D:.4g} m^2/s^2" if d.r0 is not None
                 else "no repulsive force")
        return f"dynamic walls ({force})"
    slip = case.boundary.slip.replace("_", "-")
    backstop = (f", Eq. 14 backstop r0 = {d.r0:.4g} m, D = {d.D:.4g} m^2/s^2"
                if d.r0 is not None else "")
    return f"adami walls ({slip}{backstop})"


def _body_lines(scene):
    """One line per body: its particles, what it is, how it moves, and what it writes."""
    lines = []
    for part in scene.parts:
        if part.count == 0:
            continue
        size = ""
        if part.area is not None:
            mass = f", mass {part.mass:.4g} kg/m" if part.mass is not None else ""
            size = f", area {part.area:.4g} m^2{mass}"
        forces = ", forces written" if part.forces else ""
        lines.append(f"body {part.name!r}: {part.count} particles{size}; "
                     f"{part.motion.describe()}{forces}")
    return lines


def _absorber_lines(case, scene, signal_):
    """What ``check`` says about active absorption and the damping zone, defaults resolved."""
    from sphwave_cli.case.derived import damping_extent
    from sphwave_cli.solver.absorption import absorber_for

    lines = []
    absorber = absorber_for(case, scene, signal_)
    if absorber is not None:
        lines.append(f"active absorption: probe {absorber.probe_x:.3g} m ahead of the paddle, "
                     f"low-pass {absorber.filter_time:.3g} s, gain {absorber.gain:.3g} 1/s, "
                     f"delay {absorber.delay:.3g} s, drift time {absorber.drift_time:.3g}"
                     f" s, largest offset from the target {absorber.max_offset:.3g} m")
    extent = damping_extent(case)
    if extent is not None:
        x0, length = extent
        lines.append(f"damping zone: x = {x0:.4g} to {x0 + length:.4g} m (length {length:.4g} m), "
                     f"strength {case.damping.strength:g} 1/s")
    return lines


@main.command()
@CASE_ARG
@SET_OPT
@click.option("--out", "out_file", type=click.Path(dir_okay=False, path_type=Path),
              help="Write the CSV to this file instead of printing it.")
@click.option("--dt", "dt", type=float, default=0.01, show_default=True, help="Sampling interval, s.")
@click.option("--predict", is_flag=True,
              help="Instead of the motion, the linear-theory elevation it makes at the "
                   "elevation gauges (columns eta_x<x>, the layout of gauges_elevation.csv).")
@click.option("--at", "at", metavar="X1,X2,...",
              help="With --predict: these x positions (m) instead of the case's gauges.")
@click.option("--order", "order", metavar="1|2",
              help="With --predict: 1, the linear prediction (default), or 2, the "
                   "second-order one (bound sum and difference waves and the paddle's free "
                   "waves added; sphwave_cli/wavemaker/second_order.py).")
@_guarded
def motion(case_file, overrides, out_file, dt, predict, at, order):
    """Print or write the wavemaker's displacement and velocity (the paper's Fig. 5) without
    running the SPH; with --predict, the linear-theory prediction of the surface elevation that
    motion makes at each gauge (every Fourier component of the whole motion, ramp included,
    through the paddle's transfer function, piston or flap, at its own kd and propagated with
    its own wavenumber; sphwave_cli/wavemaker/prediction.py); with --order 2 the second-order
    prediction. A flap's motion is its displacement at the still-water level."""
    from sphwave_cli.errors import CaseError
    from sphwave_cli.output.files import write_atomic
    from sphwave_cli.output.gauges import csv_text, elevation_column
    from sphwave_cli.setup.wavemaker import paddle_signal
    from sphwave_cli.wavemaker.signals import motion_table

    case = _load(case_file, overrides)
    signal_ = paddle_signal(case, case_file.parent)
    if signal_ is None:
        raise CaseError(f"{case_file}: wavemaker: the case has no [wavemaker] table")
    if dt <= 0:
        raise click.BadParameter("must be > 0", param_hint="--dt")
    if at is not None and not predict:
        raise click.UsageError("--at goes with --predict")
    if order is not None and not predict:
        raise click.UsageError("--order goes with --predict")
    if order is not None and order.strip() not in ("1", "2"):
        raise CaseError(f"{case_file}: --order: must be 1 (linear) or 2 (second order), got "
                        f"{order!r}")
    order = int(order) if order is not None else 1
    t, x, u = motion_table(signal_, case.end_time, dt)
    if predict:
        from sphwave_cli.setup.wavemaker import case_prediction

        points = None
        if at is not None:
            try:
                points = [float(v) for v in at.split(",") if v.strip()]
            except ValueError:
                points = []
            if not points:
                raise click.BadParameter(f"{at!r}: expected comma-separated x in m, e.g. 7,8.5",
                                         param_hint="--at")
        try:
            predictor, xs = case_prediction(case, case_file.parent, points, order=order)
        except ValueError as exc:
            key = "--at" if points is not None else "gauges.elevation_x"
            raise CaseError(f"{case_file}: {key}: {exc}") from None
        eta = predictor.elevation(t)
        text = csv_text([elevation_column(v) for v in xs], [[a] + list(r) for a, r in zip(t, eta)])
    else:
        text = "time,x,u\n" + "".join(f"{a:.6f},{b:.8g},{c:.8g}\n" for a, b, c in zip(t, x, u))
    if out_file:
        write_atomic(out_file, text)
        click.echo(f"wrote {len(t)} rows to {out_file}", err=True)
    else:
        click.echo(text, nl=False)



@main.command()
@click.argument("sweep_file", metavar="SWEEP.toml", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--dry-run", is_flag=True,
              help="List the cases, their folders, what each needs (run, resume, done) and the "
                   "estimated cost; run nothing.")
@click.option("--scheduler", metavar="ADDRESS",
              help="Run on an existing Dask cluster, e.g. tcp://host:8786 (started with `dask "
                   "scheduler` and `dask worker ADDRESS --nthreads 1`).")
@click.option("--scheduler-file", type=click.Path(dir_okay=False, path_type=Path),
              help="Run on the cluster whose scheduler wrote this file (dask scheduler "
                   "--scheduler-file FILE).")
@click.option("--workers", type=int,
              help="Workers of the embedded local cluster (default: cores // threads per case).")
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path),
              help="Output folder (instead of the sweep file's out).")
@click.option("--retry-failed", is_flag=True,
              help="Run again the cases that failed numerically (otherwise kept as failed: "
                   "runs are deterministic).")
@click.option("--timeout", "connect_timeout", type=float, default=10.0, show_default=True,
              help="Seconds to wait for the scheduler to answer.")
@click.option("--quiet", "-q", is_flag=True,
              help="No progress line (the sweep log, OUT/sweep.log, still gets every event).")
@_guarded
def sweep(sweep_file, dry_run, scheduler, scheduler_file, workers, out_dir, retry_failed,
          connect_timeout, quiet):
    """Run every case of SWEEP.toml on Dask: an embedded local cluster by default, or an
    existing one (--scheduler, --scheduler-file, or the file's [cluster] table for SLURM/PBS).

    Each case runs as `sphwave run` would, in OUT/<case folder> (named from its parameters),
    with its log in run.log. A rerun skips finished cases and resumes interrupted ones from
    their checkpoints. OUT/manifest.json records every case; OUT/sweep_summary.csv has one row
    per case (parameters, status, cost, scalar results); `sphwave plot OUT` plots them.

    Exit codes: 0 every case finished, 2 bad sweep file or unreachable scheduler (before
    anything runs), 3 a case failed (one line each), 130/143 stopped by Ctrl-C/SIGTERM
    (running cases write their final state first; rerun to continue).
    """
    import signal

    from sphwave_cli.sweep import Where, load_sweep, run_sweep
    from sphwave_cli.sweep.engine import Stopped, dry_run_lines
    from sphwave_cli.sweep.plan import plan

    if scheduler and scheduler_file:
        raise click.UsageError("give --scheduler or --scheduler-file, not both")
    if workers is not None and (scheduler or scheduler_file):
        raise click.UsageError("--workers sizes the local cluster; an existing cluster has its own")
    if workers is not None and workers < 1:
        raise click.BadParameter("must be >= 1", param_hint="--workers")
    spec = load_sweep(sweep_file, out=out_dir)
    planned = plan(spec, retry_failed)
    if dry_run:
        for line in dry_run_lines(spec, planned):
            click.echo(line)
        return
    from sphwave_cli.machine import usable_cores

    if workers is not None and workers * spec.threads > usable_cores():
        click.echo(f"sphwave: warning: {workers} workers x {spec.threads} thread(s) per case is "
                   f"more than the {usable_cores()} cores: the cases will slow each other down",
                   err=True)

    def on_term(signum, frame):
        raise Stopped(143)

    old_term = signal.signal(signal.SIGTERM, on_term)
    try:
        outcome = run_sweep(spec, Where(scheduler, scheduler_file, workers, connect_timeout),
                            retry_failed=retry_failed, quiet=quiet, planned=planned)
    except Stopped as exc:  # before the cases were submitted
        click.echo("sphwave: stopped", err=True)
        sys.exit(exc.code)
    finally:
        signal.signal(signal.SIGTERM, old_term)
    from sphwave_cli.output.progress import format_duration

    counts = {}
    for r in outcome.records:
        counts[r["status"]] = counts.get(r["status"], 0) + 1
    for r in outcome.failed:
        click.echo(f"sphwave: failed: {r['name']}: {r['message'] or 'see its run.log'}", err=True)
    click.echo(f"sweep: {', '.join(f'{n} {s}' for s, n in counts.items())}; ran {outcome.ran} "
               f"case(s) in {format_duration(outcome.wall_s)}; results in "
               f"{spec.out / 'sweep_summary.csv'}", err=True)
    if outcome.exit_code:
        sys.exit(outcome.exit_code)


OUT_DIR_ARG = click.argument("out_dir", metavar="OUT_DIR",
                             type=click.Path(file_okay=False, path_type=Path))
SIZE_OPT = click.option("--size", nargs=2, type=int, metavar="W H",
                        help="Image width and height in pixels.")


def _parse_times(text):
    """``--times 0.3,0.6`` -> [0.3, 0.6]; None stays None."""
    from sphwave_cli.errors import OutputError

    if text is None:
        return None
    try:
        times = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        times = []
    if not times:
        raise OutputError(f"--times {text!r}: expected comma-separated times in s, e.g. 0.3,0.6")
    return times


@main.command()
@OUT_DIR_ARG
@click.option("--field", default="pressure", show_default=True,
              help="Colour the fluid by pressure, velocity (the speed), density or vorticity.")
@click.option("--times", help="Comma-separated times (s): draw the snapshot nearest each.")
@click.option("--every", type=int, help="Draw every Nth snapshot (default: all of them).")
@click.option("--out", "png_dir", type=click.Path(file_okay=False, path_type=Path),
              help="Folder for the PNG frames (default: OUT_DIR/frames).")
@click.option("--movie", type=click.Path(dir_okay=False, path_type=Path),
              help="Also join the frames into a movie: .gif, or .mp4 with imageio-ffmpeg installed.")
@click.option("--fps", type=float, default=10.0, show_default=True, help="Movie frames per second.")
@SIZE_OPT
@click.option("--range", "clim", nargs=2, type=float, metavar="LO HI",
              help="Colour range in the colour bar's units (kPa for pressure; default: the "
                   "0.5-99.5 percentiles of the fluid values over the drawn frames).")
@click.option("--quiet", "-q", is_flag=True, help="No progress display.")
@_guarded
def render(out_dir, field, times, every, png_dir, movie, fps, size, clim, quiet):
    """Draw the particles of a run's snapshots as PNG frames (off-screen, no display needed).

    Fluid particles are coloured by --field with a colour bar (one range for all frames), walls
    are grey, and each frame shows the simulated time. Frames are named
    <name>_<field>_<snapshot>.png.
    """
    from sphwave_cli.viz.render import check_offscreen, plan_render

    plan = plan_render(out_dir, field, _parse_times(times), every, png_dir, size, clim, movie, fps)
    check_offscreen()
    if quiet:
        pngs = plan.render()
    else:
        with click.progressbar(length=len(plan.frames), label=f"rendering {field}",
                               file=sys.stderr, show_pos=True) as bar:
            pngs = plan.render(on_frame=lambda: bar.update(1))
    if not quiet:
        click.echo(f"wrote {len(pngs)} frames to {plan.png_dir}"
                   + (f" and {plan.movie}" if plan.movie else ""), err=True)


@main.command()
@OUT_DIR_ARG
@click.option("--out", "png_dir", type=click.Path(file_okay=False, path_type=Path),
              help="Folder for the PNG plots (default: OUT_DIR/plots).")
@SIZE_OPT
@click.option("--quiet", "-q", is_flag=True, help="Do not list the files written.")
@click.option("--x", "x_key", metavar="PARAMETER",
              help="Sweep folder: the parameter on the x axis (default: the sweep's first).")
@click.option("--y", "y_key", metavar="RESULT",
              help="Sweep folder: the result to plot, a column of sweep_summary.csv (default: "
                   "wall_time_s).")
@click.option("--by", "by_key", metavar="PARAMETER",
              help="Sweep folder: one line per value of this parameter (default: per "
                   "combination of the other parameters).")
@_guarded
def plot(out_dir, png_dir, size, quiet, x_key, y_key, by_key):
    """Plot a run's gauge CSVs and its wavemaker motion as PNG files, or, for a sweep's output
    folder (it holds manifest.json), a result of its cases against a parameter.

    Elevation against time with the linear-theory prediction of each gauge beside it (when the
    run has a wavemaker), and the spectrum of each gauge, measured and predicted; pressure
    against time; the wall pressure sensors, with the experiment's first-impact peak median and
    2.5-97.5 % band at each (when the case names it: gauges.reference); the dam-break surge front and column height in the dimensionless X*, H*, t*
    with the Koshizuka & Oka (1996) experiment; the paddle's displacement and velocity. For a
    sweep: --y (a column of sweep_summary.csv) against --x.
    """
    if (out_dir / "manifest.json").exists():
        from sphwave_cli.viz.sweep_plot import plot_sweep

        written, notes = plot_sweep(out_dir, x_key, y_key, by_key, png_dir, size)
        for note in notes:
            click.echo(f"sphwave: note: {out_dir}: {note}", err=True)
        if not quiet:
            for path in written:
                click.echo(f"wrote {path}", err=True)
        return
    if x_key or y_key or by_key:
        raise click.UsageError("--x, --y and --by are for a sweep's output folder (with "
                               "manifest.json)")
    from sphwave_cli.viz.plot import plot_run

    written, notes = plot_run(out_dir, png_dir, size)
    for note in notes:
        click.echo(f"sphwave: warning: {out_dir}: {note}", err=True)
    if not quiet:
        for path in written:
            click.echo(f"wrote {path}", err=True)


if __name__ == "__main__":
    main()
