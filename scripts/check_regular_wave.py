#!/usr/bin/env python
"""Regular-wave check: wave height and period at the gauges against linear wavemaker theory.

Runs ``cases/regular_wave.toml`` (or any regular case, ``--case``, such as the flap's
``cases/flap_wave.toml``; or reads the output folder of an earlier run), and for each
elevation gauge takes the full waves (zero-up-crossing analysis) that passed it after the
ramp, then compares

* the mean crest-to-trough height H with linear theory, H = transfer(k d) * stroke with the
  case's paddle: piston_transfer for a piston (Madsen 1971; Dean & Dalrymple 1991, Eq. 6.21),
  flap_transfer for a flap, its stroke taken at the still-water level (Biesel & Suquet 1951;
  Dean & Dalrymple 1991, Sec. 6.2), k from the dispersion relation at the paddle period and
  the case's depth d;
* the mean zero-crossing period T with the paddle period;
* the height with the linear prediction of that gauge (``sphwave motion --predict``: the
  paddle's whole motion, ramp included, propagated by linear theory), with the correlation and
  the phase lag of the record against it;
* along the flume: the fitted decay of the first-harmonic height (least squares of ln H1
  against x over the gauges: the numerical damping per metre), the free second harmonic
  (bound/free split over the gauges) and the beat of H about the decay;
* the incident and reflected waves by the three-gauge method (Mansard & Funke 1980) once the
  first reflection from the far end is back at every gauge (a run longer than the case's 13 s
  is needed for it);
* against Fenton's stream-function theory (``raschii``;
  ``sphwave_cli.analysis.stream_function``), over the window common to all gauges: the mean
  crest above and trough below the mean level at each gauge against the stream-function wave
  of the same period and depth and the gauge's measured H (and the case's design H), and the
  phase speed from the lag between the gauges against the stream-function wave's in a closed
  flume (issue 28: crest and trough within 5 %, phase speed within 2 %, for a steep wave such
  as cases/regular_wave_steep.toml). Without raschii the section says so and the rest runs.

The analysis itself is ``sphwave_cli.analysis.waves`` (tested in tests/unit/test_wave_analysis.py);
this script runs the case, calls it, and writes the report.

The issue's targets are for the gauges 3 to 5 depths from the paddle (marked in the table):
|H - H_lin| / H_lin <= 10 % and |T - T_paddle| / T_paddle <= 2 %. Gauges further away are
listed too (they show the numerical damping along the flume).

The table is printed and written to ``bench/<case name>.md`` and ``bench/<case name>.csv``
(``bench/regular_wave.*`` for the shipped piston case) with the command line, the machine,
and the run's cost (wall time, particle-steps/s), the stream-function table to
``bench/<case name>_stream_function.csv``, and the gauges beside their prediction to
``bench/<case name>_prediction.png``.
Examples::

    python scripts/check_regular_wave.py                          # the case as shipped
    python scripts/check_regular_wave.py --case cases/flap_wave.toml   # the flap's
    python scripts/check_regular_wave.py --dx 0.02 --threads 2    # finer (d/25), longer
    python scripts/check_regular_wave.py --from out/regular_wave  # analyse an existing run
    python scripts/check_regular_wave.py --dx 0.05 --end-time 8 --bench /tmp/coarse
    python scripts/check_regular_wave.py --case cases/regular_wave_steep.toml \
        --bench bench/regular_wave_steep                        # H/d = 0.2 against Fenton

Exit code 0 when every gauge in the 3-5 depth band meets both targets, 1 when one misses,
2 on bad input (no gauge data, too few waves).
"""
from __future__ import annotations

import argparse
import csv
import subprocess
import sys
import time
from pathlib import Path

from sphwave_cli.case import load_case
from sphwave_cli.errors import SphwaveError
from sphwave_cli.machine import describe_machine
from sphwave_cli.output.run_folder import ELEVATION, read_run_folder
from sphwave_cli.analysis.waves import regular_theory, regular_wave_analysis

ROOT = Path(__file__).resolve().parents[1]
HEIGHT_TOL = 0.10
PERIOD_TOL = 0.02
SF_SHAPE_TOL = 0.05  # crest and trough against stream-function theory (issue 28)
SF_SPEED_TOL = 0.02  # phase speed against it


def fail(message):
    """Bad input: one line on stderr, exit code 2."""
    print(f"check_regular_wave: error: {message}", file=sys.stderr)
    raise SystemExit(2)


def verdict(rows):
    band = [r for r in rows if r["in_band"]]
    ok = bool(band) and all(r["waves"] >= 2 and abs(r["H_err_pct"]) <= 100 * HEIGHT_TOL
                            and abs(r["T_err_pct"]) <= 100 * PERIOD_TOL for r in band)
    return band, ok


