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
from sphwave_cli.solver.integrators import INTEGRATORS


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


def count_candidates(sim) -> int:
    """Candidate pairs the pair loop visits in one evaluation of the current cell lists
    (``solver.rates._stripe_pairs``): for each fluid particle, the rest of its own cell and the
    cells after it in its band-row and the 2 reach + 1 cells of the next ``reach`` band-rows
    (fluid, each pair once), and every solid in the (2 reach + 1)^2 cells around it."""
    import numpy as np

    g = sim.band_grid
    r, n_a, n_b = g.reach, g.n_a, g.n_b
    fluid = np.diff(g.fluid.start[:n_a * n_b + 1]).reshape(n_a, n_b).astype(np.int64)
    solid = np.diff(g.solid.start[:n_a * n_b + 1]).reshape(n_a, n_b).astype(np.int64)

    def shifted_sum(counts, rows, cols):
        total = np.zeros_like(counts)
        for da in rows:
            for db in cols:
                src = np.zeros_like(counts)
                a0, a1 = max(da, 0), n_a + min(da, 0)
                b0, b1 = max(db, 0), n_b + min(db, 0)
                src[a0 - da:a1 - da, b0 - db:b1 - db] = counts[a0:a1, b0:b1]
                total += src
        return total

    own = int((fluid * (fluid - 1) // 2).sum())
    ahead = shifted_sum(fluid, [0], range(1, r + 1)) + shifted_sum(fluid, range(1, r + 1),
                                                                  range(-r, r + 1))
    walls = shifted_sum(solid, range(-r, r + 1), range(-r, r + 1))
    return own + int((fluid * ahead).sum()) + int((fluid * walls).sum())


def inspect_pair_loop(sim) -> dict:
    """The compiled pair loop of this case's terms (a fresh compilation: numba cannot inspect
    cached code): its floating-point instructions, scalar and packed (vectorised), from the
    assembly, and the CPU's peak double-precision flops per cycle and core."""
    import re

    import numba

    from sphwave_cli.solver import rates

    terms = sim._pair_terms()
    particles = rates.PairParticles(sim.x, sim.y, sim.vx, sim.vy, sim.rho, sim.vol, sim.mass,
                                    sim.h, sim.h_fluid)
    args = (sim.kernel, particles, rates.pair_grid(sim.band_grid), terms, sim.walls, sim.loads,
            0, sim.rates, 0, 0)
    sig = tuple(rates._stripe_pairs.typeof_pyval(a) for a in args)
    fresh = numba.njit(error_model="numpy", fastmath=True)(rates._stripe_pairs.py_func)
    fresh.compile(sig)
    asm = fresh.inspect_asm(sig)
    ops = re.findall(r"^\s+(v?(?:add|sub|mul|div|sqrt|max|min|fn?m(?:add|sub)\d*)([sp])([sd]))\s+"
                     r"([^\n]*)", asm, re.M)
    scalar = sum(1 for _, sp, _, _ in ops if sp == "s")
    packed = sum(1 for _, sp, _, _ in ops if sp == "p")
    fma = sum(1 for name, _, _, _ in ops if "fm" in name or "fnm" in name)
    flags = Path("/proc/cpuinfo").read_text() if Path("/proc/cpuinfo").exists() else ""
    width = 8 if " avx512f" in flags else 4 if " avx2" in flags else 2
    per_cycle = width * 2 * (2 if " fma" in flags else 1)  # two FMA pipes assumed
    mhz = [float(v) for v in re.findall(r"cpu MHz\s*:\s*([\d.]+)", flags)]
    return {"fp_instructions_scalar": scalar, "fp_instructions_packed": packed,
            "fma_instructions": fma, "vectorised": packed > 0,
            "peak_flops_per_cycle_core": per_cycle,
            "clock_ghz": (sum(mhz) / len(mhz) / 1000.0) if mhz else float("nan")}


# Floating-point operations of one fluid-fluid pair of the lean wave model (Wendland C2,
# pressure, Fourtakas diffusion, the continuity and closing-speed sums, both particles'
# updates), counted by hand from solver/rates.py and sph/: distance 5, kernel shape 8, F and
# 1/(r^2 + eta^2) 5, the pair's velocity difference and u.x 5, pressure term 6, diffusion 12,
# continuity 6, momentum updates 8, closing speed 4: about 60 (an FMA counted as two).
FLOPS_PER_PAIR_WAVE_MODEL = 60


def bench_one(case_path, overrides, target_particles, threads, steps, warmup, with_output,
              started=None, inspect=False):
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
    sim = Simulation.from_case(case, scene)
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
    candidates = count_candidates(sim)
    evals = INTEGRATORS[case.time.integrator].evaluations_per_step
    n = sim.n
    other = wall - sum(timers.seconds.values())
    shares = {k: v / wall for k, v in sorted(timers.seconds.items())}
    shares["python/other"] = other / wall
    return {"particles": n, "fluid": int(sim.scene.particles.count(0)), "dx": case.particles.dx,
            "threads": threads, "steps": steps, "wall_s": wall,
            "particle_steps_per_s": n * steps / wall, "pairs_per_step": pairs,
            "pair_interactions_per_s": pairs * steps * evals / wall,
            "candidates_per_step": candidates,
            "candidate_pairs_per_s": candidates * steps * evals / wall,
            "candidate_efficiency": pairs / candidates if candidates else float("nan"),
            "gflops_at_60_per_pair": FLOPS_PER_PAIR_WAVE_MODEL * pairs * steps * evals / wall / 1e9,
            **({"pair_loop": inspect_pair_loop(sim)} if inspect else {}),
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
    ap.add_argument("--inspect", action="store_true",
                    help="also inspect the compiled pair loop: scalar and packed (vectorised) "
                         "floating-point instructions, the CPU's peak")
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
                r = bench_in_child(args.case, args.overrides + extra, n, t, steps, args.warmup,
                                   args.inspect)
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


def bench_in_child(case, overrides, n, threads, steps, warmup, inspect=False) -> dict:
    """One measurement in a fresh interpreter: its own thread pool, and its own peak memory
    (ru_maxrss never goes down within a process)."""
    spec = json.dumps({"case": case, "overrides": overrides, "n": n, "threads": threads,
                       "steps": steps, "warmup": warmup, "inspect": inspect})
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
                  started=t0, inspect=a.get("inspect", False))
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
    lines += ["", "Against the hardware: candidate pairs the loop visits, the share of them within "
              "the support, and the floating-point work at about "
              f"{FLOPS_PER_PAIR_WAVE_MODEL} flops a pair (the lean wave model, counted by hand in "
              "scripts/bench_speed.py; the paper's full terms cost more).", "",
              "| variant | threads | M candidates/s | candidate efficiency | GFLOP/s (60 a pair) |",
              "|---|---|---|---|---|"]
    for r in doc["results"]:
        lines.append(f"| {r['variant']} | {r['threads']} | {r['candidate_pairs_per_s'] / 1e6:.1f} | "
                     f"{100 * r['candidate_efficiency']:.0f} % | {r['gflops_at_60_per_pair']:.2f} |")
    loops = [r["pair_loop"] for r in doc["results"] if "pair_loop" in r]
    if loops:
        pl = loops[0]
        peak = pl["peak_flops_per_cycle_core"] * pl["clock_ghz"] * doc["machine"]["cores"]
        lines += ["", f"The compiled pair loop (`solver.rates._stripe_pairs`, this case's terms): "
                  f"{pl['fp_instructions_scalar']} scalar and {pl['fp_instructions_packed']} packed "
                  f"double-precision floating-point instructions ({pl['fma_instructions']} of them "
                  f"fused multiply-adds): {'vectorised' if pl['vectorised'] else 'not vectorised'}. "
                  f"This CPU's peak: {pl['peak_flops_per_cycle_core']} flops a cycle and core at "
                  f"{pl['clock_ghz']:.2f} GHz, {peak:.0f} GFLOP/s on its {doc['machine']['cores']} "
                  "cores."]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--child":
        child(sys.argv[2])
    else:
        main()
