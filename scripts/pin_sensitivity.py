"""How far the pinned coarse dam break (tests/pinning.py) moves under last-bit changes, and how
far under small changes of the model: the numbers behind the pins' tolerances.

Last-bit changes: the initial fluid x, y, rho multiplied by 1 + 1e-15 (random signs, several
seeds), larger 1e-13 and 1e-11 perturbations (to see the growth is linear), two threads against
one, and the same run compiled differently in a child process: for a generic x86-64 CPU
(``NUMBA_CPU_NAME=generic``: no AVX, no FMA, as a different CPU would round), without LLVM
optimisation (``NUMBA_OPT=0``), and with ``fastmath`` off (a copy of the package with
fastmath=False). Model changes: small changes of defaults and constants, each alone (--set).

    python scripts/pin_sensitivity.py [--threads 1] [--out bench/pins]

Writes OUT.md and OUT.csv: for every variant the largest deviation of each pinned quantity in
units of its tolerance (1 = at the tolerance), and in physical units.
"""
from __future__ import annotations

import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

from sphwave_cli import pinning

MODEL_CHANGES = [
    ["physics.density_filter_every=60"],
    ["physics.sps_ci=0"],
    ["physics.sps_cs=0.11"],
    ["fluid.nu=0.5e-6"],
    ["physics.xsph_eps=0.025"],
    ["fluid.c=99"],
    ["particles.h_factor=1.31"],
    ["boundary.D=70"],
    ["physics.density_filter='shepard'"],
    ["time.cfl_sound=0.24"],
]


def child(out, threads):
    """Make one record in this process (run with the environment of a variant) and save it."""
    import numba

    numba.set_num_threads(threads)
    rec = pinning.record()
    np.savez_compressed(out, **rec)


def run_child(tag, env_extra, work, threads, package_dir=None):
    env = dict(os.environ, **env_extra)
    env["NUMBA_CACHE_DIR"] = str(work / f"cache_{tag}")  # its own compiled kernels
    if package_dir is not None:
        env["PYTHONPATH"] = str(package_dir)
    out = work / f"{tag}.npz"
    subprocess.run([sys.executable, __file__, "--child", str(out), "--threads", str(threads)],
                   env=env, check=True)
    with np.load(out) as data:
        return {k: data[k] for k in data.files}


def fastmath_off_copy(work):
    """A copy of the package with every fastmath=True turned off."""
    dest = work / "nofastmath"
    shutil.copytree(ROOT / "sphwave_cli", dest / "sphwave_cli")
    n = 0
    for path in (dest / "sphwave_cli").rglob("*.py"):
        text = path.read_text()
        if "fastmath=True" in text:
            n += text.count("fastmath=True")
            path.write_text(text.replace("fastmath=True", "fastmath=False"))
    assert n > 0, "no fastmath=True found"
    return dest


def deviations(new, base, case):
    """(in tolerance units, in physical units) of each pinned quantity."""
    units = pinning.compare(new, base, case)
    sc = pinning.scales(case)
    phys = {k: units[k] * pinning.STATE_TOL for k in pinning.FIELDS}  # fraction of the scale
    phys["t"] = units["t"] * pinning.STATE_TOL
    for k in ("front_x", "column_height"):
        phys[k] = float(np.max(np.abs(new[k] - base[k])))  # m
        phys[k + "_by_time"] = np.abs(new[k] - base[k]).tolist()
    return units, phys, sc


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default=str(ROOT / "bench" / "pins"))
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--skip-compiled", action="store_true",
                    help="leave out the child-process variants (generic CPU, -O0, no fastmath)")
    args = ap.parse_args()
    if args.child:
        child(args.child, args.threads)
        return
    import numba

    numba.set_num_threads(args.threads)
    case = pinning.load()
    t0 = time.time()
    base = pinning.record()
    cost = time.time() - t0
    variants = []  # (group, name, record)
    for seed in range(3):
        variants.append(("last bit", f"x, y, rho x (1 +- 1e-15), seed {seed}",
                         pinning.record(perturb=1e-15, seed=seed)))
    for size in (1e-13, 1e-11):
        variants.append(("growth", f"x, y, rho x (1 +- {size:g})", pinning.record(perturb=size)))
    if numba.config.NUMBA_NUM_THREADS > 1:
        numba.set_num_threads(2)
        variants.append(("last bit", "two threads instead of one", pinning.record()))
        numba.set_num_threads(args.threads)
    if not args.skip_compiled:
        work = Path(tempfile.mkdtemp(prefix="pin-sensitivity-"))
        try:
            variants.append(("last bit", "compiled for a generic x86-64 CPU (no AVX, no FMA)",
                             run_child("generic", {"NUMBA_CPU_NAME": "generic"}, work, args.threads)))
            variants.append(("last bit", "compiled without optimisation (NUMBA_OPT=0)",
                             run_child("opt0", {"NUMBA_OPT": "0"}, work, args.threads)))
            variants.append(("last bit", "fastmath off",
                             run_child("nofastmath", {}, work, args.threads, fastmath_off_copy(work))))
        finally:
            shutil.rmtree(work, ignore_errors=True)
    for overrides in MODEL_CHANGES:
        variants.append(("model", " ".join(overrides), pinning.record(overrides)))

    rows = []
    for group, name, rec in variants:
        units, phys, sc = deviations(rec, base, case)
        rows.append((group, name, units, phys))
    write(args, rows, base, cost, case)