# ----------------------------------------------------------------------------- reporting

def stream_function_lines(sf, why_not):
    """The stream-function section of the report (``analysis.stream_function``)."""
    lines = ["", "## Against stream-function theory", ""]
    if sf is None:
        return lines + [f"Not compared: {why_not}."]
    lines.append(f"Fenton's stream-function wave (raschii, N = {sf['order']} Fourier terms) of the "
                 f"paddle's period and the depth, in a closed flume (no mean volume flux: phase "
                 f"speed over the return current), over the window common to all gauges, t = "
                 f"{sf['t_from_s']:.2f}-{sf['t_to_s']:.2f} s ({sf['periods']} periods). Crest and "
                 "trough: the mean of the full waves' crests above and troughs below the window's "
                 "mean level, against the stream-function wave of the gauge's measured H and of "
                 f"the design H = {sf['target_height_m']:.4f} m. Targets: crest and trough within "
                 f"{100 * SF_SHAPE_TOL:g} %, phase speed within {100 * SF_SPEED_TOL:g} %.")
    lines.append("")
    lines.append("| gauge | waves | H (m) | crest (m) | SF crest (m) | err | trough (m) | SF trough (m) "
                 "| err | crest err, design H | trough err, design H |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in sf["rows"]:
        lines.append(f"| {r['gauge']} | {r['waves']} | {r['H_m']:.4f} | {r['crest_m']:.4f} | "
                     f"{r['crest_sf_m']:.4f} | {r['crest_err_pct']:+.1f} % | {r['trough_m']:.4f} | "
                     f"{r['trough_sf_m']:.4f} | {r['trough_err_pct']:+.1f} % | "
                     f"{r['crest_err_target_pct']:+.1f} % | {r['trough_err_target_pct']:+.1f} % |")
    lines.append("")
    pair = ", ".join(f"{c:.3f}" for c in sf["pairwise_c_m_s"])
    lines.append(f"Phase speed from the lag between the gauges (first harmonic's phase over omega, "
                 f"least squares along x): **{sf['c_measured_m_s']:.4f} m/s** (between consecutive "
                 f"gauges: {pair} m/s); stream function at the gauges' mean H = "
                 f"{sf['mean_height_m']:.4f} m: {sf['c_sf_m_s']:.4f} m/s ({sf['c_err_pct']:+.2f} %; "
                 f"over a zero Eulerian current it would be {sf['c_sf_euler_m_s']:.4f} m/s), at the "
                 f"design H: {sf['c_sf_target_m_s']:.4f} m/s ({sf['c_err_target_pct']:+.2f} %); "
                 f"linear theory {sf['c_linear_m_s']:.4f} m/s ({sf['c_err_linear_pct']:+.2f} %).")
    ok = (all(abs(r["crest_err_pct"]) <= 100 * SF_SHAPE_TOL
              and abs(r["trough_err_pct"]) <= 100 * SF_SHAPE_TOL for r in sf["rows"])
          and abs(sf["c_err_pct"]) <= 100 * SF_SPEED_TOL)
    lines += ["", f"Stream-function targets met at every gauge: {'yes' if ok else 'no'}."]
    return lines


def markdown(result, summary, command, note, sf=None, sf_why_not=None):
    theory, rows = result.theory, result.rows
    lines = ["# Regular wave: height and period at the gauges against linear theory", ""]
    lines.append(f"Command: `{command}`  ")
    lines.append(f"Machine: {describe_machine()}  ")
    lines.append(f"Date: {time.strftime('%Y-%m-%d %H:%M')}")
    lines.append("")
    if summary:
        p = summary["particles"]
        lines.append(f"Run: {p['fluid']} fluid + {p['wall']} wall + {p['paddle']} paddle = "
                     f"{p['total']} particles, dx = {summary.get('dx', float('nan')):g} m, "
                     f"to t = {summary['sim_time']:g} s in {summary['steps']} steps, "
                     f"{summary['wall_time_s']:.0f} s wall on {summary.get('threads')} thread(s), "
                     f"{summary['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s; dt "
                     f"{summary['dt_min']:.3g}..{summary['dt_max']:.3g} s, steps limited by "
                     + ", ".join(f"{k} {v}" for k, v in summary["dt_limited_by"].items() if v)
                     + f"; max density deviation {summary['max_density_deviation_pct']:.2f} %; "
                     f"status {summary['status']}.")
        lines.append("")
    lines.append(f"Linear theory: depth d = {theory.depth:g} m, T = {theory.period:g} s, stroke "
                 f"S = {theory.stroke:g} m, kd = {theory.kh:.4f}, L = {theory.wavelength:.4f} m, "
                 f"c_g = {theory.group_speed:.4f} m/s, H = (H/S)(kd) S = "
                 f"{theory.height:.4f} m ({theory.paddle}; H/L = "
                 f"{theory.height / theory.wavelength:.4f}, "
                 f"H/d = {theory.height / theory.depth:.3f}).")
    lines.append("")
    lines.append("Waves counted from (ramp end + x / c_g + T/2) to the end of the record; zero-up-"
                 "crossings about the window mean; H = mean crest-to-trough height of the full "
                 "waves. Targets (gauges 3-5 depths from the paddle, marked *): "
                 f"|H err| <= {100 * HEIGHT_TOL:g} %, |T err| <= {100 * PERIOD_TOL:g} %. H1: twice "
                 "the amplitude of the paddle-frequency component over the same waves (least "
                 "squares with the mean and two more harmonics), the quantity linear theory "
                 "predicts; crest and trough are about the window mean.")
    lines.append("")
    lines.append("| gauge | x (m) | x/d | waves | window (s) | H (m) | std | H lin (m) | H err | "
                 "T (s) | T err | crest (m) | trough (m) | H1 (m) | H1 err |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        mark = "*" if r["in_band"] else ""
        lines.append(f"| {r['gauge']}{mark} | {r['x_m']:g} | {r['x_over_depth']:.1f} | {r['waves']} | "
                     f"{r['t_from_s']:.2f}-{r['t_to_s']:.2f} | {r['H_m']:.4f} | {r['H_std_m']:.4f} | "
                     f"{r['H_linear_m']:.4f} | {r['H_err_pct']:+.1f} % | {r['T_s']:.4f} | "
                     f"{r['T_err_pct']:+.2f} % | {r['crest_m']:.4f} | {r['trough_m']:.4f} | "
                     f"{r['H1_m']:.4f} | {r['H1_err_pct']:+.1f} % |")
    lines.append("")
    lines.append("Against the linear prediction of each gauge (the paddle's motion, ramp included, "
                 "propagated by linear theory; sphwave_cli/wavemaker/prediction.py), over the same "
                 "waves: H pred, the measured H against it, the correlation of the two records and "
                 "the lag of the measured one (positive: it arrives late).")
    lines.append("")
    lines.append("| gauge | H (m) | H pred (m) | H err | correlation | lag (s) | a2 (m) |")
    lines.append("|---|---|---|---|---|---|---|")
    for r in rows:
        lines.append(f"| {r['gauge']} | {r['H_m']:.4f} | {r['H_pred_m']:.4f} | "
                     f"{r['H_pred_err_pct']:+.1f} % | {r['corr']:.3f} | {r['lag_s']:+.3f} | "
                     f"{r['a2_m']:.4f} |")
    lines.append("")
    kappa, h0, loss = result.decay
    lines.append(f"Decay along the flume (least squares of ln H1 against x over the gauges): "
                 f"kappa = {kappa:.4f} 1/m, {100 * loss:.2f} % of the height lost per metre; "
                 f"H1 extrapolated to the paddle {h0:.4f} m ({100 * (h0 / theory.height - 1):+.1f} % "
                 "against linear theory).")
    sh = result.second_harmonic
    if sh is not None:
        lines.append("")
        if sh.get("error"):
            lines.append(f"Second harmonic: {sh['error']}.")
        else:
            lines.append(f"Second harmonic over t = {sh['t_from_s']:.2f}-{sh['t_to_s']:.2f} s, split "
                         f"over the gauges into a bound wave (wavenumber 2k) of {sh['bound_m']:.4f} m "
                         f"and a free one (wavenumber of 2 omega) of {sh['free_m']:.4f} m "
                         f"({100 * sh['free_m'] / (theory.height / 2):.1f} % of the first harmonic); "
                         f"generation order {theory.order}. Peak-to-trough variation of H along the "
                         f"gauges about the fitted decay: {100 * sh['beat']:.1f} %.")
    ref = result.reflection
    if ref is not None:
        lines.append("")
        if ref.get("error"):
            lines.append(f"Reflection (three-gauge method): {ref['error']}.")
        else:
            lines.append(f"Reflection (Mansard & Funke 1980, all gauges, t = {ref['t_from_s']:.2f}-"
                         f"{ref['t_to_s']:.2f} s, after the first reflection is back at each): "
                         f"incident amplitude {ref['incident_m']:.4f} m, reflected "
                         f"{ref['reflected_m']:.4f} m, Kr = {100 * ref['kr']:.1f} %.")
    lines.append("")
    band, ok = verdict(rows)
    lines.append(f"Verdict: {'all gauges in the band meet both targets' if ok else 'at least one gauge in the band misses a target'}.")
    lines += stream_function_lines(sf, sf_why_not)
    if note:
        lines += ["", note]
    return "\n".join(lines) + "\n"


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


# ----------------------------------------------------------------------------- main

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", type=Path, default=ROOT / "cases" / "regular_wave.toml",
                    help="case file (default: cases/regular_wave.toml)")
    ap.add_argument("--dx", type=float, help="particle spacing (default: the case's)")
    ap.add_argument("--end-time", type=float, help="simulated time (default: the case's)")
    ap.add_argument("--set", dest="overrides", action="append", default=[],
                    metavar="KEY.PATH=VALUE", help="further case overrides (repeatable)")
    ap.add_argument("--threads", type=int, default=1, help="threads for the run (default 1)")
    ap.add_argument("--out", type=Path, help="run folder (default: out/<case name>_dx<dx>)")
    ap.add_argument("--from", dest="from_dir", type=Path,
                    help="analyse this existing run folder instead of running")
    ap.add_argument("--bench", type=Path,
                    help="write BENCH.md and BENCH.csv (default: bench/<case name>)")
    ap.add_argument("--note", default="", help="free text appended to the Markdown report")
    args = ap.parse_args(argv)

    overrides = list(args.overrides)
    if args.dx is not None:
        overrides.append(f"particles.dx={args.dx!r}")
    if args.end_time is not None:
        overrides.append(f"end_time={args.end_time!r}")
    shown = list(argv if argv is not None else sys.argv[1:])
    if "--note" in shown:  # the note goes into the report, not into its command line
        i = shown.index("--note")
        del shown[i:i + 2]
    command = " ".join(["python scripts/check_regular_wave.py"] + shown)

    if args.from_dir is None:
        try:
            case = load_case(args.case, overrides)
            regular_theory(case)  # a case without a regular wavemaker fails here, before the run
        except (SphwaveError, ValueError) as exc:
            fail(str(exc))
        out_dir = args.out or ROOT / "out" / f"{case.name}_dx{case.particles.dx:g}"
        cmd = [sys.executable, "-m", "sphwave_cli", "run", str(args.case), "--out", str(out_dir),
               "--threads", str(args.threads), "--quiet", "--overwrite",
               "--set", "output.snapshots=false"]
        for o in overrides:
            cmd += ["--set", o]
        print("running:", " ".join(cmd), flush=True)
        res = subprocess.run(cmd, cwd=ROOT)
        if res.returncode != 0:
            print(f"the run failed with exit code {res.returncode}", file=sys.stderr)
            return 2
    else:
        out_dir = args.from_dir
    try:
        folder = read_run_folder(out_dir)
        result = regular_wave_analysis(folder)
    except (SphwaveError, ValueError) as exc:
        fail(str(exc))
    summary = folder.summary()
    if summary is not None:
        summary["dx"] = folder.case.particles.dx
    if not any(r["waves"] for r in result.rows):
        fail(f"{out_dir}: no full wave passed any gauge after the ramp (run longer?)")
    sf, sf_why_not = None, None
    try:
        from sphwave_cli.analysis.stream_function import regular_stream_function_check

        sf = regular_stream_function_check(folder)
    except ImportError as exc:
        sf_why_not = str(exc)
    except ValueError as exc:
        sf_why_not = str(exc)
    text = markdown(result, summary, command, args.note, sf, sf_why_not)
    print(text)
    if args.bench is None:
        args.bench = ROOT / "bench" / folder.case.name
    args.bench.parent.mkdir(parents=True, exist_ok=True)
    # the stem plus a suffix, not with_suffix: a stem like flap_wave_dx0.015 has a dot in it
    md, table = (args.bench.parent / f"{args.bench.name}{ext}" for ext in (".md", ".csv"))
    md.write_text(text)
    write_csv(table, result.rows)
    written = [md, table]
    if sf is not None:
        sf_csv = args.bench.parent / f"{args.bench.name}_stream_function.csv"
        write_csv(sf_csv, sf["rows"])
        written.append(sf_csv)
    if result.prediction is not None:
        png = args.bench.parent / f"{args.bench.name}_prediction.png"
        write_prediction_png(folder, result.prediction, png)
        written.append(png)
    print("wrote " + ", ".join(str(p) for p in written))
    return 0 if verdict(result.rows)[1] else 1


def write_prediction_png(folder, prediction, png):
    """The gauges beside their linear prediction (``sphwave plot``'s elevation figure)."""
    try:
        from sphwave_cli.viz.plot import DPI, plot_elevation
    except ImportError:  # matplotlib is the optional viz extra
        print("no PNG: matplotlib is not installed (pip install 'sphwave[viz]')", file=sys.stderr)
        return
    fig = plot_elevation(folder.path / ELEVATION, prediction=prediction)
    fig.savefig(png, dpi=DPI)


if __name__ == "__main__":
    sys.exit(main())
