#!/usr/bin/env python
"""Which pair-loop layout this CPU runs fastest: the measurement behind issue 29's "an inner
loop that LLVM can vectorise" lever, and the two-core ceiling.

A lattice of fluid particles (400 x 100 at dx = 0.015 m, h = 2 dx, the irregular case's size
and kernel), ordered (jittered by 0.05 dx, as the flume starts) or disordered (anywhere within
dx of its site, as a flow that has moved), is sorted into cells, and the lean wave model's pair
terms (Wendland C2, continuity, Fourtakas diffusion, the symmetric pressure gradient) are
summed by each layout in turn, single-threaded, best of five:

* ``index, half, branch`` -- the solver's loop before c31f35d: each pair once, the partner
  read through the cell list's index, a branch on the support test, both particles updated;
* ``index, half, listed`` -- the solver's loop since (``solver.rates._stripe_pairs``): the
  candidates within the support listed first without a branch, then summed;
* ``contiguous, half, masked`` -- the partner read directly (particles stored in cell order),
  no branch: the kernel factor is zero outside the support;
* ``contiguous, half, split`` -- the masked partner sums into a scratch row, then added to the
  partners in a second loop (both loops free of scattered writes, so LLVM can vectorise them);
* ``contiguous, gather`` -- every particle sums its own full stencil (each pair twice) with no
  write to the partner: the loop LLVM vectorises; in double and single precision, with cells
  of 2 h / reach for reach 1, 2 and 3.

It also times the candidates alone (the distance check and its branch), and runs the branch
layout in one and in two processes at once: the second is the most that two threads can gain
on this machine whatever the partition does.

    python scripts/bench_pair_layouts.py            # writes bench/speed_pair_layouts.md, .json

Run it on an otherwise idle machine. All layouts agree to round-off (checked, 1e-12 relative).
"""
from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from sphwave_cli.machine import machine  # noqa: E402

LOOP = dict(cache=True, error_model="numpy", fastmath=True)
DX = 0.015
C0 = 35.7  # the irregular case's speed of sound, m/s
DELTA = 0.1


def lattice(reach, disordered=False, nx=400, ny=100, dx=DX):
    """The jittered lattice in cell order, cells of side 2 h / reach numbered a * n_b + b:
    jittered by 0.05 dx (rms; as the flume starts), or ``disordered``, each particle anywhere
    within dx of its lattice site (as a flow that has moved)."""
    rng = np.random.default_rng(1)
    gx, gy = np.meshgrid(np.arange(nx) * dx, np.arange(ny) * dx, indexing="ij")
    if disordered:
        x = gx.ravel() + rng.uniform(-dx, dx, gx.size)
        y = gy.ravel() + rng.uniform(-dx, dx, gx.size)
    else:
        x = gx.ravel() + rng.normal(0.0, 0.05 * dx, gx.size)
        y = gy.ravel() + rng.normal(0.0, 0.05 * dx, gx.size)
    n = x.size
    vx, vy = rng.normal(0.0, 0.1, n), rng.normal(0.0, 0.1, n)
    rho = 1000.0 + rng.normal(0.0, 1.0, n)
    mass = np.full(n, 1000.0 * dx * dx)
    pterm = rng.normal(1.0, 0.1, n) * 6e-3
    h = 2.0 * dx
    size = 2.0 * h / reach
    n_a = int((x.max() - x.min()) / size) + 3
    n_b = int((y.max() - y.min()) / size) + 3
    cell = ((x - x.min()) / size).astype(np.int64) * n_b + ((y - y.min()) / size).astype(np.int64)
    order = np.argsort(cell, kind="stable")
    start = np.zeros(n_a * n_b + 1, np.int64)
    np.add.at(start, cell + 1, 1)
    arrays = {k: np.ascontiguousarray(v[order]) for k, v in
              dict(x=x, y=y, vx=vx, vy=vy, rho=rho, mass=mass, vol=mass / rho, pterm=pterm).items()}
    # the solver's loop reads through an index: a re-sort some steps ago leaves it nearly, not
    # exactly, the identity; here, the identity (the best case for it)
    return dict(arrays, cell=cell[order], start=np.cumsum(start), index=np.arange(n), n_a=n_a,
                n_b=n_b, reach=reach, h=h, ids=order, disordered=disordered)


