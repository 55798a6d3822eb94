#!/usr/bin/env python
"""What running cases as a sweep costs and gains: the overhead per case, and the accuracy
ladder on single-thread workers against the same cases one after another on two threads.

    python scripts/bench_sweep.py                 # both (a few minutes here)
    python scripts/bench_sweep.py --overhead-only

* Overhead: ``--cases`` tiny cases (the coarse dam break at dx = 0.1 for a few steps, no
  snapshots) as one sweep on one worker, after one warm-up case that fills numba's cache.
  Per case: the sweep's wall time over the cases (scheduler, task, process start, imports,
  set-up, loading the compiled kernels, the steps, the writers), the task's own wall time
  (process start to exit), and the run's wall time from its summary (the steps, of which the
  first loads the kernels from the cache); the start of the embedded LocalCluster is timed
  apart.
* Ladder: ``scripts/bench_accuracy.py --quick`` (dam break and still tank at a/10, a/20, a/30)
  twice, each in a fresh folder: ``--threads 1`` (cores workers of one thread each) and
  ``--threads 2 --workers 1`` (one case at a time on two threads), and the two tables compared
  (they must agree in every column but the timings: the runs are deterministic).

Writes ``bench/sweep.md`` and ``bench/sweep.json`` with the command, the machine and its load
(``os.getloadavg``) before and after: on a shared machine the timings are only indicative.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

from sphwave_cli.machine import machine
from sphwave_cli.sweep import Sweep, SweepCase, Where, assign_names, run_sweep

COARSE = ROOT / "cases" / "dambreak_coarse.toml"
TIMING_COLUMNS = {"wall_s", "particle_steps_per_s"}


def tiny_cases(n, end_time):
    return [SweepCase(COARSE, {"particles.seed": i}, {"particles.dx": 0.1, "end_time": end_time,
                                                      "output.gauge_interval": end_time / 2,
                                                      "output.snapshots": False},
                      label=f"tiny{i}") for i in range(n)]


def overhead(n_cases, end_time, work: Path) -> dict:
    warm = tiny_cases(1, end_time)
    assign_names(warm, "warm-up")
    run_sweep(Sweep(work / "warm", warm, 1, "warm-up"), Where(workers=1), quiet=True)
    from sphwave_cli.sweep.engine import connect

    t0 = time.perf_counter()
    client, cluster, _ = connect(Sweep(work / "probe", warm, 1), Where(workers=1))
    start_s = time.perf_counter() - t0
    client.close()
    cluster.close()
    cases = tiny_cases(n_cases, end_time)
    assign_names(cases, "overhead")
    t0 = time.perf_counter()
    outcome = run_sweep(Sweep(work / "tiny", cases, 1, "overhead"), Where(workers=1), quiet=True)
    total = time.perf_counter() - t0
    recs = outcome.records
    assert all(r["status"] == "finished" for r in recs), [r["message"] for r in recs]
    task = [r["task_wall_s"] for r in recs]
    run = [r["wall_time_s"] for r in recs]
    steps = [r["steps"] for r in recs]
    imports = []
    for _ in range(3):   # what every case process pays before its case: Python and the imports
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", "import sphwave_cli.cli, sphwave_cli.run"], check=True)
        imports.append(time.perf_counter() - t0)
    return {"import_s": min(imports), "cases": n_cases, "end_time": end_time, "steps_per_case": statistics.mean(steps),
            "particles": recs[0]["particles"], "sweep_wall_s": total, "cluster_start_s": start_s,
            "per_case_s": (total - start_s) / n_cases, "task_wall_s": statistics.mean(task),
            "run_wall_s": statistics.mean(run),
            "outside_run_s": statistics.mean(t - r for t, r in zip(task, run))}


def ladder(threads, workers, work: Path, out: Path) -> dict:
    cmd = [sys.executable, str(ROOT / "scripts" / "bench_accuracy.py"), "--quick", "--threads",
           str(threads), "--work", str(work), "--out", str(out)]
    if workers:
        cmd += ["--workers", str(workers)]
    t0 = time.perf_counter()
    res = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - t0
    if res.returncode:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{res.stderr[-2000:]}")
    m = re.search(r"the sweep of (\d+) cases took ([0-9.]+) s wall", res.stdout)
    with open(out / "accuracy.csv") as f:
        rows = list(csv.DictReader(f))
    return {"command": " ".join(cmd[1:]).replace(str(ROOT) + "/", ""), "cases": int(m.group(1)),
            "sweep_s": float(m.group(2)), "script_s": wall, "rows": rows,
            "case_wall_s": [float(r["wall_s"]) for r in rows]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=8, help="tiny cases for the overhead")
    ap.add_argument("--tiny-end", type=float, default=0.002, help="their end time (s)")
    ap.add_argument("--overhead-only", action="store_true")
    ap.add_argument("--out", default=str(ROOT / "bench"))
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    load0 = os.getloadavg()
    with tempfile.TemporaryDirectory(prefix="sphwave-bench-sweep-") as tmp:
        tmp = Path(tmp)
        res = {"overhead": overhead(args.cases, args.tiny_end, tmp / "overhead")}
        o = res["overhead"]
        print(f"overhead: {o['per_case_s']:.2f} s per tiny case ({o['steps_per_case']:.0f} steps of "
              f"{o['particles']} particles): task {o['task_wall_s']:.2f} s, of which the run "
              f"{o['run_wall_s']:.2f} s; cluster start {o['cluster_start_s']:.2f} s", flush=True)
        if not args.overhead_only:
            (tmp / "a").mkdir()
            (tmp / "b").mkdir()
            res["sweep"] = ladder(1, None, tmp / "wa", tmp / "a")
            res["serial"] = ladder(2, 1, tmp / "wb", tmp / "b")
            a, b = res["sweep"]["rows"], res["serial"]["rows"]
            res["same_numbers"] = all({k: v for k, v in ra.items() if k not in TIMING_COLUMNS}
                                      == {k: v for k, v in rb.items() if k not in TIMING_COLUMNS}
                                      for ra, rb in zip(a, b)) and len(a) == len(b)
            res["ratio"] = res["serial"]["sweep_s"] / res["sweep"]["sweep_s"]
            print(f"ladder: {res['sweep']['sweep_s']:.1f} s on single-thread workers, "
                  f"{res['serial']['sweep_s']:.1f} s one after another on 2 threads: "
                  f"{res['ratio']:.2f}x; same numbers: {res['same_numbers']}", flush=True)
    res["load_before"], res["load_after"] = load0, os.getloadavg()
    res["machine"] = machine()
    res["command"] = "python scripts/bench_sweep.py " + " ".join(argv if argv is not None else sys.argv[1:])
    for k in ("sweep", "serial"):
        if k in res:
            res[k].pop("rows")
    (out / "sweep.json").write_text(json.dumps(res, indent=1) + "\n")
    write_markdown(out / "sweep.md", res)
    print(f"wrote {out / 'sweep.md'} and sweep.json")


def write_markdown(path: Path, res: dict):
    m, o = res["machine"], res["overhead"]
    la, lb = res["load_before"], res["load_after"]
    lines = ["# Sweeps: overhead per case, and single-thread workers against threads", "",
             f"Command: `{res['command'].strip()}`. Machine: {m['cpu']}, {m['cores']} cores, "
             f"Python {m['python']}, numba {m['numba']}. Load average (1, 5, 15 min) "
             f"{la[0]:.1f} {la[1]:.1f} {la[2]:.1f} before, {lb[0]:.1f} {lb[1]:.1f} {lb[2]:.1f} "
             "after: with other work on the machine these timings are indicative only.", "",
             "## Overhead per case", "",
             f"{o['cases']} tiny cases (coarse dam break at dx = 0.1, {o['particles']} particles, "
             f"{o['steps_per_case']:.0f} steps each, no snapshots) as one sweep on one local worker, "
             "after a warm-up case that filled numba's cache:", "",
             "| what | s |", "|---|---|",
             f"| sweep wall time per case (scheduler + task + process + run) | {o['per_case_s']:.2f} |",
             f"| task wall time (process start to exit) | {o['task_wall_s']:.2f} |",
             f"| of which the run (summary wall time: the steps, the first loading the kernels from the cache) | {o['run_wall_s']:.2f} |",
             f"| outside the run (Python start, imports, case set-up, writing the outputs) | {o['outside_run_s']:.2f} |",
             f"| of which Python start and the imports alone (`python -c 'import sphwave_cli.cli, sphwave_cli.run'`, best of 3) | {o['import_s']:.2f} |",
             f"| start of the embedded LocalCluster (once per sweep) | {o['cluster_start_s']:.2f} |", ""]
    if "sweep" in res:
        a, b = res["sweep"], res["serial"]
        lines += ["## The accuracy ladder (`bench_accuracy.py --quick`) as a sweep", "",
                  "| how | command | sweep wall s | case wall times s |", "|---|---|---|---|",
                  f"| single-thread workers, cases side by side | `{a['command']}` | {a['sweep_s']:.1f} | "
                  + ", ".join(f"{v:.1f}" for v in a["case_wall_s"]) + " |",
                  f"| one case at a time on 2 threads | `{b['command']}` | {b['sweep_s']:.1f} | "
                  + ", ".join(f"{v:.1f}" for v in b["case_wall_s"]) + " |", "",
                  f"Ratio (one at a time on 2 threads / side by side on 1 thread each): "
                  f"{res['ratio']:.2f}. The two accuracy tables agree in every column but the "
                  f"timings: {'yes' if res['same_numbers'] else 'NO'}. (Case wall times are the "
                  "dam-break rows; the sweep wall time includes the still tanks.)", ""]
    path.write_text("\n".join(lines))


if __name__ == "__main__":
    main()
