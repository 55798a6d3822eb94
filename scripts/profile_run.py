#!/usr/bin/env python
"""Where a long run's time goes, window by window: why the late run is slower than its start.

Steps a case (the shipped irregular wave by default, its paddle moving, no output) and, every
``--window`` steps, records the window's step rate (particle-steps/s), its time per phase
(``solver.timing.PhaseTimer``), and the state that could explain a change:

* the pairs within the support and the candidate pairs the loop visits (their ratio: the
  candidate efficiency), per fluid particle;
* the partition's work balance for two threads (``solver.rates.balance``: 1.0 is even);
* the share of fluid particles that moved to another cell since the last re-sort (the memory
  order the pair loop reads them in decays between re-sorts), and the fullest cell;
* the fluid above the still-water level by more than the largest wave (splashes) and the time
  step.

    python scripts/profile_run.py --threads 2 --steps 60000 --window 3000
    python scripts/profile_run.py --case cases/regular_wave.toml --steps 20000

Writes ``bench/profile_<case>.md`` and ``.json``. Run it on an otherwise idle machine.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

from bench_speed import count_candidates, count_pairs  # noqa: E402  (a script: scripts/ is its path)

from sphwave_cli.machine import machine  # noqa: E402
from sphwave_cli.particles import Kind  # noqa: E402


def state_metrics(sim) -> dict:
    from sphwave_cli.solver.rates import balance

    g = sim.band_grid
    nf = sim.n_fluid
    fluid = sim.kind == Kind.FLUID
    pairs, candidates = count_pairs(sim), count_candidates(sim)
    counts = np.diff(g.fluid.start[:g.n_a * g.n_b + 1])
    # the cell each fluid particle is in now, against the order of the last re-sort
    cells = g.fluid.cell[:nf]
    moved = float(np.mean(np.diff(cells) < 0)) if nf > 1 else 0.0
    level = sim.scene.derived.still_water_level
    return {"pairs_per_fluid": pairs / max(nf, 1), "candidates_per_fluid": candidates / max(nf, 1),
            "candidate_efficiency": pairs / candidates if candidates else float("nan"),
            "balance_2_threads": balance(g.fluid.start, g.n_a, g.n_b, g.reach, 2),
            "out_of_order": moved, "fullest_cell": int(counts.max(initial=0)),
            "splash_fraction": float(np.mean(sim.y[fluid] > level + 0.3)),
            "dt": sim.stats.dt_max if sim.stats.steps == 0 else None}


def main(argv=None):
    import numba

    from sphwave_cli.case import load_case
    from sphwave_cli.setup.geometry import build_scene
    from sphwave_cli.solver.simulation import Simulation
    from sphwave_cli.solver.timing import PhaseTimer

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default=str(ROOT / "cases" / "irregular_wave.toml"))
    ap.add_argument("--set", dest="overrides", action="append", default=[])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--steps", type=int, default=60000)
    ap.add_argument("--window", type=int, default=3000)
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--save-state", type=Path, default=None, metavar="DIR",
                    help="write the state at the end of every window as DIR/state_<step>.npz "
                         "(to time a lever on the late run without running to it)")
    ap.add_argument("--load-state", type=Path, default=None, metavar="NPZ",
                    help="start from a state written by --save-state")
    args = ap.parse_args(argv)
    numba.set_num_threads(args.threads)
    case_path = Path(args.case)
    case = load_case(case_path, args.overrides)
    sim = Simulation.from_case(case, build_scene(case, case_path.parent))
    if args.load_state is not None:
        with np.load(args.load_state) as state:
            sim.load_state(dict(state))
    if args.save_state is not None:
        args.save_state.mkdir(parents=True, exist_ok=True)
    for _ in range(20):  # compile and warm up
        sim.step()
    rows = []
    while sim.stats.steps < args.steps and sim.t < case.end_time * (1 - 1e-12):
        timer = sim.timer = PhaseTimer()
        t0, steps0, sim_t0 = time.perf_counter(), sim.stats.steps, sim.t
        dts = []
        for _ in range(args.window):
            if sim.t >= case.end_time * (1 - 1e-12):
                break
            before = sim.t
            sim.step()
            dts.append(sim.t - before)
        wall = time.perf_counter() - t0
        n = sim.stats.steps - steps0
        row = {"steps": sim.stats.steps, "t": sim.t, "sim_seconds": sim.t - sim_t0,
               "particle_steps_per_s": sim.n * n / wall, "wall_s": wall,
               "mean_dt": float(np.mean(dts)) if dts else float("nan"),
               "phase_ms_per_step": {k: 1000 * v / n for k, v in sorted(timer.seconds.items())},
               "other_ms_per_step": 1000 * (wall - sum(timer.seconds.values())) / n}
        row.update({k: v for k, v in state_metrics(sim).items() if v is not None})
        rows.append(row)
        if args.save_state is not None:
            np.savez(args.save_state / f"state_{sim.stats.steps}.npz", **sim.state_dict())
        phases = " ".join(f"{k} {v:.2f}" for k, v in row["phase_ms_per_step"].items())
        print(f"step {row['steps']:6d} t {row['t']:6.2f} {row['particle_steps_per_s'] / 1e6:5.2f} M/s "
              f"eff {row['candidate_efficiency']:.2f} pairs/fluid {row['pairs_per_fluid']:.1f} "
              f"bal {row['balance_2_threads']:.3f} ooo {row['out_of_order']:.3f} "
              f"full {row['fullest_cell']} | {phases} ms", flush=True)
    out = args.out or ROOT / "bench" / f"profile_{case.name}"
    doc = {"machine": machine(), "command": "python scripts/profile_run.py " + " ".join(
        argv if argv is not None else sys.argv[1:]), "case": str(case_path), "rows": rows}
    out.with_suffix(".json").write_text(json.dumps(doc, indent=2) + "\n")
    phases = sorted({k for r in rows for k in r["phase_ms_per_step"]})
    lines = [f"# Where the time goes over a run: {case.name}", "",
             f"Command: `{doc['command']}`  ", f"Machine: {doc['machine']['cpu']}, "
             f"{doc['machine']['cores']} cores", "",
             "Each row is a window of steps: its rate, the ms per step of each phase, and the "
             "state at its end (pairs and candidate pairs per fluid particle, the two-thread "
             "balance, the share of fluid out of cell order since the last re-sort, the fullest "
             "cell).", "",
             "| steps | t (s) | M p-steps/s | " + " | ".join(phases) + " | other | pairs/fluid | "
             "efficiency | balance | out of order | fullest cell |",
             "|" + "---|" * (len(phases) + 9)]
    for r in rows:
        ph = " | ".join(f"{r['phase_ms_per_step'].get(k, 0.0):.2f}" for k in phases)
        lines.append(f"| {r['steps']} | {r['t']:.2f} | {r['particle_steps_per_s'] / 1e6:.2f} | "
                     f"{ph} | {r['other_ms_per_step']:.2f} | {r['pairs_per_fluid']:.1f} | "
                     f"{r['candidate_efficiency']:.2f} | {r['balance_2_threads']:.3f} | "
                     f"{r['out_of_order']:.3f} | {r['fullest_cell']} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out.with_suffix('.md')} and .json")


if __name__ == "__main__":
    main()