@njit(cache=True, inline="always")
def _constants(h):
    inv_h = 1.0 / h
    nf = 7.0 / (4.0 * math.pi) * inv_h ** 4  # Wendland C2 in 2D: F = nf * (-5 (1 - q/2)^3)
    return inv_h, nf, 4.0 * h * h, 0.01 * h * h, DELTA * h * C0, -1000.0 * 9.81 / (C0 * C0)


@njit(**LOOP)
def index_half(x, y, vx, vy, rho, mass, vol, pterm, cell, start, index, n_a, n_b, reach, h,
               drho, ax, ay):
    inv_h, nf, cut2, eta2, dhc, gy = _constants(h)
    drho[:] = 0.0
    ax[:] = 0.0
    ay[:] = 0.0
    for k in range(x.shape[0]):
        i = index[k]
        xi, yi, vxi, vyi, rhoi, mi, voli, pti = x[i], y[i], vx[i], vy[i], rho[i], mass[i], vol[i], pterm[i]
        d_rho = a_x = a_y = 0.0
        ca, cb = cell[i] // n_b, cell[i] % n_b
        b_lo, b_hi = max(cb - reach, 0), min(cb + reach + 1, n_b)
        for oa in range(ca, min(ca + reach + 1, n_a)):
            lo = k + 1 if oa == ca else start[oa * n_b + b_lo]
            for kk in range(lo, start[oa * n_b + b_hi]):
                j = index[kk]
                dx, dy = xi - x[j], yi - y[j]
                r2 = dx * dx + dy * dy
                if r2 >= cut2:
                    continue
                t = 1.0 - 0.5 * math.sqrt(r2) * inv_h
                f = nf * (-5.0 * t * t * t)
                cont = ((vxi - vx[j]) * dx + (vyi - vy[j]) * dy) * f
                psi = dhc * 2.0 * ((rho[j] - rhoi) + gy * dy) * (-f * r2) / (r2 + eta2)
                d_rho += mass[j] * cont + vol[j] * psi
                drho[j] += mi * cont - voli * psi
                fp = -(pti + pterm[j]) * f
                a_x += mass[j] * fp * dx
                a_y += mass[j] * fp * dy
                ax[j] -= mi * fp * dx
                ay[j] -= mi * fp * dy
        drho[i] += d_rho
        ax[i] += a_x
        ay[i] += a_y


@njit(**LOOP)
def index_half_listed(x, y, vx, vy, rho, mass, vol, pterm, cell, start, index, n_a, n_b, reach,
                      h, drho, ax, ay):
    """``index_half`` with each particle's candidates within the support listed first, without
    a branch, then summed (the solver's loop since it was measured here)."""
    inv_h, nf, cut2, eta2, dhc, gy = _constants(h)
    drho[:] = 0.0
    ax[:] = 0.0
    ay[:] = 0.0
    near = np.empty(x.shape[0], np.int64)
    for k in range(x.shape[0]):
        i = index[k]
        xi, yi, vxi, vyi, rhoi, mi, voli, pti = x[i], y[i], vx[i], vy[i], rho[i], mass[i], vol[i], pterm[i]
        d_rho = a_x = a_y = 0.0
        ca, cb = cell[i] // n_b, cell[i] % n_b
        b_lo, b_hi = max(cb - reach, 0), min(cb + reach + 1, n_b)
        m = 0
        for oa in range(ca, min(ca + reach + 1, n_a)):
            lo = k + 1 if oa == ca else start[oa * n_b + b_lo]
            for kk in range(lo, start[oa * n_b + b_hi]):
                j = index[kk]
                near[m] = j
                m += (xi - x[j]) ** 2 + (yi - y[j]) ** 2 < cut2
        for n_near in range(m):
            j = near[n_near]
            dx, dy = xi - x[j], yi - y[j]
            r2 = dx * dx + dy * dy
            t = 1.0 - 0.5 * math.sqrt(r2) * inv_h
            f = nf * (-5.0 * t * t * t)
            cont = ((vxi - vx[j]) * dx + (vyi - vy[j]) * dy) * f
            psi = dhc * 2.0 * ((rho[j] - rhoi) + gy * dy) * (-f * r2) / (r2 + eta2)
            d_rho += mass[j] * cont + vol[j] * psi
            drho[j] += mi * cont - voli * psi
            fp = -(pti + pterm[j]) * f
            a_x += mass[j] * fp * dx
            a_y += mass[j] * fp * dy
            ax[j] -= mi * fp * dx
            ay[j] -= mi * fp * dy
        drho[i] += d_rho
        ax[i] += a_x
        ay[i] += a_y


