#!/usr/bin/env python
"""The downstream wall's force in dam-break impact runs, by both methods (``forces_right.csv``):
the peak Fx and when, the Fx impulse over [onset, onset + 0.5 sqrt(H/g)] (onset: the first
sample at 5 % of the still water's thrust rho0 g H^2 / 2), and the peak overturning moment Mz
about the wall's foot (the most negative: the water pushes the wall over, clockwise).

    python scripts/impact_wall_force.py out/ing_dx002 out/ing600_dx004 --csv bench/impact_wall_force.csv

H is the run's still-water depth. Prints the Markdown table of ``bench/impact.md`` and writes
the CSV (one row per run and method).
"""
from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

from sphwave_cli.analysis.impact import fixed_impulse_window
from sphwave_cli.case.derived import Derived
from sphwave_cli.output.run_folder import read_run_folder

ONSET_SHARE = 0.05  # of the still water's thrust
METHODS = (("pairs", "(a) pair forces"), ("face", "(b) face pressure"))


def wall_force_rows(folder):
    """One dict per method of the run folder's right-wall force."""
    run = read_run_folder(folder)
    derived = Derived.from_case(run.case)
    depth, rho0, g = derived.still_water_depth, derived.rho0, derived.g
    cols, data = run.forces("right")
    col = {k: i for i, k in enumerate(cols)}
    t = data[:, 0]
    thrust = 0.5 * rho0 * g * depth ** 2
    rows = []
    for method, label in METHODS:
        fx = np.nan_to_num(data[:, col[f"Fx_{method}"]])  # NaN: not yet summed (t = 0)
        mz = np.nan_to_num(data[:, col[f"Mz_{method}"]])
        onset = float(t[np.argmax(fx >= ONSET_SHARE * thrust)])
        window = (t >= onset) & (t <= onset + fixed_impulse_window(depth, g))
        k, j = int(np.argmax(fx)), int(np.argmin(mz))
        rows.append({"run": str(folder), "H_m": depth, "method": label,
                     "peak_Fx_N_per_m": float(fx[k]), "peak_t_s": float(t[k]),
                     "onset_s": onset, "Fx_impulse_Ns_per_m": float(np.trapezoid(fx[window], t[window])),
                     "peak_Mz_Nm_per_m": float(mz[j]), "still_thrust_N_per_m": thrust})
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", type=Path, help="run folders with forces_right.csv")
    ap.add_argument("--csv", type=Path, help="write the rows here")
    args = ap.parse_args(argv)
    rows = [r for folder in args.runs for r in wall_force_rows(folder)]
    print("| H | method | peak Fx (N/m) | at t (s) | Fx impulse (N s/m) | peak Mz (N m/m) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {1000 * r['H_m']:.0f} mm | {r['method']} | {r['peak_Fx_N_per_m']:.1f} | "
              f"{r['peak_t_s']:.4f} | {r['Fx_impulse_Ns_per_m']:.2f} | {r['peak_Mz_Nm_per_m']:.1f} |")
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        print(f"wrote {args.csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
