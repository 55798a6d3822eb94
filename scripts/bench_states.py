#!/usr/bin/env python
"""One evaluation of the rates, before and after a change, on states saved from a long run:
a lever timed on the late run without running to it.

States come from ``scripts/profile_run.py --save-state DIR`` (one ``state_<step>.npz`` a
window). For each state and tree (a checkout of the code: ``--before`` and ``--after``, taking
turns ``--repeats`` times), a fresh process loads the case and the state, takes two steps, then
times ``Simulation.evaluate`` (best of 5 x 10 calls per phase) and prints a checksum of the
rates, so that a lever that must not change the answers is seen not to::

    python scripts/profile_run.py --threads 1 --steps 110000 --save-state /tmp/states
    python scripts/bench_states.py --before /work/before --after . \\
        --state /tmp/states/state_3020.npz --state /tmp/states/state_99020.npz \\
        --threads 1,2 --bench bench/speed_compaction

Writes ``BENCH.md`` and ``.json``. Run it on an otherwise idle machine.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

CHILD = r"""
import json, os, sys
import numba, numpy as np
numba.set_num_threads(int(os.environ["BENCH_THREADS"]))
from pathlib import Path
from sphwave_cli.case import load_case
from sphwave_cli.setup.geometry import build_scene
from sphwave_cli.solver.simulation import Simulation
from sphwave_cli.solver.timing import PhaseTimer
case_path = Path(os.environ["BENCH_CASE"])
case = load_case(case_path, json.loads(os.environ["BENCH_SET"]))
sim = Simulation.from_case(case, build_scene(case, case_path.parent))
with np.load(os.environ["BENCH_STATE"]) as state:
    sim.load_state(dict(state))
sim.step()
sim.step()
best = {}
for _ in range(5):
    sim.timer = PhaseTimer()
    for _ in range(10):
        sim.evaluate(sim.x, sim.y, sim.vx, sim.vy, sim.rho, sim.bodies.now)
    for k, v in sim.timer.seconds.items():
        best[k] = min(best.get(k, float("inf")), v / 10)
r = sim.rates
print(json.dumps({"t": sim.t, "ms": {k: 1e3 * v for k, v in sorted(best.items())},
                  "checksum": [float(np.abs(a).sum()) for a in (r.drho, r.ax, r.ay)]}))
"""


def measure(tree: Path, state: Path, threads: int, case: str, overrides) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree), BENCH_THREADS=str(threads), BENCH_CASE=case,
               BENCH_STATE=str(state), BENCH_SET=json.dumps(overrides))
    env.setdefault("NUMBA_CACHE_DIR", str(Path("/tmp") / f"numba_bench_{tree.resolve().name}"))
    # run from the tree itself: "python -c" puts the working directory first on sys.path
    out = subprocess.run([sys.executable, "-c", CHILD], env=env, capture_output=True, text=True,
                         cwd=tree)
    if out.returncode != 0:
        raise SystemExit(f"{tree} on {state}: failed\n{out.stderr[-2000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    from sphwave_cli.machine import machine

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", type=Path, required=True)
    ap.add_argument("--after", type=Path, required=True)
    ap.add_argument("--state", type=Path, action="append", required=True)
    ap.add_argument("--case", default=str(ROOT / "cases" / "irregular_wave.toml"))
    ap.add_argument("--set", dest="overrides", action="append", default=[])
    ap.add_argument("--threads", default="1")
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--bench", type=Path, required=True, help="BENCH.md and BENCH.json")
    args = ap.parse_args(argv)
    rows = []
    for state in args.state:
        for threads in (int(t) for t in args.threads.split(",")):
            for rep in range(args.repeats):
                for label, tree in (("before", args.before), ("after", args.after)):
                    r = measure(tree, state, threads, args.case, args.overrides)
                    r.update(state=state.stem, tree=label, threads=threads, repeat=rep + 1)
                    rows.append(r)
                    print(f"{state.stem} t={r['t']:.2f} s {threads} thr {label:6s} "
                          + " ".join(f"{k} {v:.2f}" for k, v in r["ms"].items()) + " ms", flush=True)
    doc = {"machine": machine(), "command": "python scripts/bench_states.py " + " ".join(
        argv if argv is not None else sys.argv[1:]), "rows": rows}
    args.bench.parent.mkdir(parents=True, exist_ok=True)
    args.bench.with_suffix(".json").write_text(json.dumps(doc, indent=2) + "\n")
    m = doc["machine"]
    lines = [f"# One evaluation before and after, on saved states ({Path(args.case).name})", "",
             f"Command: `{doc['command']}`  ", f"Machine: {m['cpu']}, {m['cores']} cores; the "
             "best of 5 x 10 evaluations per phase, the trees taking turns", "",
             "| state | t (s) | threads | pair loop before / after (ms) | after / before | walls "
             "before / after (ms) | same rates |", "|---|---|---|---|---|---|---|"]
    for state in dict.fromkeys(r["state"] for r in rows):
        for threads in dict.fromkeys(r["threads"] for r in rows):
            sel = [r for r in rows if r["state"] == state and r["threads"] == threads]
            if not sel:
                continue
            b = [r for r in sel if r["tree"] == "before"]
            a = [r for r in sel if r["tree"] == "after"]
            pb, pa = (min(r["ms"]["pair loop"] for r in x) for x in (b, a))
            wb, wa = (min(r["ms"].get("walls", 0.0) for r in x) for x in (b, a))
            same = all(r["checksum"] == b[0]["checksum"] for r in sel)
            lines.append(f"| {state} | {sel[0]['t']:.2f} | {threads} | {pb:.2f} / {pa:.2f} | "
                         f"{pa / pb:.3f} | {wb:.2f} / {wa:.2f} | {'yes' if same else 'no'} |")
    threads = sorted({r["threads"] for r in rows})
    if len(threads) > 1:
        lines += ["", f"The pair loop from {threads[0]} to {threads[-1]} threads (best times):", "",
                  "| state | before | after |", "|---|---|---|"]
        for state in dict.fromkeys(r["state"] for r in rows):
            ratio = []
            for label in ("before", "after"):
                best = {t: min(r["ms"]["pair loop"] for r in rows if r["state"] == state
                               and r["tree"] == label and r["threads"] == t) for t in threads}
                ratio.append(best[threads[0]] / best[threads[-1]])
            lines.append(f"| {state} | {ratio[0]:.2f}x | {ratio[1]:.2f}x |")
    args.bench.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {args.bench.with_suffix('.md')} and .json")


if __name__ == "__main__":
    main()