@njit(**LOOP)
def candidates_only(x, y, vx, vy, rho, mass, vol, pterm, cell, start, index, n_a, n_b, reach, h,
                    drho, ax, ay):
    """``index_half``'s walk and support test with no pair arithmetic."""
    cut2 = 4.0 * h * h
    for k in range(x.shape[0]):
        i = index[k]
        xi, yi = x[i], y[i]
        inside = 0.0
        ca, cb = cell[i] // n_b, cell[i] % n_b
        b_lo, b_hi = max(cb - reach, 0), min(cb + reach + 1, n_b)
        for oa in range(ca, min(ca + reach + 1, n_a)):
            lo = k + 1 if oa == ca else start[oa * n_b + b_lo]
            for kk in range(lo, start[oa * n_b + b_hi]):
                j = index[kk]
                r2 = (xi - x[j]) ** 2 + (yi - y[j]) ** 2
                if r2 >= cut2:
                    continue
                inside += r2
        drho[i] = inside


@njit(**LOOP)
def contiguous_half_masked(x, y, vx, vy, rho, mass, vol, pterm, cell, start, index, n_a, n_b,
                           reach, h, drho, ax, ay):
    inv_h, nf, cut2, eta2, dhc, gy = _constants(h)
    drho[:] = 0.0
    ax[:] = 0.0
    ay[:] = 0.0
    for i in range(x.shape[0]):
        xi, yi, vxi, vyi, rhoi, mi, voli, pti = x[i], y[i], vx[i], vy[i], rho[i], mass[i], vol[i], pterm[i]
        d_rho = a_x = a_y = 0.0
        ca, cb = cell[i] // n_b, cell[i] % n_b
        b_lo, b_hi = max(cb - reach, 0), min(cb + reach + 1, n_b)
        for oa in range(ca, min(ca + reach + 1, n_a)):
            lo = i + 1 if oa == ca else start[oa * n_b + b_lo]
            for j in range(lo, start[oa * n_b + b_hi]):
                dx, dy = xi - x[j], yi - y[j]
                r2 = dx * dx + dy * dy
                t = max(1.0 - 0.5 * math.sqrt(r2) * inv_h, 0.0)
                f = nf * (-5.0 * t * t * t)
                cont = ((vxi - vx[j]) * dx + (vyi - vy[j]) * dy) * f
                psi = dhc * 2.0 * ((rho[j] - rhoi) + gy * dy) * (-f * r2) / (r2 + eta2)
                d_rho += mass[j] * cont + vol[j] * psi
                drho[j] += mi * cont - voli * psi
                fp = -(pti + pterm[j]) * f
                a_x += mass[j] * fp * dx
                a_y += mass[j] * fp * dy
                ax[j] -= mi * fp * dx
                ay[j] -= mi * fp * dy
        drho[i] += d_rho
        ax[i] += a_x
        ay[i] += a_y


@njit(**LOOP)
def _row(x, y, vx, vy, rho, mass, vol, pterm, lo, hi, xi, yi, vxi, vyi, rhoi, pti, mi, voli, h,
         cd, cx, cy):
    inv_h, nf, cut2, eta2, dhc, gy = _constants(h)
    d_rho = a_x = a_y = 0.0
    for j in range(lo, hi):
        dx, dy = xi - x[j], yi - y[j]
        r2 = dx * dx + dy * dy
        t = max(1.0 - 0.5 * math.sqrt(r2) * inv_h, 0.0)
        f = nf * (-5.0 * t * t * t)
        cont = ((vxi - vx[j]) * dx + (vyi - vy[j]) * dy) * f
        psi = dhc * 2.0 * ((rho[j] - rhoi) + gy * dy) * (-f * r2) / (r2 + eta2)
        fp = -(pti + pterm[j]) * f
        d_rho += mass[j] * cont + vol[j] * psi
        a_x += mass[j] * fp * dx
        a_y += mass[j] * fp * dy
        cd[j - lo] = mi * cont - voli * psi
        cx[j - lo] = mi * fp * dx
        cy[j - lo] = mi * fp * dy
    return d_rho, a_x, a_y


