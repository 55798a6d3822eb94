#!/usr/bin/env python
"""Stability suite: hard scenes, each run to its end or until the guard stops it.

    python scripts/stress.py            # the full matrix (about 40 min on one core)
    python scripts/stress.py --quick    # shorter end times (a few minutes)
    python scripts/stress.py --only still,gap

Prints a table and writes ``bench/stress.csv`` and ``bench/stress.md``: scene, settings,
outcome (finished / stopped by the guard / crashed), steps, max density deviation %, fluid
particles that crossed a wall, the largest speed against the physical bound of the scene, and
the mass error. A crash (any exception other than the guard's) is a bug; a guard stop is a
diagnosis, with its message.
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
import tempfile
import time
import traceback
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

from bench_speed import machine  # noqa: E402

from sphwave_cli.analysis import fluid_inside_walls  # noqa: E402
from sphwave_cli.case import load_case  # noqa: E402
from sphwave_cli.errors import NumericalFailure  # noqa: E402
from sphwave_cli.run import prepare  # noqa: E402
from sphwave_cli.solver.simulation import Simulation  # noqa: E402

G = 9.81
CASES = ROOT / "cases"
DAM = CASES / "dambreak_coarse.toml"
STILL = CASES / "still_water.toml"
SQRT_GH_DAM = math.sqrt(G * 2.0)

# A flume with a violent paddle: 0.5 m deep, stroke 0.3 m at 1.2 s, started without a ramp.
FLUME = """
name = "violent_paddle"
end_time = 4.0
[fluid]
c = 25.0
[particles]
dx = 0.025
[geometry.tank]
x0 = 0.0
width = 4.0
height = 1.2
walls = ["bottom", "right"]
[[geometry.blocks]]
x0 = 0.0
y0 = 0.0
width = 4.0
height = 0.5
[wavemaker]
x0 = 0.0
signal = "regular"
stroke = 0.3
period = 1.2
ramp_time = 0.0
"""

# A dam break through a narrow gap under a baffle, onto a sharp V-shaped obstacle.
GAP = """
[[geometry.walls]]
points = [[1.4, 3.0], [1.4, 0.12]]
layers = 3
solid = "left"
[[geometry.walls]]
points = [[2.4, 0.0], [2.6, 0.5], [2.8, 0.0]]
layers = 3
solid = "right"
"""


def scenes(quick):
    """(name, settings text, case path or text, overrides, end time, physical speed bound)."""
    short = 0.5 if quick else 1.0
    out = [
        ("still", "1 m still water, 10 s", STILL, [], 2.0 if quick else 10.0, math.sqrt(G * 1.0)),
        ("dam5s", "dam break a/25 to 5 s", DAM, [], 1.5 if quick else 5.0, 2 * SQRT_GH_DAM),
        ("c_low", "c = 5 sqrt(gH) = 22 m/s", DAM, ["fluid.c=22.1"], short, 2 * SQRT_GH_DAM),
        ("c_high", "c = 30 sqrt(gH) = 133 m/s", DAM, ["fluid.c=133"], short, 2 * SQRT_GH_DAM),
    ]
    for n in (10, 25, 50, 100):
        out.append((f"dx_a{n}", f"dx = a/{n}", DAM, [f"particles.dx={1.0 / n!r}"], short,
                    2 * SQRT_GH_DAM))
    for hf in (1.0, 1.5, 2.0):
        out.append((f"h{hf}", f"h = {hf} dx", DAM, [f"particles.h_factor={hf}"], short, 2 * SQRT_GH_DAM))
    for eps in (0.0, 0.5):
        out.append((f"eps{eps}", f"XSPH eps = {eps}", DAM, [f"physics.xsph_eps={eps}"], short, 2 * SQRT_GH_DAM))
    for cs in (0.0, 0.3):
        out.append((f"cs{cs}", f"SPS Cs = {cs}", DAM, [f"physics.sps_cs={cs}"], short, 2 * SQRT_GH_DAM))
    out += [
        ("paddle", "paddle stroke 0.3 m, T = 1.2 s, no ramp", FLUME, [], 2.0 if quick else 4.0,
         2 * math.sqrt(G * 0.5)),
        ("gap", "narrow gap (0.12 m = 3 dx) and a V corner", DAM.read_text() + GAP, [],
         short, 2 * SQRT_GH_DAM),
        ("jitter", "initial positions jittered 0.2 dx (seed 7)", DAM,
         ["particles.jitter=0.2", "particles.seed=7"], short, 2 * SQRT_GH_DAM),
        ("jitter_still", "still water jittered 0.2 dx", STILL,
         ["particles.jitter=0.2", "particles.seed=7"], short, math.sqrt(G * 1.0)),
    ]
    # What the default MLS filter buys (its rows run the paper as printed), and the
    # alternative of DualSPHysics, delta-SPH density diffusion in place of the filter, on the
    # scenes where the unfiltered model is noisiest.
    paper = ["physics.density_filter=none"]
    delta = paper + ["physics.density_diffusion=0.1"]
    out += [
        ("still_paper", "still, no density filter (the paper as printed)", STILL, paper,
         2.0 if quick else 10.0, math.sqrt(G * 1.0)),
        ("dam5s_paper", "dam5s, no density filter", DAM, paper, 1.5 if quick else 5.0,
         2 * SQRT_GH_DAM),
        ("dx_a100_paper", "dx_a100, no density filter", DAM, paper + ["particles.dx=0.01"], short,
         2 * SQRT_GH_DAM),
        ("dam5s_delta", "dam5s, delta-SPH 0.1 instead of the filter", DAM, delta,
         1.5 if quick else 5.0, 2 * SQRT_GH_DAM),
        ("c_low_delta", "c_low, delta-SPH 0.1 instead of the filter", DAM, ["fluid.c=22.1"] + delta,
         short, 2 * SQRT_GH_DAM),
        ("gap_delta", "gap, delta-SPH 0.1 instead of the filter", DAM.read_text() + GAP, delta,
         short, 2 * SQRT_GH_DAM),
        ("still_delta", "still, delta-SPH 0.1 instead of the filter", STILL, delta,
         2.0 if quick else 10.0, math.sqrt(G * 1.0)),
    ]
    return out


def run_scene(case_src, overrides, end_time, tmp: Path):
    if isinstance(case_src, str):
        path = tmp / "scene.toml"
        path.write_text(case_src)
    else:
        path = case_src
    case = load_case(path, list(overrides) + [f"end_time={end_time!r}"])
    scene, signal_ = prepare(case, path.parent)
    sim = Simulation(case, scene, paddle=signal_)
    mass0 = float(sim.mass[sim.kind == 0].sum())
    u_max = 0.0
    outcome, message = "finished", ""
    t0 = time.perf_counter()
    try:
        while sim.t < case.end_time * (1 - 1e-12):
            sim.step(case.end_time)
            if sim.stats.steps % 50 == 0:
                fluid = sim.kind == 0
                u_max = max(u_max, float(np.sqrt((sim.vx[fluid] ** 2 + sim.vy[fluid] ** 2).max())))
    except NumericalFailure as exc:
        outcome, message = "stopped by the guard", str(exc)
    except Exception as exc:  # a crash is a bug: keep the traceback for the report
        outcome, message = "crashed", f"{type(exc).__name__}: {exc}\n{traceback.format_exc()}"
    wall = time.perf_counter() - t0
    fluid = sim.kind == 0
    return {"outcome": outcome, "message": message, "t_end": sim.t, "steps": sim.stats.steps,
            "wall_s": wall, "particles": sim.n,
            "max_density_dev_pct": 100 * sim.stats.max_density_deviation,
            "crossed_walls": fluid_inside_walls(sim), "u_max": u_max,
            "u_median_end": float(np.median(np.hypot(sim.vx[fluid], sim.vy[fluid]))),
            "mass_error": float(sim.mass[fluid].sum()) - mass0}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", default="", help="comma-separated scene names")
    ap.add_argument("--out", default=str(ROOT / "bench"))
    args = ap.parse_args(argv)
    only = {s for s in args.only.split(",") if s}
    rows = []
    started = time.time()
    print(f"{'scene':13s} {'outcome':22s} {'t end':>6s} {'steps':>7s} {'wall s':>7s} "
          f"{'rho dev %':>9s} {'crossed':>7s} {'u_max/bound':>11s}", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for name, settings, src, overrides, end, bound in scenes(args.quick):
            if only and name not in only:
                continue
            r = run_scene(src, overrides, end, Path(tmp))
            r.update(scene=name, settings=settings, end_time=end, speed_bound=bound,
                     u_over_bound=r["u_max"] / bound, median_over_bound=r["u_median_end"] / bound)
            rows.append(r)
            print(f"{name:13s} {r['outcome']:22s} {r['t_end']:6.2f} {r['steps']:7d} "
                  f"{r['wall_s']:7.1f} {r['max_density_dev_pct']:9.2f} {r['crossed_walls']:7d} "
                  f"{r['u_over_bound']:11.2f}", flush=True)
            if r["message"]:
                print("    " + r["message"].splitlines()[0], flush=True)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cols = ["scene", "settings", "outcome", "end_time", "t_end", "steps", "wall_s", "particles",
            "max_density_dev_pct", "crossed_walls", "u_max", "speed_bound", "u_over_bound",
            "u_median_end", "median_over_bound", "mass_error", "message"]
    with open(out / "stress.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow([r[c] if c != "message" else r[c].splitlines()[0] if r[c] else "" for c in cols])
    m = machine()
    cmd = "python scripts/stress.py " + " ".join(argv if argv is not None else sys.argv[1:])
    lines = ["# Stability suite", "", f"Command: `{cmd.strip()}` ({(time.time() - started) / 60:.0f} min). "
             f"Machine: {m['cpu']}, {m['cores']} cores. Speed bound: 2 sqrt(g H) (Ritter) for the "
             "dam break and the paddle flume, sqrt(g H) for still water. u_max is the largest "
             "fluid speed over the run (sampled every 50 steps); the median is over the fluid at "
             "the end. Physics: the default (the paper's terms and the MLS density filter "
             "every 30 steps) unless the settings say otherwise.", "",
             "| scene | settings | outcome | t reached / end | steps | max density dev % | fluid inside walls | u_max / bound | median u at the end / bound | mass error |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['scene']} | {r['settings']} | {r['outcome']} | {r['t_end']:.2f} / "
                     f"{r['end_time']:g} | {r['steps']} | {r['max_density_dev_pct']:.2f} | "
                     f"{r['crossed_walls']} | {r['u_over_bound']:.2f} | {r['median_over_bound']:.3f} | "
                     f"{r['mass_error']:.1e} |")
    notes = [r for r in rows if r["message"]]
    if notes:
        lines += ["", "Messages:", ""] + [f"- {r['scene']}: {r['message'].splitlines()[0]}" for r in notes]
    (out / "stress.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out / 'stress.md'} and stress.csv")
    return 1 if any(r["outcome"] == "crashed" for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