def write(args, rows, base, cost, case):
    import platform

    import numba

    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    keys = list(pinning.FIELDS) + ["t", "front_x", "column_height"]
    with open(out.with_suffix(".csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["group", "variant"] + [f"{k}_in_tol" for k in keys]
                   + [f"{k}_physical" for k in keys]
                   + [f"front_x_at_{t:g}" for t in pinning.GAUGE_TIMES]
                   + [f"column_height_at_{t:g}" for t in pinning.GAUGE_TIMES])
        for group, name, units, phys in rows:
            w.writerow([group, name] + [f"{units[k]:.3e}" for k in keys] + [f"{phys[k]:.3e}" for k in keys]
                       + [f"{v:.3e}" for v in phys["front_x_by_time"]]
                       + [f"{v:.3e}" for v in phys["column_height_by_time"]])
    sc = pinning.scales(case)
    lines = [
        "# Pins of the coarse dam break: sensitivity to last bits and to the model",
        "",
        f"`python scripts/pin_sensitivity.py --threads {args.threads}` on {platform.machine()} "
        f"{pinning._cpu_name()}, numba {numba.__version__}, numpy {np.__version__}, "
        f"load {os.getloadavg()[0]:.1f} at the end; one record took {cost:.0f} s.",
        "",
        f"The pin (tests/pinning.py, checked by tests/regression/test_pins.py): "
        f"`{pinning.CASE.relative_to(ROOT)}` with its defaults, {pinning.STATE_STEPS} steps "
        f"(t = {float(base['state_t']):.4f} s), x, y, vx, vy, rho of every particle; then the "
        f"surge front and column height at t = {', '.join(f'{t:g}' for t in pinning.GAUGE_TIMES)} s.",
        f"Tolerances: state {pinning.STATE_TOL:g} of dx = {sc['x']:g} m (positions), of "
        f"sqrt(g H) = {sc['vx']:.3f} m/s (velocities), of rho0 (density), and of t; gauges "
        f"{pinning.GAUGE_BAND:g} m.",
        "",
        "Largest deviation from the unperturbed run, in units of the tolerance (a pin fails "
        "above 1):",
        "",
        "| group | variant | x | y | vx | vy | rho | t | front | column |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for group, name, units, _ in rows:
        lines.append(f"| {group} | {name} | " + " | ".join(f"{units[k]:.2g}" for k in keys) + " |")
    lines += ["", "The gauges in metres, at each pinned time:", "",
              "| variant | " + " | ".join(f"front {t:g} s" for t in pinning.GAUGE_TIMES) + " | "
              + " | ".join(f"column {t:g} s" for t in pinning.GAUGE_TIMES) + " |",
              "|---|" + "---|" * (2 * len(pinning.GAUGE_TIMES))]
    for _, name, _, phys in rows:
        lines.append(f"| {name} | " + " | ".join(f"{v:.2g}" for v in phys["front_x_by_time"]) + " | "
                     + " | ".join(f"{v:.2g}" for v in phys["column_height_by_time"]) + " |")
    lines += ["", "Pinned values: " + ", ".join(
        f"t = {t:.4f} s: front {fx:.6f} m, column {ch:.6f} m"
        for t, fx, ch in zip(base["gauge_t"], base["front_x"], base["column_height"])) + "."]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