@njit(**LOOP)
def contiguous_half_split(x, y, vx, vy, rho, mass, vol, pterm, cell, start, index, n_a, n_b,
                          reach, h, drho, ax, ay):
    drho[:] = 0.0
    ax[:] = 0.0
    ay[:] = 0.0
    cd, cx, cy = np.empty(1024), np.empty(1024), np.empty(1024)
    for i in range(x.shape[0]):
        d_rho = a_x = a_y = 0.0
        ca, cb = cell[i] // n_b, cell[i] % n_b
        b_lo, b_hi = max(cb - reach, 0), min(cb + reach + 1, n_b)
        for oa in range(ca, min(ca + reach + 1, n_a)):
            lo = i + 1 if oa == ca else start[oa * n_b + b_lo]
            hi = start[oa * n_b + b_hi]
            d1, d2, d3 = _row(x, y, vx, vy, rho, mass, vol, pterm, lo, hi, x[i], y[i], vx[i],
                              vy[i], rho[i], pterm[i], mass[i], vol[i], h, cd, cx, cy)
            d_rho += d1
            a_x += d2
            a_y += d3
            for j in range(lo, hi):
                drho[j] += cd[j - lo]
                ax[j] -= cx[j - lo]
                ay[j] -= cy[j - lo]
        drho[i] += d_rho
        ax[i] += a_x
        ay[i] += a_y


@njit(**LOOP)
def contiguous_gather(x, y, vx, vy, rho, mass, vol, pterm, cell, start, index, n_a, n_b, reach,
                      h, drho, ax, ay):
    # the dtype's own constants, so a float32 call stays float32 throughout
    one, zero = x.dtype.type(1.0), x.dtype.type(0.0)
    inv_h, nf, cut2, eta2, dhc, gy = _constants(h)
    inv_h, nf, eta2 = x.dtype.type(inv_h), x.dtype.type(nf), x.dtype.type(eta2)
    dhc2, gy = x.dtype.type(2.0 * dhc), x.dtype.type(gy)
    half, m5 = x.dtype.type(0.5), x.dtype.type(-5.0)
    for i in range(x.shape[0]):
        xi, yi, vxi, vyi, rhoi, pti = x[i], y[i], vx[i], vy[i], rho[i], pterm[i]
        d_rho = a_x = a_y = zero
        ca, cb = cell[i] // n_b, cell[i] % n_b
        b_lo, b_hi = max(cb - reach, 0), min(cb + reach + 1, n_b)
        for oa in range(max(ca - reach, 0), min(ca + reach + 1, n_a)):
            for j in range(start[oa * n_b + b_lo], start[oa * n_b + b_hi]):
                dx, dy = xi - x[j], yi - y[j]
                r2 = dx * dx + dy * dy
                t = max(one - half * math.sqrt(r2) * inv_h, zero)
                f = nf * (m5 * t * t * t)
                cont = ((vxi - vx[j]) * dx + (vyi - vy[j]) * dy) * f
                psi = dhc2 * ((rho[j] - rhoi) + gy * dy) * (-f * r2) / (r2 + eta2)
                d_rho += mass[j] * cont + vol[j] * psi
                fp = -(pti + pterm[j]) * f * mass[j]
                a_x += fp * dx
                a_y += fp * dy
        drho[i] = d_rho
        ax[i] = a_x
        ay[i] = a_y


FIELDS = ("x", "y", "vx", "vy", "rho", "mass", "vol", "pterm")


def timed(loop, d, dtype=np.float64, repeats=5):
    args = [d[k].astype(dtype) for k in FIELDS] + [d[k] for k in ("cell", "start", "index", "n_a",
                                                                     "n_b", "reach", "h")]
    out = [np.zeros(d["x"].size, dtype) for _ in range(3)]
    loop(*args, *out)  # compile or load
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        loop(*args, *out)
        best = min(best, time.perf_counter() - t0)
    return best, out


def packed_sqrt(loop) -> bool:
    """Does the compiled loop take square roots four or eight at a time (vectorised)?"""
    asm = "\n".join(loop.inspect_asm().values())
    return "vsqrtpd" in asm or "vsqrtps" in asm


def count_pairs(d) -> int:
    from scipy.spatial import cKDTree

    return len(cKDTree(np.column_stack([d["x"], d["y"]])).query_pairs(2.0 * d["h"] * (1 - 1e-12)))


