#!/usr/bin/env python
"""Throughput of the time loop: particle-steps per second, pair interactions per second, and
where the time goes (neighbour search, fused pair loop, SPS stress, integration, output).

Runs a fixed number of steps of a case at chosen resolutions and thread counts, after a warm-up
(compilation and a few steps), and prints a table and writes JSON. Examples::

    python scripts/bench_speed.py                          # paper's dam break, 1 and 2 threads
    python scripts/bench_speed.py --sizes 5000,24000,100000,500000 --threads 1,2
    python scripts/bench_speed.py --set physics.sps=false --set physics.xsph_eps=0
    python scripts/bench_speed.py --physics-table          # cost of each switch

Particle counts are met by scaling dx of the case (the dam break: 20 000 fluid particles at
dx = 0.01). Run it on an otherwise idle machine; the numbers are wall-clock.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

from sphwave_cli.machine import machine
from sphwave_cli.particles import Kind


def count_pairs(sim) -> int:
    """Interacting pairs (i < j within 2 h_ij, not both solid) of the current state, each
    counted once, as the pair loop evaluates them."""
    import numpy as np
    from scipy.spatial import cKDTree

    tree = cKDTree(np.column_stack([sim.x, sim.y]))
    pairs = tree.query_pairs(2.0 * float(sim.h.max()), output_type="ndarray")
    if len(pairs) == 0:
        return 0
    i, j = pairs[:, 0], pairs[:, 1]
    r = np.hypot(sim.x[i] - sim.x[j], sim.y[i] - sim.y[j])
    fluid = sim.kind == Kind.FLUID
    return int(np.count_nonzero((r < sim.h[i] + sim.h[j]) & (fluid[i] | fluid[j])))


def bench_one(case_path, overrides, target_particles, threads, steps, warmup, with_output,
              started=None):
    import numba

    from sphwave_cli.case import load_case
    from sphwave_cli.output.vtu import write_vtu
    from sphwave_cli.setup.geometry import build_scene
    from sphwave_cli.solver.simulation import Simulation
    from sphwave_cli.solver.timing import PhaseTimer

    numba.set_num_threads(threads)
    case = load_case(case_path, overrides)
    if target_particles:
        fluid0 = build_scene(case).particles.count(0)
        dx = case.particles.dx * math.sqrt(fluid0 / target_particles)
        case = load_case(case_path, list(overrides) + [f"particles.dx={dx!r}"])
    scene = build_scene(case)
    sim = Simulation(case, scene)
    sim.step()
    # interpreter start to the end of the first step: imports, scene, numba cache load
    startup = time.perf_counter() - started if started is not None else float("nan")
    for _ in range(warmup - 1):
        sim.step()
    timers = sim.timer = PhaseTimer()
    out_dir = Path(os.environ.get("TMPDIR", "/tmp")) / "sphwave_bench"
    out_dir.mkdir(exist_ok=True)
    t0 = time.perf_counter()
    for k in range(steps):
        sim.step()
    wall = time.perf_counter() - t0
    out_seconds = 0.0
    if with_output:
        t1 = time.perf_counter()
        write_vtu(out_dir / "bench.vtu", sim.fields())
        out_seconds = time.perf_counter() - t1
    # the run's peak (stepping and a snapshot write), before the pair count's k-d tree
    peak_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    pairs = count_pairs(sim)
    evals = 2 if case.time.integrator == "symplectic" else 1
    n = sim.n
    other = wall - sum(timers.seconds.values())
    shares = {k: v / wall for k, v in sorted(timers.seconds.items())}
    shares["python/other"] = other / wall
    return {"particles": n, "fluid": int(sim.scene.particles.count(0)), "dx": case.particles.dx,
            "threads": threads, "steps": steps, "wall_s": wall,
            "particle_steps_per_s": n * steps / wall, "pairs_per_step": pairs,
            "pair_interactions_per_s": pairs * steps * evals / wall,
            "shares": shares, "snapshot_write_s": out_seconds,
            "peak_rss_mb": peak_kb / 1024, "bytes_per_particle_peak": peak_kb * 1024 / n,
            "startup_s": startup}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", default=str(ROOT / "cases" / "dambreak.toml"))
    ap.add_argument("--sizes", default="", help="fluid particle counts, comma separated "
                    "(default: the case as it is)")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--warmup", type=int, default=30)
    ap.add_argument("--set", dest="overrides", action="append", default=[])
    ap.add_argument("--physics-table", action="store_true",
                    help="also time the case with each of the paper's terms switched off")
    ap.add_argument("--json", default=str(ROOT / "bench" / "speed.json"))
    args = ap.parse_args(argv)

    sizes = [int(s) for s in args.sizes.split(",") if s] or [0]
    threads = [int(t) for t in args.threads.split(",")]
    variants = [(f"the case as shipped ({Path(args.case).name})" if not args.overrides
                 else "with " + ", ".join(args.overrides), [])]
    if args.physics_table:
        variants += [("no density filter (the paper)", ["physics.density_filter=none"]),
                     ("Shepard filter", ["physics.density_filter=shepard"]),
                     ("no SPS", ["physics.sps=false"]), ("no XSPH", ["physics.xsph_eps=0"]),
                     ("no laminar viscosity", ["physics.laminar_viscosity=false"]),
                     ("none of the three", ["physics.sps=false", "physics.xsph_eps=0",
                                            "physics.laminar_viscosity=false"])]
    rows = []
    md = Path(args.json).with_suffix(".md")
    print(f"{'variant':22s} {'particles':>9s} {'thr':>3s} {'steps':>5s} {'wall s':>7s} "
          f"{'M p-steps/s':>11s} {'M pairs/s':>9s}  time shares", flush=True)
    for label, extra in variants:
        for n in sizes:
            for t in threads:
                steps = args.steps if not n or n <= 100000 else max(args.steps // 5, 20)
                r = bench_in_child(args.case, args.overrides + extra, n, t, steps, args.warmup)
                r["variant"] = label
                rows.append(r)
                shares = " ".join(f"{k} {100 * v:.0f}%" for k, v in r["shares"].items())
                print(f"{label:22s} {r['particles']:9d} {t:3d} {steps:5d} {r['wall_s']:7.2f} "
                      f"{r['particle_steps_per_s'] / 1e6:11.2f} "
                      f"{r['pair_interactions_per_s'] / 1e6:9.1f}  {shares}", flush=True)
    doc = {"machine": machine(), "command": " ".join([Path(sys.argv[0]).name] + (argv or sys.argv[1:])),
           "case": args.case, "overrides": args.overrides, "results": rows}
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    Path(args.json).write_text(json.dumps(doc, indent=2) + "\n")
    md.write_text(markdown(doc))
    print(f"wrote {args.json} and {md}")


def bench_in_child(case, overrides, n, threads, steps, warmup) -> dict:
    """One measurement in a fresh interpreter: its own thread pool, and its own peak memory
    (ru_maxrss never goes down within a process)."""
    spec = json.dumps({"case": case, "overrides": overrides, "n": n, "threads": threads,
                       "steps": steps, "warmup": warmup})
    out = subprocess.run([sys.executable, __file__, "--child", spec], capture_output=True,
                         text=True, check=False)
    if out.returncode != 0:
        raise SystemExit(f"benchmark child failed ({spec}):\n{out.stderr[-2000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def child(spec: str) -> None:
    """The --child entry point: time one configuration, print its JSON on the last line."""
    t0 = time.perf_counter()
    a = json.loads(spec)
    r = bench_one(a["case"], a["overrides"], a["n"], a["threads"], a["steps"], a["warmup"], True,
                  started=t0)
    print(json.dumps(r))


def markdown(doc: dict) -> str:
    m = doc["machine"]
    lines = [f"# Speed: {Path(doc['case']).name}", "",
             f"Command: `python scripts/{doc['command']}`  ",
             f"Machine: {m['cpu']}, {m['cores']} cores, Python {m['python']}, numba {m['numba']}  ",
             f"Date: {time.strftime('%Y-%m-%d %H:%M', time.gmtime())} UTC", "",
             "Each row is a fresh process: warm-up steps first (numba cache load, thread pool), "
             "then the timed steps (no output; the write of one VTU snapshot is timed after them); "
             "peak memory is the "
             "process's peak RSS (interpreter, numba and LLVM included), per particle.", "",
             "| variant | particles | threads | steps | wall s | M particle-steps/s | "
             "M pair evaluations/s | first step after s | snapshot s | peak RSS MB | "
             "bytes/particle | time shares |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in doc["results"]:
        shares = ", ".join(f"{k} {100 * v:.0f} %" for k, v in r["shares"].items())
        lines.append(f"| {r['variant']} | {r['particles']} | {r['threads']} | {r['steps']} | "
                     f"{r['wall_s']:.2f} | {r['particle_steps_per_s'] / 1e6:.2f} | "
                     f"{r['pair_interactions_per_s'] / 1e6:.1f} | {r['startup_s']:.2f} | "
                     f"{r['snapshot_write_s']:.3f} | "
                     f"{r['peak_rss_mb']:.0f} | {r['bytes_per_particle_peak']:.0f} | {shares} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--child":
        child(sys.argv[2])
    else:
        main()
