#!/usr/bin/env python
"""Accuracy against run time: the paper's dam break and a still-water tank at a ladder of
resolutions, with the errors of each run, the observed orders of convergence and the cost.

    python scripts/bench_accuracy.py                # dx = a/20, a/40, a/60, a/100 (~10 min here)
    python scripts/bench_accuracy.py --quick        # dx = a/10, a/20, a/30 (about a minute)
    python scripts/bench_accuracy.py --options      # also no filter, Shepard, SPS off, XSPH off,
                                                    # c = 63, delta-SPH on a/20-a/60
    python scripts/bench_accuracy.py --still        # the still tank alone: default, Shepard, no filter,
                                                    # delta-SPH, alpha

The ladder runs the default physics: the paper's terms and the MLS density filter every 30
steps (beyond the paper; ``physics.density_filter = "none"`` is the paper as printed, the
"no density filter" option rows).

Kernels are compiled by a short warm-up run before anything is timed. Writes
``bench/accuracy.csv``, ``bench/accuracy.md`` (the table, the orders, the command and the
machine), ``bench/accuracy_error_vs_time.png`` and ``bench/accuracy_front.png`` (X*(t*) against
the experiment, as the paper's Fig. 3). Errors (``sphwave_cli.analysis``):

* front: RMS and max of X*_sim - X*_exp over the Koshizuka & Oka points (digitisations dsph and
  spj) with t* <= 3.2, raw and with the one time shift that fits best (the experiment's gate
  did not open instantly; the shift is reported);
* column height at the back wall: RMS of H*(t*) against the finest run of the ladder (the
  shipped data has no experimental H*), so its order is a self-convergence order;
* hydrostatic tank (1 m of water, 1 s): pressure at 0.9 m depth against rho0 g (H - y),
  averaged over the last 0.5 s, and the largest spurious speed over sqrt(g H);
* mass (exact by construction: fixed particle masses; particles lost are counted) and the
  mechanical energy (kinetic + potential) lost by the end of the dam-break run.
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

from bench_speed import machine  # noqa: E402

from sphwave_cli.analysis import (FRONT_T_STAR_MAX, best_shift, convergence_order,  # noqa: E402
                                  curve_error, dam_break_dimensionless, experiment_front,
                                  mechanical_energy)
from sphwave_cli.case import load_case  # noqa: E402
from sphwave_cli.output.gauges import read_gauge_csv  # noqa: E402
from sphwave_cli.run import read_summary, run_case  # noqa: E402

G = 9.81
END_TIME = 0.75  # t* = 3.32: past the experiment's last front point


def run(case_path, overrides, threads):
    """Run a case (no snapshots) in a temporary folder; returns (sim, summary, gauge dict)."""
    case = load_case(case_path, overrides)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        sim, status, _ = run_case(case, Path(case_path), out, threads=threads, snapshots=False)
        summary = read_summary(out)
        gauges = {p.stem: read_gauge_csv(p) for p in out.glob("gauges_*.csv")}
    if status != "finished":
        raise RuntimeError(f"{case_path} {overrides}: {status}")
    return sim, summary, gauges


def warm_up(threads, extra=()):
    """Compile the kernels of a physics combination before anything is timed."""
    run(ROOT / "cases" / "dambreak_coarse.toml", ["end_time=0.002", "output.gauge_interval=0.001", *extra], threads)


def dam_break(n, threads, extra=()):
    a = 1.0
    overrides = [f"particles.dx={a / n!r}", f"end_time={END_TIME}", "output.gauge_interval=0.005",
                 *extra]
    case = load_case(ROOT / "cases" / "dambreak.toml", overrides)
    from sphwave_cli.setup.geometry import build_scene
    from sphwave_cli.solver.simulation import Simulation

    e0 = sum(mechanical_energy(Simulation(case, build_scene(case)), G))
    sim, summary, gauges = run(ROOT / "cases" / "dambreak.toml", overrides, threads)
    header, data = gauges["gauges_surge"]
    t_star, x_star, h_star = dam_break_dimensionless(data[:, 0], data[:, 1], data[:, 2], a, G)
    exp = experiment_front()
    rms, mx, npts = curve_error(t_star, x_star, exp[:, 0], exp[:, 1], FRONT_T_STAR_MAX)
    shift = best_shift(t_star, x_star, exp[:, 0], exp[:, 1], FRONT_T_STAR_MAX)
    rms_s, mx_s, _ = curve_error(t_star, x_star, exp[:, 0], exp[:, 1], FRONT_T_STAR_MAX, shift)
    fluid = sim.kind == 0
    e1 = sum(mechanical_energy(sim, G))
    return {"dx": a / n, "n_per_a": n, "particles": summary["particles"]["total"],
            "fluid": summary["particles"]["fluid"], "steps": summary["steps"],
            "wall_s": summary["wall_time_s"], "particle_steps_per_s": summary["particle_steps_per_s"],
            "front_rms": rms, "front_max": mx, "front_points": npts, "front_shift_t_star": shift,
            "front_rms_shifted": rms_s, "front_max_shifted": mx_s,
            "max_density_dev_pct": summary["max_density_deviation_pct"],
            "energy_lost_pct": 100.0 * (e0 - e1) / e0,
            "mass_error": float(sim.mass[fluid].sum() - summary["particles"]["fluid"] * 1000.0 * (a / n) ** 2),
            "curve": (t_star, x_star, h_star)}


def still_water(n, threads, extra=(), end_time=1.0):
    dx = 1.0 / n
    y_probe = 0.1
    sim, summary, gauges = run(ROOT / "cases" / "still_water.toml",
                               [f"particles.dx={dx!r}", f"end_time={end_time!r}",
                                f"gauges.pressure_points=[[1.0, {y_probe}]]", *extra], threads)
    _, data = gauges["gauges_pressure"]
    late = data[:, 0] >= end_time - 0.5
    p_mean = float(np.nanmean(data[late, 1]))
    fluid = sim.kind == 0
    speed = np.hypot(sim.vx[fluid], sim.vy[fluid])
    return {"hydrostatic_error_pct": 100.0 * abs(p_mean / (1000.0 * G * (1.0 - y_probe)) - 1.0),
            "hydrostatic_signed_pct": 100.0 * (p_mean / (1000.0 * G * (1.0 - y_probe)) - 1.0),
            "still_particles": summary["particles"]["total"], "still_steps": summary["steps"],
            "spurious_speed_max": float(speed.max() / math.sqrt(G * 1.0)),
            "spurious_speed_mean": float(speed.mean() / math.sqrt(G * 1.0)),
            "still_wall_s": summary["wall_time_s"]}


def still_ladder(ladder, threads, out: Path, argv, end_time):
    """The still tank alone on the ladder, the default (MLS filter) against the paper as
    printed and the two damping options in place of the filter: does the hydrostatic error
    converge, and what keeps the tank still."""
    none = "physics.density_filter=none"
    variants = (("default (MLS filter)", []), ("Shepard filter", ["physics.density_filter=shepard"]),
                ("no filter (the paper as printed)", [none]),
                ("delta-SPH 0.1, no filter", [none, "physics.density_diffusion=0.1"]),
                ("artificial viscosity 0.01, no filter", [none, "physics.artificial_alpha=0.01"]))
    rows = []
    started = time.time()
    for label, extra in variants:
        for n in ladder:
            r = still_water(n, threads, extra, end_time)
            r.update(variant=label, n_per_a=n, dx=1.0 / n)
            rows.append(r)
            print(f"still {label} dx = 1/{n}: {r['still_particles']} particles, p error "
                  f"{r['hydrostatic_signed_pct']:+.2f} %, u_max {r['spurious_speed_max']:.3f} sqrt(gH), "
                  f"mean {r['spurious_speed_mean']:.4f}", flush=True)
    m = machine()
    cmd = "python scripts/bench_accuracy.py " + " ".join(argv if argv is not None else sys.argv[1:])
    lines = ["# Still water: hydrostatic pressure and spurious speed on the ladder", "",
             f"Command: `{cmd.strip()}` ({(time.time() - started) / 60:.0f} min). Machine: "
             f"{m['cpu']}, {m['cores']} cores. Tank 2 m x 1 m of water, c = 40 m/s, run for "
             f"{end_time:g} s; pressure at 0.9 m depth averaged over the last 0.5 s against "
             "rho0 g (H - y); speeds at the end, over sqrt(g H).", "",
             "| variant | dx | particles | steps | wall s | pressure error % | u_max / sqrt(gH) | mean u / sqrt(gH) |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['variant']} | 1/{r['n_per_a']} m | {r['still_particles']} | {r['still_steps']} | "
                     f"{r['still_wall_s']:.1f} | {r['hydrostatic_signed_pct']:+.2f} | "
                     f"{r['spurious_speed_max']:.3f} | {r['spurious_speed_mean']:.4f} |")
    lines.append("")
    for label, _ in variants:
        sub = [r for r in rows if r["variant"] == label]
        order = convergence_order([r["dx"] for r in sub], [r["hydrostatic_error_pct"] for r in sub])
        lines.append(f"- {label}: observed order of the pressure error {order:.2f}")
    (out / "accuracy_still.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out / 'accuracy_still.md'}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="coarse ladder a/10, a/20, a/30")
    ap.add_argument("--ladder", default="", help="columns per a, e.g. 20,40,60,100")
    ap.add_argument("--options", action="store_true", help="also compare physics options")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default=str(ROOT / "bench"))
    ap.add_argument("--still", action="store_true",
                    help="only the still tank on the ladder: default, Shepard, no filter, "
                    "delta-SPH, artificial viscosity")
    ap.add_argument("--still-time", type=float, default=1.0, help="still-tank run time (s)")
    args = ap.parse_args(argv)
    ladder = [int(v) for v in args.ladder.split(",") if v] or ([10, 20, 30] if args.quick
                                                              else [20, 40, 60, 100])
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.still:
        for extra in ([], ["physics.density_filter=shepard"], ["physics.density_filter=none"],
                      ["physics.density_filter=none",
                      "physics.density_diffusion=0.1"], ["physics.density_filter=none",
                                                         "physics.artificial_alpha=0.01"]):
            run(ROOT / "cases" / "still_water.toml", ["end_time=0.002", "output.gauge_interval=0.001",
                                                      *extra], args.threads)
        still_ladder(ladder, args.threads, out, argv, args.still_time)
        return
    started = time.time()
    warm_up(args.threads)
    run(ROOT / "cases" / "still_water.toml", ["end_time=0.002", "output.gauge_interval=0.001"], args.threads)
    rows = []
    for n in ladder:
        row = dam_break(n, args.threads)
        row.update(still_water(n, args.threads))  # the still tank: 1 m deep, same dx
        row["variant"] = "default"
        rows.append(row)
        print(f"a/{n}: {row['particles']} particles, {row['wall_s']:.0f} s, front RMS "
              f"{row['front_rms']:.3f} (shifted {row['front_rms_shifted']:.3f} by t* "
              f"{row['front_shift_t_star']:.2f}), hydrostatic {row['hydrostatic_error_pct']:.2f} %",
              flush=True)
    finest = rows[-1]["curve"]
    for row in rows:
        t, _, h = row["curve"]
        row["height_rms_vs_finest"] = (curve_error(t, h, finest[0], finest[2], FRONT_T_STAR_MAX)[0]
                                       if row is not rows[-1] else math.nan)
        row["front_rms_vs_finest"] = (curve_error(t, row["curve"][1], finest[0], finest[1],
                                                  FRONT_T_STAR_MAX)[0]
                                      if row is not rows[-1] else math.nan)
    variants = []
    if args.options:
        none = "physics.density_filter=none"
        for label, extra in (("no density filter (the paper as printed)", [none]),
                             ("Shepard filter", ["physics.density_filter=shepard"]),
                             ("SPS off", ["physics.sps=false"]), ("XSPH off", ["physics.xsph_eps=0"]),
                             ("c = 63 m/s", ["fluid.c=63"]),
                             ("delta-SPH 0.1 instead of the filter", [none, "physics.density_diffusion=0.1"])):
            warm_up(args.threads, extra)
            for n in ladder[:3]:
                row = dam_break(n, args.threads, extra)
                row["variant"] = label
                variants.append(row)
                print(f"{label} a/{n}: front RMS {row['front_rms']:.3f}, {row['wall_s']:.0f} s, "
                      f"density dev {row['max_density_dev_pct']:.2f} %", flush=True)

    dx = [r["dx"] for r in rows]
    orders = {"front RMS (raw)": convergence_order(dx, [r["front_rms"] for r in rows]),
              "front RMS (shifted)": convergence_order(dx, [r["front_rms_shifted"] for r in rows]),
              "front vs finest run": convergence_order(dx[:-1], [r["front_rms_vs_finest"] for r in rows[:-1]]),
              "H* vs finest run": convergence_order(dx[:-1], [r["height_rms_vs_finest"] for r in rows[:-1]]),
              "hydrostatic pressure": convergence_order(dx, [r["hydrostatic_error_pct"] for r in rows]),
              "still-water spurious speed": convergence_order(dx, [r["spurious_speed_max"] for r in rows])}
    columns = ["variant", "n_per_a", "dx", "particles", "steps", "wall_s", "particle_steps_per_s",
               "front_rms", "front_max", "front_rms_shifted", "front_shift_t_star",
               "front_rms_vs_finest", "height_rms_vs_finest", "max_density_dev_pct", "energy_lost_pct", "mass_error",
               "hydrostatic_error_pct", "spurious_speed_max", "spurious_speed_mean"]
    with open(out / "accuracy.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows + variants:
            w.writerow([r.get(c, "") for c in columns])
    write_markdown(out / "accuracy.md", rows, variants, orders, argv, time.time() - started,
                   args.threads)
    plot(out, rows)
    print(f"wrote {out / 'accuracy.md'}, accuracy.csv, accuracy_error_vs_time.png, accuracy_front.png")
    for k, v in orders.items():
        print(f"observed order, {k}: {v:.2f}")


def write_markdown(path, rows, variants, orders, argv, seconds, threads):
    m = machine()
    cmd = "python scripts/bench_accuracy.py " + " ".join(argv if argv is not None else sys.argv[1:])
    lines = [f"# Dam break: accuracy against run time", "",
             f"Command: `{cmd.strip()}` ({seconds / 60:.0f} min). Machine: {m['cpu']}, "
             f"{m['cores']} cores, Python {m['python']}, numba {m['numba']}. "
             f"Runs to t = {END_TIME} s (t* = {END_TIME * math.sqrt(2 * G):.2f}), {threads} thread(s). "
             "Physics: the default, the paper's terms and the MLS density filter every 30 "
             "steps (the 'no density filter' rows are the paper as printed).", "",
             "| dx | particles | steps | wall s | M p-steps/s | front RMS | front max | front RMS, shifted (t* shift) | front RMS vs finest | H* RMS vs finest | max density dev % | energy lost % | hydrostatic err % | spurious u_max/sqrt(gH) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| a/{r['n_per_a']} | {r['particles']} | {r['steps']} | {r['wall_s']:.1f} | "
                     f"{r['particle_steps_per_s'] / 1e6:.2f} | {r['front_rms']:.3f} | {r['front_max']:.3f} | "
                     f"{r['front_rms_shifted']:.3f} ({r['front_shift_t_star']:.2f}) | "
                     f"{r['front_rms_vs_finest']:.3f} | {r['height_rms_vs_finest']:.3f} | {r['max_density_dev_pct']:.2f} | "
                     f"{r['energy_lost_pct']:.2f} | {r['hydrostatic_error_pct']:.2f} | "
                     f"{r['spurious_speed_max']:.3f} |")
    lines += ["", "Observed orders of convergence (slope of log error on log dx):", ""]
    lines += [f"- {k}: {v:.2f}" for k, v in orders.items()]
    if variants:
        lines += ["", "## Physics options on the coarse ladder", "",
                  "| variant | dx | wall s | front RMS | front RMS shifted | max density dev % | energy lost % |",
                  "|---|---|---|---|---|---|---|"]
        for r in rows[:3] + variants:
            lines.append(f"| {r['variant']} | a/{r['n_per_a']} | {r['wall_s']:.1f} | {r['front_rms']:.3f} | "
                         f"{r['front_rms_shifted']:.3f} | {r['max_density_dev_pct']:.2f} | {r['energy_lost_pct']:.2f} |")
    lines += ["", "Front errors are in X* = x/a against the Koshizuka & Oka (1996) points "
              "(digitisations dsph and spj, t* <= 3.2); mass is exact by construction (fixed "
              "particle masses, no particle lost: mass_error in the CSV). The hydrostatic tank "
              "is 1 m deep at the same dx, run for 1 s; pressure at 0.9 m depth averaged over the last "
              "0.5 s. 'vs finest' errors compare with the finest run of the ladder: the "
              "self-convergence of the discretisation, apart from the model's difference from "
              "the experiment.", ""]
    path.write_text("\n".join(lines))


def plot(out, rows):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 5), dpi=100)
    wall = [r["wall_s"] for r in rows]
    ax.loglog(wall, [r["front_rms"] for r in rows], "o-", label="front RMS (raw)")
    ax.loglog(wall, [r["front_rms_shifted"] for r in rows], "s-", label="front RMS (shifted)")
    h = [(r["wall_s"], r["height_rms_vs_finest"]) for r in rows if np.isfinite(r["height_rms_vs_finest"])]
    if h:
        ax.loglog(*zip(*h), "^-", label="H* RMS vs finest run")
    fr = [(r["wall_s"], r["front_rms_vs_finest"]) for r in rows if np.isfinite(r["front_rms_vs_finest"])]
    if fr:
        ax.loglog(*zip(*fr), "v--", label="front RMS vs finest run")
    for r in rows:
        ax.annotate(f"a/{r['n_per_a']}", (r["wall_s"], r["front_rms"]), textcoords="offset points",
                    xytext=(4, 4), fontsize=8)
    ax.set_xlabel("wall time (s, 2 threads)")
    ax.set_ylabel("error (X*, H*)")
    ax.set_title("Dam break: error against run time")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "accuracy_error_vs_time.png")
    plt.close(fig)

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5), dpi=100)
    exp = experiment_front()
    ax1.plot(exp[:, 0], exp[:, 1], "ko", mfc="none", label="Koshizuka & Oka 1996")
    for r in rows:
        t, x, hh = r["curve"]
        ax1.plot(t, x, label=f"a/{r['n_per_a']}")
        ax2.plot(t, hh, label=f"a/{r['n_per_a']}")
    ax1.set_xlim(0, 3.4)
    ax1.set_ylim(1, 4.2)
    ax1.set_xlabel("t* = t sqrt(2g/a)")
    ax1.set_ylabel("X* = x/a")
    ax1.set_title("surge front")
    ax1.legend(fontsize=8)
    ax2.set_xlabel("t*")
    ax2.set_ylabel("H* = H/(2a)")
    ax2.set_title("column height at the back wall")
    ax2.set_xlim(0, 3.4)
    ax2.legend(fontsize=8)
    for a in (ax1, ax2):
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "accuracy_front.png")
    plt.close(fig)


if __name__ == "__main__":
    main()