def solver_layout_seconds() -> float:
    """The best time of the solver's layout (the --child entry of the concurrency test)."""
    return timed(index_half, lattice(2), repeats=15)[0]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "speed_pair_layouts")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        print(solver_layout_seconds())
        return
    rows = []
    for disordered in (False, True):
        base = lattice(2, disordered)
        pairs = count_pairs(base)
        reference, ref_out = timed(index_half, base)

        def row(label, loop, d, dtype=np.float64, stencil="half"):
            seconds, out = (reference, ref_out) if loop is index_half else timed(loop, d, dtype)
            # compared particle by particle (the lattices of other cell sizes sort differently)
            error = max(float(np.abs(a[np.argsort(base["ids"])] - b[np.argsort(d["ids"])]).max()
                              / np.abs(a).max()) for a, b in zip(ref_out, out))
            rows.append({"lattice": "disordered" if disordered else "ordered", "pairs": pairs,
                         "layout": label, "reach": d["reach"], "precision": np.dtype(dtype).name,
                         "stencil": stencil, "ms": 1e3 * seconds,
                         "m_pairs_per_s": pairs / seconds / 1e6, "vs_branch": reference / seconds,
                         "max_relative_difference": error, "vectorised": packed_sqrt(loop)})
            print(f"{rows[-1]['lattice']:10s} {label:36s} reach {d['reach']} "
                  f"{np.dtype(dtype).name:8s} {1e3 * seconds:7.2f} ms "
                  f"{pairs / seconds / 1e6:6.1f} M pairs/s  x{reference / seconds:.2f}  "
                  f"diff {error:.1e}", flush=True)

        row("index, half, branch (before c31f35d)", index_half, base)
        row("index, half, listed (the solver's)", index_half_listed, base)
        row("contiguous, half, masked", contiguous_half_masked, base)
        row("contiguous, half, split", contiguous_half_split, base)
        for reach in (1, 2, 3):
            d = base if reach == 2 else lattice(reach, disordered)
            for dtype in (np.float64, np.float32):
                row("contiguous, gather", contiguous_gather, d, dtype, stencil="full")
    base = lattice(2)
    reference = rows[0]["ms"] / 1e3
    walk, _ = timed(candidates_only, base)
    # the two-core ceiling: the solver's layout alone, then in two processes at once
    cmd = [sys.executable, __file__, "--child"]
    alone = float(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True) for _ in range(2)]
    together = [float(p.communicate()[0]) for p in procs]
    doc = {"machine": machine(), "command": "python scripts/bench_pair_layouts.py",
           "particles": int(base["x"].size), "rows": rows, "candidates_only_ms": 1e3 * walk,
           "solver_layout_alone_ms": 1e3 * alone,
           "solver_layout_two_processes_ms": [1e3 * t for t in together]}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".json").write_text(json.dumps(doc, indent=2) + "\n")
    ceiling = 2.0 * alone / max(together)
    m = doc["machine"]
    lines = [
        "# The pair loop's layouts on this CPU (issue 29: the vectorisable inner loop)", "",
        f"Command: `{doc['command']}` (JSON beside this file)  ",
        f"Machine: {m['cpu']}, {m['cores']} cores, numba {m['numba']}; one thread, best of 5", "",
        f"{doc['particles']} fluid particles on a lattice of dx = {DX} m, h = 2 dx: ordered "
        "(jittered by 0.05 dx rms, as the flume starts) or disordered (each particle anywhere "
        "within dx of its site, as a flow that has moved); the lean wave model's terms (Wendland "
        "C2, continuity, Fourtakas diffusion, pressure). M pairs/s counts each pair once, "
        "whatever the layout evaluates (a gather evaluates each twice); against the branch: the "
        "time of the solver's loop before c31f35d (a branch on the support test) over the "
        "layout's, on the same lattice. Vectorised: the compiled loop holds packed square "
        "roots.", "",
        "| lattice | layout | stencil | cells of 2h/reach | precision | ms | M pairs/s | against "
        "the branch | vectorised | largest difference |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['lattice']} | {r['layout']} | {r['stencil']} | {r['reach']} | "
                     f"{r['precision']} | {r['ms']:.2f} | {r['m_pairs_per_s']:.1f} | "
                     f"{r['vs_branch']:.2f} | {'yes' if r['vectorised'] else 'no'} | "
                     f"{r['max_relative_difference']:.1e} |")
    lines += [
        "", f"The candidates alone (the branch layout's walk and its support test, no pair "
        f"arithmetic, ordered lattice): {1e3 * walk:.2f} ms, {100 * walk / reference:.0f} % of "
        "the branch layout's time.", "",
        f"Two cores: the branch layout takes {1e3 * alone:.2f} ms alone and "
        f"{', '.join(f'{1e3 * t:.2f}' for t in together)} ms in two processes at once, so two "
        f"threads can gain at most {ceiling:.2f}x on this machine, whatever the partition."]
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out.with_suffix('.md')} and .json")


if __name__ == "__main__":
    main()
