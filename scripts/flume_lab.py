#!/usr/bin/env python
"""The flume as a laboratory: generation, absorption and reflection studies, and the irregular
case against its linear prediction.

Each study runs ``sphwave run`` on a shipped case with a few ``--set`` overrides (so the runs
are exactly the command line's), analyses the gauges with ``sphwave_cli.analysis.waves`` and
writes ``BENCH_DIR/flume_<study>.md`` and ``.json`` (with the commands, the machine and the
runs' cost) and PNG pictures. The studies:

``irregular``
    ``cases/irregular_wave.toml`` to its end; each gauge at 7, 8, 9, 10 m against its linear
    and its second-order prediction (``sphwave motion --predict [--order 2]``): significant
    height 4 sigma, spectral peak, highest crest, correlation and phase lag, over the gauge's
    own window (from the long-wave front to the return of the first wave reflected at the
    beach toe: constant-depth theory holds there; the waves break only on the beach,
    bench/irregular_wave.md), over the one window common to every gauge
    (``analysis.waves.common_window``: the front at the farthest gauge to the reflection's
    return at the gauge nearest the beach), and over the whole record for comparison. The
    statistics also go to ``flume_irregular_stats.json``. A common window that is empty for
    the case's gauges is one line naming the case file and ``gauges.elevation_x``, exit 2,
    before anything runs.
``second-order``
    ``cases/regular_wave.toml`` with gauges every 0.2 m from 1 to 5 m, first-order and second-
    order (Madsen) generation: the free second harmonic (bound/free split over the gauges) and
    the peak-to-trough variation of H along the flume about its fitted decay.
``damping``
    The regular wave against a vertical far wall with the damping zone (one wavelength) in
    front of it: the reflection coefficient by the three-gauge method once the reflection is
    back at the gauges.
``beach``
    The shipped 1:10 beach: the same three-gauge reflection coefficient.
``paddle``
    The regular wave reflected off a vertical far wall, no damping zone, with and without
    active absorption: what the paddle sends back over what reaches it, from three gauges near
    the paddle (the rightward wave once the reflection is back, less the generated wave
    measured before it came back, over the leftward wave), at each of ``--periods`` (the case's
    wave height, or its steepness where that is lower) and each of ``--tunings`` (``none``, or
    the absorption's ``gain/phase``), beside the control loop's linear theory.
``paddle-spectrum``
    The same flume with a JONSWAP sea (tp the case's period): a run that absorbs at the far end
    (the generated wave) and, per tuning, one against the bare wall; what the paddle sends back
    per frequency bin, and its energy ratio over 0.7-1.5 fp.
``still-beach``
    The regular flume in still water (a paddle stroke of a micrometre), 12 s with the fluid
    filled down to the beach's face (``particles.fill_slopes``, the wave model's default) and
    with the bare lattice cut at the face: the water level at the gauges, in 0.5 s means.
``long``
    60 s with active absorption and the damping zone: the mean water level, H and Hm0 at the
    gauges over the last 30 s (5 s windows), and the paddle's drift.
``long-irregular``
    ``cases/irregular_wave.toml`` to 60 s with active absorption and its own beach: the same
    steadiness table at 7-10 m, Hm0 per window over the whole run, and the paddle's drift.

Examples::

    python scripts/flume_lab.py irregular --threads 2            # the shipped resolution
    python scripts/flume_lab.py paddle damping beach second-order long
    python scripts/flume_lab.py all --coarse --bench bench/flume_lab_coarse  # dx = d/10, short
    python scripts/flume_lab.py paddle --set physics.density_diffusion=0.05   # another model

``--coarse`` runs at dx = 0.05 m with shorter flumes (the machinery's check, minutes on one
thread); the closing numbers are those of the shipped resolution. Exit code 0 when every
study ran, 2 on bad input or a failed run.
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

from sphwave_cli.case import load_case
from sphwave_cli.errors import SphwaveError
from sphwave_cli.machine import describe_machine
from sphwave_cli.output.run_folder import (ELEVATION, PADDLE_RECORD, PREDICTION, read_run_folder,
                                           read_summary)
from sphwave_cli.analysis.waves import (EmptyWindow, SingularSpacing, beat_variation,
                                       common_window, correlation_and_lag, decay_fit,
                                       gauge_window, harmonic_amplitudes, peak_period,
                                       reflection_return_time, reflector_x, regular_reflection,
                                       regular_theory, significant_height,
                                       window_start, window_statistics,
                                       zero_crossing_waves)

ROOT = Path(__file__).resolve().parents[1]
REGULAR = ROOT / "cases" / "regular_wave.toml"
IRREGULAR = ROOT / "cases" / "irregular_wave.toml"
STUDIES = ("irregular", "second-order", "damping", "beach", "still-beach", "paddle",
           "paddle-spectrum", "long", "long-irregular")
COARSE_DX = 0.05


class Lab:
    """Runs and reports of one invocation (options shared by the studies)."""

    def __init__(self, args):
        self.args = args
        self.runs_dir = args.runs
        self.bench = args.bench
        self.bench.mkdir(parents=True, exist_ok=True)

    # ----------------------------------------------------------------- runs
    def sets(self, overrides, end_time=None):
        """The ``--set`` overrides of a study's run: the command line's, the study's, and
        those of ``--coarse``."""
        sets = list(self.args.overrides) + list(overrides)
        if self.args.coarse:
            sets.append(f"particles.dx={COARSE_DX}")
        if end_time is not None:
            sets.append(f"end_time={end_time!r}")
        return sets

    def run(self, name, case, overrides, end_time=None):
        """``sphwave run CASE --set ...`` into RUNS/<name> (reused with --reuse when it
        finished); returns (folder, command line, summary)."""
        sets = self.sets(overrides, end_time)
        sets.append("output.snapshots=false")
        out = self.runs_dir / name
        cmd = ["sphwave", "run", str(case.relative_to(ROOT)), "--out", str(out), "--threads",
               str(self.args.threads), "--quiet", "--overwrite"]
        for s in sets:
            cmd += ["--set", s]
        shown = " ".join(c if " " not in c and '"' not in c else f"'{c}'" for c in cmd)
        done = read_summary(out)
        if not (self.args.reuse and done is not None and done.get("status") == "finished"):
            print("running:", shown, flush=True)
            res = subprocess.run([sys.executable, "-m", "sphwave_cli", *cmd[1:]], cwd=ROOT)
            if res.returncode != 0:
                raise SystemExit(f"flume_lab: the run {name} failed with exit code "
                                 f"{res.returncode}")
        folder = read_run_folder(out)
        return folder, shown, folder.summary()

    # ----------------------------------------------------------------- reports
    def write(self, study, title, lines, data, figures=(), stats=None):
        """BENCH/flume_<study>.md and .json (and the PNGs); with ``stats``, the gauge
        statistics the report prints also as the small ``flume_<study>_stats.json``."""
        stem = self.bench / f"flume_{study.replace('-', '_')}"
        head = [f"# {title}", "", f"Command: `{self.command}`  ", f"Machine: {describe_machine()}  ",
                f"Date: {time.strftime('%Y-%m-%d %H:%M')}", ""]
        if self.args.coarse:
            head += [f"**Coarse check of the machinery** (dx = {COARSE_DX} m, shortened flumes): "
                     "not the closing numbers, which are made at the cases' own resolution.", ""]
        text = "\n".join(head + lines) + "\n"
        stem.with_suffix(".md").write_text(text)
        stem.with_suffix(".json").write_text(json.dumps(data, indent=2, default=_plain) + "\n")
        written = [stem.with_suffix(".md"), stem.with_suffix(".json")]
        if stats is not None:
            small = stem.parent / f"{stem.name}_stats.json"
            small.write_text(json.dumps({"command": self.command, "coarse": self.args.coarse,
                                         **stats}, indent=1, default=_plain) + "\n")
            written.append(small)
        for suffix, fig in figures:
            png = stem.parent / f"{stem.name}_{suffix}.png"
            fig.savefig(png, dpi=100)
            written.append(png)
        print(text)
        print("wrote " + ", ".join(str(p) for p in written))


def _plain(v):
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, complex):
        return [v.real, v.imag]
    return str(v)


def run_line(name, shown, summary):
    p = summary["particles"]
    return (f"- `{name}`: `{shown}`: {p['total']} particles ({p['fluid']} fluid), "
            f"{summary['steps']} steps to t = {summary['sim_time']:g} s, "
            f"{summary['wall_time_s']:.0f} s wall on {summary.get('threads')} thread(s), "
            f"{summary['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s, status "
            f"{summary['status']}")


def _figure(nrows, size=(1200, 800)):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(size[0] / 100, size[1] / 100), dpi=100, layout="constrained")
    return fig, fig.subplots(nrows, 1, squeeze=False).ravel()


# --------------------------------------------------------------------------- irregular

def irregular_common_window(lab):
    """The window common to the irregular case's gauges, as the study's run will have them
    (checked before anything runs); ValueError naming the case file when it is empty."""
    probe = load_case(IRREGULAR, lab.sets([]))
    try:
        return common_window(probe)
    except EmptyWindow as exc:
        raise ValueError(f"{IRREGULAR.relative_to(ROOT)}: {exc}") from None


def wave_by_wave_rows(case, header, t, meas, pred2, rows):
    """Per gauge, over its own window: each second-order predicted wave (zero up-crossing)
    beside the run over its interval moved by the common window's lag
    (``analysis.waves.wave_by_wave``), with Goda's breaking height for the predicted wave's
    period at the gauge's depth (flat bed): a predicted wave above it cannot be carried by
    the real flow. Returns (the pairs as dicts, the report's lines)."""
    from sphwave_cli.analysis.flow import goda_breaking_height
    from sphwave_cli.analysis.waves import wave_by_wave
    from sphwave_cli.case.derived import Derived

    depth = Derived.from_case(case).paddle_depth
    out = ["", "Wave by wave, over each gauge's own window: the second-order prediction's "
           "zero-up-crossing waves, each beside the run over the same interval moved by the "
           "common window's lag, and Goda's breaking height for the predicted wave's period in "
           f"d = {depth:g} m on a flat bed (`analysis.flow.goda_breaking_height`; a predicted "
           "wave above it breaks, or is never formed, in the real flow).", "",
           "| gauge | predicted: t (s), T (s), H (m), crest (m) | Goda H_b (m) | run: H (m), "
           "crest (m) | H run / predicted |", "|---|---|---|---|---|"]
    pairs = []
    for j, x in enumerate(case.gauges.elevation_x):
        lag = next(r["lag_s_2"] for r in rows if r["x_m"] == x and r["window"] == "common window")
        a, b = gauge_window(case, x)
        for w in wave_by_wave(t, meas[:, j + 1], pred2[:, j], lag, a, b):
            h_b = goda_breaking_height(depth, w.period)
            pairs.append({"gauge": header[j + 1], "goda_height_m": h_b, **vars(w)})
            flag = " (above H_b)" if w.height_pred > h_b else ""
            out.append(f"| {header[j + 1]} | {w.t_pred:.2f}, {w.period:.2f}, "
                       f"{w.height_pred:.3f}, {w.crest_pred:.3f}{flag} | {h_b:.3f} | "
                       f"{w.height_run:.3f}, {w.crest_run:.3f} | "
                       f"{w.height_run / w.height_pred:.2f} |")
    return pairs, out


def study_irregular(lab):
    from sphwave_cli.setup.wavemaker import predict_case_gauges
    from sphwave_cli.viz.plot import plot_elevation, plot_elevation_spectra

    common = irregular_common_window(lab)
    folder, shown, summary = lab.run("irregular", IRREGULAR, [])
    case = folder.case
    header, meas = folder.gauge(ELEVATION)
    t = meas[:, 0]
    if folder.prediction is None:
        raise SystemExit("flume_lab: the run wrote no gauges_elevation_linear.csv")
    _, pred = folder.gauge(PREDICTION)
    pred_t = np.column_stack([np.interp(t, pred[:, 0], pred[:, j])
                              for j in range(1, pred.shape[1])])
    if folder.prediction_order2 is not None:
        _, pred2 = folder.gauge(folder.prediction_order2.name)
        pred2_t = np.column_stack([np.interp(t, pred2[:, 0], pred2[:, j])
                                   for j in range(1, pred2.shape[1])])
    else:  # a run made before the second-order prediction was written
        pred2_t = predict_case_gauges(case, folder.case_dir, t, order=2)[1]
    rows = []
    for j, x in enumerate(case.gauges.elevation_x):
        m = meas[:, j + 1]
        windows = (("gauge window", gauge_window(case, x)), ("common window", common),
                   ("whole record", (0.0, float(t[-1]))))
        for label, (a, b) in windows:
            row = {"gauge": header[j + 1], "x_m": x, "window": label, "t_from_s": a,
                   "t_to_s": b}
            row.update(window_statistics(t, m, pred_t[:, j], a, b))
            second = window_statistics(t, m, pred2_t[:, j], a, b)
            row.update({f"{k}_2": v for k, v in second.items()
                        if k not in ("Hs_m", "Tp_s", "crest_m")})
            rows.append(row)
    toe = reflector_x(case)
    lines = [run_line("irregular", shown, summary), "",
             "Linear prediction: the paddle's whole motion (Eq. 16 segments, ramp included) "
             "Fourier transformed, each component through the piston transfer function at its "
             "own kd and propagated with its own wavenumber (sphwave_cli/wavemaker/prediction.py;"
             " the run's gauges_elevation_linear.csv). Second-order prediction: the linear one "
             "plus the bound sum and difference waves of every pair of components and the free "
             "waves the first-order paddle makes (sphwave_cli/wavemaker/second_order.py; "
             "gauges_elevation_order2.csv). Hs = 4 sigma of the record over the window; Tp from "
             "the Welch spectrum's peak; the highest crest above still water; correlation at "
             "zero lag and the lag of the measured record behind the prediction (positive: "
             "late) at the best correlation.", "",
             "Windows. The gauge window runs from the long-wave front's arrival (x / sqrt(g d)) "
             f"to the return of the first wave reflected at the beach toe (x = {toe:g} m; each "
             "segment's front at its group speed); the common window, the same for every gauge, "
             "from the front at the farthest gauge to the reflection's return at the gauge "
             f"nearest the beach: t = {common[0]:.2f}-{common[1]:.2f} s. The waves break only on "
             "the beach (bench/irregular_wave.md), so after the window the gauges see reflected "
             "and broken waves that constant-depth theory does not describe.", "",
             "Err 2nd at lag: the run's Hs over the window moved by its lag behind the "
             "second-order prediction (the same waves as the prediction's) against the "
             "prediction's over the window.", "",
             "| gauge | window (s) | Hs (m) | Hs lin (m) | err lin | Hs 2nd (m) | err 2nd | "
             "err 2nd at lag | crest (m) | crest lin | crest 2nd | Tp (s) | Tp lin (s) | "
             "corr lin | lag lin (s) | r at lag lin | corr 2nd | lag 2nd (s) | r at lag 2nd |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['gauge']} ({r['window']}) | {r['t_from_s']:.1f}-{r['t_to_s']:.1f} | "
                     f"{r['Hs_m']:.4f} | {r['Hs_pred_m']:.4f} | {r['Hs_err_pct']:+.1f} % | "
                     f"{r['Hs_pred_m_2']:.4f} | {r['Hs_err_pct_2']:+.1f} % | "
                     f"{r['Hs_err_aligned_pct_2']:+.1f} % | {r['crest_m']:.4f} | "
                     f"{r['crest_pred_m']:.4f} | {r['crest_pred_m_2']:.4f} | {r['Tp_s']:.3f} | "
                     f"{r['Tp_pred_s']:.3f} | {r['corr']:.3f} | {r['lag_s']:+.3f} | "
                     f"{r['corr_at_lag']:.3f} | {r['corr_2']:.3f} | {r['lag_s_2']:+.3f} | "
                     f"{r['corr_at_lag_2']:.3f} |")
    ok = all(abs(r["Hs_err_pct"]) <= 10 for r in rows if r["window"] == "gauge window")
    ok2 = all(abs(r["Hs_err_pct_2"]) <= 5 for r in rows if r["window"] == "common window")
    ok2_lag = all(abs(r["Hs_err_aligned_pct_2"]) <= 5 for r in rows
                  if r["window"] == "common window")
    lines += ["", f"Hs within 10 % of the linear prediction at every gauge over its own window: "
              f"{'yes' if ok else 'no'}; within 5 % of the second-order prediction at every "
              f"gauge over the common window: {'yes' if ok2 else 'no'}, and with the window "
              f"moved by the lag: {'yes' if ok2_lag else 'no'}. Run time: "
              f"{summary['wall_time_s'] / 60:.1f} min on {summary.get('threads')} thread(s)."]
    waves, wave_lines = wave_by_wave_rows(case, header, t, meas, pred2_t, rows)
    lines += wave_lines
    elevation = folder.path / ELEVATION
    figs = [("prediction", plot_elevation(elevation, prediction=(t, pred_t),
                                          prediction2=(t, pred2_t))),
            ("spectra", plot_elevation_spectra(elevation, prediction=(t, pred_t),
                                               prediction2=(t, pred2_t)))]
    stats = {"case": str(IRREGULAR.relative_to(ROOT)), "dx_m": case.particles.dx,
             "common_window_s": list(common), "rows": rows, "waves": waves}
    lab.write("irregular", "Irregular waves: the gauges at 7-10 m against their linear and "
              "second-order predictions", lines, {"rows": rows, "summary": summary,
                                                  "command": shown}, figs, stats=stats)


# --------------------------------------------------------------------------- second order

def study_second_order(lab):
    gauges = [round(1.0 + 0.2 * i, 3) for i in range(21)]  # 1 to 5 m, on the flat bed
    base = [f"gauges.elevation_x={gauges}", "output.gauge_interval=0.01"]
    results = {}
    lines = []
    for order in (1, 2):
        folder, shown, summary = lab.run(f"second_order_{order}", REGULAR,
                                         base + [f"wavemaker.order={order}"])
        lines.append(run_line(f"order {order}", shown, summary))
        case = folder.case
        theory = regular_theory(case)
        _, data = folder.gauge(ELEVATION)
        t = data[:, 0]
        xs = np.asarray(case.gauges.elevation_x)
        h, h1, a2, z2 = [], [], [], []
        for j, x in enumerate(xs):
            t0 = window_start(case, theory, x)
            t1 = min(reflection_return_time(case, theory, x), t[-1])
            w = zero_crossing_waves(t, data[:, j + 1], t0, t1)
            _, amps = harmonic_amplitudes(t, data[:, j + 1], theory.omega, w.t_from, w.t_to)
            h.append(w.height)
            h1.append(2 * abs(amps[0]))
            a2.append(abs(amps[1]))
            z2.append(amps[1])
        ok = np.isfinite(h)
        from sphwave_cli.analysis.waves import separate_waves
        from sphwave_cli.wavemaker.theory import stokes_second_harmonic, wavenumber

        k2 = wavenumber(2 * theory.omega, theory.depth)
        try:
            b, _ = separate_waves(np.asarray(z2)[ok], xs[ok] - case.wavemaker.x0,
                                  (2 * theory.k, k2))
            bound, free = abs(b[0]), abs(b[1])
        except SingularSpacing:
            bound = free = math.nan
        kappa, h0, loss = decay_fit(xs[ok], np.asarray(h)[ok])
        results[order] = {"x": xs.tolist(), "H": h, "H1": h1, "a2": a2, "bound_m": bound,
                          "free_m": free, "beat": beat_variation(xs[ok], np.asarray(h)[ok]),
                          "decay_per_m": loss,
                          "bound_theory_m": stokes_second_harmonic(theory.height, theory.kh,
                                                                   theory.k),
                          "summary": summary, "command": shown}
    lines += ["", "Per gauge the waves between the ramp's transient and the first reflection's "
              "return; the second harmonic's complex amplitudes at the 21 gauges split into a "
              "bound wave (wavenumber 2k) and a free one (the wavenumber of 2 omega) by least "
              "squares; the beat is the peak-to-trough variation of the zero-crossing H along "
              "the gauges about its fitted exponential decay.", "",
              "| generation | free 2nd harmonic (m) | bound (m) | Stokes bound (m) | beat of H | "
              "decay of H per m |", "|---|---|---|---|---|---|"]
    for order, r in results.items():
        lines.append(f"| order {order}{' (Madsen 1971)' if order == 2 else ''} | "
                     f"{r['free_m']:.5f} | {r['bound_m']:.5f} | {r['bound_theory_m']:.5f} | "
                     f"{100 * r['beat']:.1f} % | {100 * r['decay_per_m']:.2f} % |")
    fig, axes = _figure(2)
    for order, r in results.items():
        axes[0].plot(r["x"], r["H"], "o-", label=f"order {order}")
        axes[1].plot(r["x"], r["a2"], "o-", label=f"order {order}")
    axes[0].set_ylabel("zero-crossing H (m)")
    axes[1].set_ylabel("second harmonic |a2| (m)")
    axes[1].set_xlabel("x (m)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend()
    lab.write("second-order", "Second-order generation (Madsen 1971): the free second harmonic "
              "and the beat of H along the flume", lines, results, [("along_x", fig)])


# --------------------------------------------------------------------------- reflection

def reflection_study(lab, name, title, overrides, gauges, end_time):
    """Kr by the three-gauge method once the far end's reflection is back at the gauges."""
    folder, shown, summary = lab.run(name, REGULAR, overrides + [f"gauges.elevation_x={gauges}"],
                                     end_time)
    case = folder.case
    theory = regular_theory(case)
    _, data = folder.gauge(ELEVATION)
    t = data[:, 0]
    x = np.asarray(case.gauges.elevation_x)
    t0 = max(reflection_return_time(case, theory, xi) for xi in x) + case.wavemaker.ramp_time \
        + theory.period
    n = math.floor((t[-1] - t0) / theory.period)
    if n < 3:
        raise SystemExit(f"flume_lab: {name}: fewer than 3 periods after the reflection is back "
                         f"(from t = {t0:.1f} s): run longer")
    t1 = t0 + n * theory.period
    a_i, a_r, kr = regular_reflection(t, data[:, 1:], x, theory.omega, theory.depth,
                                      t_from=t0, t_to=t1)
    result = {"kr": kr, "incident_m": abs(a_i), "reflected_m": abs(a_r), "t_from_s": t0,
              "t_to_s": t1, "gauges": x.tolist(), "summary": summary, "command": shown}
    lines = [run_line(name, shown, summary), "",
             f"Three-gauge method (Mansard & Funke 1980) at x = {', '.join(f'{v:g}' for v in x)} m"
             f" over t = {t0:.1f}-{t1:.1f} s ({n} periods, after the reflection of the full-height"
             f" waves is back at every gauge): incident amplitude {abs(a_i):.4f} m, reflected "
             f"{abs(a_r):.4f} m, **Kr = {100 * kr:.1f} %**."]
    lab.write(name, title, lines, result)
    return result


def study_damping(lab):
    width = 6.0 if lab.args.coarse else None
    sets = ["geometry.walls=[]", "damping={}"]
    if width:
        sets += [f"geometry.tank.width={width}", f"geometry.blocks.0.width={width}"]
    reflection_study(lab, "damping", "Damping zone (one wavelength) in front of a vertical wall: "
                     "reflection coefficient", sets, [2.0, 2.28, 2.75],
                     20.0 if lab.args.coarse else 30.0)


def study_beach(lab):
    reflection_study(lab, "beach", "The shipped 1:10 beach: reflection coefficient", [],
                     [1.5, 2.0, 2.5], 30.0)


STILL_END = 12.0  # s: past the long wave's return from the paddle (the seiche's period ~10 s)
STILL_WINDOW = 0.5  # s: the level's means


def study_still_beach(lab):
    """Still water over the 1:10 beach, the fluid filled to the face or not: does the level
    stay where it starts? (``setup.geometry.fill_sloped_beds``)"""
    sets = ["wavemaker.stroke=1e-6"]
    runs = {"filled": lab.run("still_beach_filled", REGULAR, sets + ["particles.fill_slopes=true"],
                              STILL_END),
            "lattice": lab.run("still_beach_lattice", REGULAR,
                               sets + ["particles.fill_slopes=false"], STILL_END)}
    fig, (ax,) = _figure(1, (1200, 500))
    result, rows = {}, []
    for label, (folder, shown, summary) in runs.items():
        case = folder.case
        _, data = folder.gauge(ELEVATION)
        t = data[:, 0]
        edges = np.arange(0.0, t[-1] + 1e-9, STILL_WINDOW)
        mid = 0.5 * (edges[:-1] + edges[1:])
        levels = np.array([[np.mean(data[(t >= a) & (t < b), 1 + j]) for a, b in
                            zip(edges[:-1], edges[1:])] for j in range(data.shape[1] - 1)])
        fluid = summary["particles"]["fluid"]
        result[label] = {"command": shown, "summary": summary, "window_mid_s": mid,
                         "gauges_m": case.gauges.elevation_x, "levels_m": levels}
        for j, x in enumerate(case.gauges.elevation_x):
            lo, hi = int(np.argmin(levels[j])), int(np.argmax(levels[j]))
            rows.append(f"| {label} | {fluid} | {x:g} | {1000 * levels[j, lo]:+.2f} at "
                        f"{mid[lo]:.2f} s | {1000 * levels[j, hi]:+.2f} at {mid[hi]:.2f} s | "
                        f"{1000 * levels[j, -1]:+.2f} |")
            if j in (0, len(case.gauges.elevation_x) - 1):
                ax.plot(mid, 1000 * levels[j], "-" if label == "filled" else "--",
                        label=f"{label}, x = {x:g} m")
    ax.set_xlabel("t (s)")
    ax.set_ylabel(f"mean level over {STILL_WINDOW:g} s (mm)")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.legend()
    lines = [run_line(f"still_beach_{k}", v[1], v[2]) for k, v in runs.items()] + [
        "", f"`cases/regular_wave.toml` in still water (stroke 1e-6 m) to {STILL_END:g} s: the "
        f"water level at each gauge in {STILL_WINDOW:g} s means, its lowest and highest over the "
        "run and its last. `filled`: the lowest rows of each lattice column above the beach "
        "re-spaced down to the face (`particles.fill_slopes`, the wave model's default); "
        "`lattice`: the square lattice cut dx/2 from the face, which leaves a strip dx/2 thick "
        "on average with no water in it.", "",
        "| fluid | particles | gauge x (m) | lowest level (mm) | highest level (mm) | at the end (mm) |",
        "|---|---|---|---|---|---|"] + rows
    lab.write("still-beach", "Still water over the 1:10 beach: the level with and without the "
              "fill to the face", lines, result, figures=[("level", fig)])
    return result


# --------------------------------------------------------------------------- paddle

TUNINGS = {"none": [], "shallow/lowpass": ["absorption={gain='shallow', phase='lowpass'}"],
           "design/lowpass": ["absorption={gain='design', phase='lowpass'}"],
           "shallow/design": ["absorption={gain='shallow', phase='design'}"],
           "design/design": ["absorption={gain='design', phase='design'}"]}


PADDLE_GAUGES = [1.0, 1.28, 1.75]  # three gauges near the paddle, spaced for the split


def paddle_flume(lab, width):
    """The paddle studies' flume: the regular case with a vertical wall at ``width`` (no
    beach) and the three gauges; at the coarse dx a shorter ramp, so that a 6 m flume leaves
    two periods per window."""
    sets = ["geometry.walls=[]", f"geometry.tank.width={width}",
            f"geometry.blocks.0.width={width}", f"gauges.elevation_x={PADDLE_GAUGES}"]
    if lab.args.coarse:
        sets.append("wavemaker.ramp_time=1.5")
    return sets


def study_paddle(lab):
    """Early window: the generated wave alone; late window: generated + what the paddle sends
    back of the wall's reflection, against that reflection. At each of ``--periods`` (the
    case's height, or its steepness H/L where that is lower) and each of ``--tunings``
    (``none``: no absorption; ``GAIN/PHASE``: absorption.gain and .phase)."""
    from sphwave_cli.setup.geometry import build_scene
    from sphwave_cli.solver.absorption import absorber_for, predicted_reflection

    width = 6.0 if lab.args.coarse else 11.5
    gauges = PADDLE_GAUGES
    base = paddle_flume(lab, width)
    shipped = regular_theory(load_case(REGULAR, lab.sets(base)))
    steepness = shipped.height / shipped.wavelength
    periods = lab.args.periods or [shipped.period]
    results = {}
    lines = []
    for period in periods:
        sets = base + [f"wavemaker.period={period!r}"]
        probe = regular_theory(load_case(REGULAR, lab.sets(sets)))
        # the case's height, or its steepness where that is lower (shorter waves)
        height = min(shipped.height, steepness * probe.wavelength)
        stroke = height / (probe.height / probe.stroke)
        sets.append(f"wavemaker.stroke={stroke:.5g}")
        for label in lab.args.tunings:
            extra = TUNINGS[label]
            case = load_case(REGULAR, lab.sets(sets + extra))
            theory = regular_theory(case)
            cg, ramp, big = theory.group_speed, case.wavemaker.ramp_time, max(gauges)
            early = (ramp + big / cg + theory.period, (2 * width - big) / cg)
            late0 = ramp + (2 * width + big) / cg + theory.period  # the paddle's return is back
            late1 = late0 + 2 * (width - big) / cg - theory.period  # before the second wall return
            n_late = max(math.floor((late1 - late0) / theory.period), 0)
            n_early = math.floor((early[1] - early[0]) / theory.period)
            if n_early < 2 or n_late < 2:
                raise SystemExit(f"flume_lab: paddle: T = {period:g} s: windows of {n_early} and "
                                 f"{n_late} periods: make the flume longer")
            end = late0 + n_late * theory.period + 0.5
            name = f"paddle_T{period:g}_{label.replace('/', '_')}"
            folder, shown, summary = lab.run(name, REGULAR, sets + extra, end)
            lines.append(run_line(f"T = {period:g} s, absorption {label}", shown, summary))
            _, data = folder.gauge(ELEVATION)
            t, x = data[:, 0], np.asarray(gauges)
            gen, back_e, _ = regular_reflection(t, data[:, 1:], x, theory.omega, theory.depth,
                                                t_from=early[0],
                                                t_to=early[0] + n_early * theory.period)
            right, left, _ = regular_reflection(t, data[:, 1:], x, theory.omega, theory.depth,
                                                t_from=late0, t_to=late0 + n_late * theory.period)
            kp = abs(right - gen) / abs(left)
            # the flume's own damping on the way gauges -> paddle -> gauges, from the wall's
            # round trip (a vertical wall reflects all): |left| / |generated| =
            # exp(-kappa 2 (W - x_mid))
            x_mid = float(np.mean(x))
            kappa = -math.log(abs(left) / abs(gen)) / (2.0 * (width - x_mid))
            row = {"period_s": period, "kd": theory.kh, "stroke_m": stroke, "tuning": label,
                   "generated_m": abs(gen), "left_early_m": abs(back_e),
                   "right_late_m": abs(right), "left_late_m": abs(left), "paddle_kr": kp,
                   "kappa_per_m": kappa,
                   "paddle_kr_damping_corrected": kp * math.exp(2.0 * kappa * x_mid),
                   "early_s": [early[0], early[0] + n_early * theory.period],
                   "late_s": [late0, late0 + n_late * theory.period],
                   "summary": summary, "command": shown}
            if case.absorption is not None:
                scene = build_scene(case, REGULAR.parent)
                ab = absorber_for(case, scene, scene.paddle_signal)  # the run's own controller
                row.update(probe_x_m=ab.probe_x, gain_per_s=ab.gain, delay_s=ab.delay,
                           linear_theory_kr=predicted_reflection(
                               theory.omega, ab.gain, ab.delay, ab.depth, ab.g, ab.probe_x,
                               ab.filter_time, ab.drift_time))
                _, pad = folder.gauge(PADDLE_RECORD)
                row["paddle_offset_mean_m"] = float(np.mean(pad[:, 1]))
            results[name] = row
    lines += ["", f"Three gauges near the paddle (x = {', '.join(f'{v:g}' for v in gauges)} m), "
              f"a vertical wall at {width:g} m, no damping zone; at each period the stroke gives "
              f"the case's height H = {shipped.height:.4g} m, or its steepness H/L = "
              f"{steepness:.4f} where that is lower. The rightward wave over the early "
              "window (before the wall's reflection is back) is the generated one; over the late "
              "window (the wall's reflection has reached the paddle and what the paddle sent "
              "back of it has reached the gauges, before the wall's second reflection) the "
              "rightward wave less the generated one (complex amplitudes) is what the paddle "
              "sent back; over the leftward wave it is the paddle's reflection coefficient. "
              "That wave travelled twice the gauges' distance from the paddle more than the "
              "leftward one: corrected for the flume's damping kappa, measured on the wall's "
              "round trip (|leftward| / |generated| = exp(-2 kappa (W - x_mid)), the vertical "
              "wall reflecting all), it is the column after. The last column is the linear "
              "theory of the control loop (sphwave_cli/solver/absorption.py, "
              "`predicted_reflection`: far field, no evanescent modes). Tuning: "
              "`absorption.gain` / `absorption.phase` (`none`: no absorption).", "",
              "| T (s) | kd | tuning | generated (m) | leftward late (m) | rightward late (m) | "
              "paddle sends back | kappa (1/m) | corrected for damping | linear theory |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for r in results.values():
        theory_kr = f"{100 * r['linear_theory_kr']:.1f} %" if "linear_theory_kr" in r else "100 %"
        lines.append(f"| {r['period_s']:g} | {r['kd']:.2f} | {r['tuning']} | "
                     f"{r['generated_m']:.4f} | {r['left_late_m']:.4f} | "
                     f"{r['right_late_m']:.4f} | **{100 * r['paddle_kr']:.1f} %** | "
                     f"{r['kappa_per_m']:.3f} | {100 * r['paddle_kr_damping_corrected']:.1f} % | "
                     f"{theory_kr} |")
    lab.write("paddle", "Active absorption at the paddle: what it sends back of what reaches it",
              lines, results)


def study_paddle_spectrum(lab):
    """The paddle's absorption of an irregular sea: a JONSWAP spectrum (tp = the case's period,
    Hs for the case's steepness) in the paddle flume. Run A: no absorption, a damping zone
    before the far wall, so little comes back (A's rightward wave less its leftward one, which
    its rigid paddle reflects whole, is the generated wave); runs B: the wall bare, absorption
    on. Over one window after every band frequency's first return from the paddle, per
    frequency bin (Mansard & Funke over three gauges): what the paddle sends back is B's
    rightward wave less the generated one, against B's leftward wave; Kr the energy ratio over
    the band."""
    from sphwave_cli.analysis.waves import reflection_analysis
    from sphwave_cli.setup.geometry import build_scene
    from sphwave_cli.solver.absorption import absorber_for, predicted_reflection
    from sphwave_cli.wavemaker.theory import group_speed

    width = 6.0  # a continuous sea needs no long flume: the window opens at the first return
    gauges = PADDLE_GAUGES
    shipped = regular_theory(load_case(REGULAR, lab.sets([])))
    tp = shipped.period
    hs = round(0.6 * shipped.height, 4)  # about the regular wave's steepness at the peak
    base = paddle_flume(lab, width) + ['wavemaker.signal="spectrum"', f"wavemaker.hs={hs}",
                                       f"wavemaker.tp={tp!r}"]
    case = load_case(REGULAR, lab.sets(base))
    depth, g = shipped.depth, 9.81
    fp = 1.0 / tp
    band = (0.7 * fp, 1.5 * fp)
    slowest = group_speed(2.0 * math.pi * band[1], depth, g)
    t_from = case.wavemaker.ramp_time + (2 * width + max(gauges)) / slowest + tp
    t_to = t_from + 25.0  # 0.04 Hz bins, about 13 in the band
    runs = {"generated": base + ["damping={}"]}
    for label in lab.args.tunings:
        if label != "none":
            runs[label] = base + TUNINGS[label]
    lines, results, spectra = [], {}, {}
    x = np.asarray(gauges)
    for label, sets in runs.items():
        name = f"paddle_spectrum_{label.replace('/', '_')}"
        folder, shown, summary = lab.run(name, REGULAR, sets, t_to + 0.5)
        lines.append(run_line(f"spectrum, {label}", shown, summary))
        _, data = folder.gauge(ELEVATION)
        spectra[label] = reflection_analysis(data[:, 0], data[:, 1:], x, depth, g, band=band,
                                             t_from=t_from, t_to=t_to)
        results[label] = {"summary": summary, "command": shown}
    gen = spectra["generated"]
    lines += ["", f"JONSWAP Hs = {hs:g} m, tp = {tp:g} s (gamma 3.3) in the paddle flume (gauges "
              f"at {', '.join(f'{v:g}' for v in gauges)} m, a vertical wall at {width:g} m); "
              f"window {t_from:.2f}-{t_to:.2f} s (from the first return from the paddle of the "
              f"band's slowest frequency), band {band[0]:.3f}-{band[1]:.3f} Hz (0.7-1.5 fp). "
              "What the paddle sends back, bin by bin: the rightward wave of the run with the "
              "bare wall less the generated wave, over the leftward wave; Kr = sqrt(sum |sent "
              "back|^2 / sum |leftward|^2). The generated wave is the rightward wave of the run "
              "that absorbs at the far end less its leftward one (its rigid paddle sends back "
              f"whole the {100 * gen.kr:.1f} % its damping zone returns). The "
              "linear theory column weights `predicted_reflection`^2 by the leftward energy per "
              "bin.", "",
              "| tuning | Hm0 incident, generated run (m) | leftward Hm0 (m) | paddle sends back "
              "(Kr) | linear theory |", "|---|---|---|---|---|"]
    for label, ref in spectra.items():
        if label == "generated":
            continue
        # the generated wave at the face: run A's rightward wave less what its rigid paddle
        # (no absorption) sent back of the little its damping zone returned (a rigid face
        # reflects it whole and in phase: the amplitudes are referred to x = 0, the face)
        back = ref.incident - (gen.incident - gen.reflected)
        e_left = np.abs(ref.reflected) ** 2
        kr = float(math.sqrt(np.sum(np.abs(back) ** 2) / np.sum(e_left)))
        run_case = load_case(REGULAR, lab.sets(runs[label]))
        scene = build_scene(run_case, REGULAR.parent)
        ab = absorber_for(run_case, scene, scene.paddle_signal)  # the run's own controller
        theory_r = np.array([predicted_reflection(2 * math.pi * f, ab.gain, ab.delay, ab.depth,
                                                  ab.g, ab.probe_x, ab.filter_time,
                                                  ab.drift_time) for f in ref.frequencies])
        kr_theory = float(math.sqrt(np.sum(theory_r ** 2 * e_left) / np.sum(e_left)))
        results[label].update(paddle_kr=kr, linear_theory_kr=kr_theory,
                              leftward_hm0_m=ref.reflected_height * math.sqrt(2.0),
                              gain_per_s=ab.gain, delay_s=ab.delay, probe_x_m=ab.probe_x)
        lines.append(f"| {label} | {gen.incident_height * math.sqrt(2.0):.4f} | "
                     f"{ref.reflected_height * math.sqrt(2.0):.4f} | **{100 * kr:.1f} %** | "
                     f"{100 * kr_theory:.1f} % |")
    results["window_s"], results["band_hz"] = [t_from, t_to], list(band)
    results["generated"]["far_end_kr"] = gen.kr
    lab.write("paddle_spectrum", "Active absorption at the paddle, irregular waves", lines,
              results)


# --------------------------------------------------------------------------- long run

LONG_END = 60.0  # s
STEADY_SPAN = 30.0  # s: the record's last 30 s, cut into windows of whole periods


def steadiness_rows(t, eta, xs, period, skip_from=math.inf):
    """Per gauge, over the last ``STEADY_SPAN`` s in windows of whole periods (about 5 s): the
    mean level, the zero-crossing H and Hm0 per window, their spreads and the level's trend.
    Gauges at or beyond ``skip_from`` (inside a damping zone, which they would measure instead
    of the flume) are left out. Returns (window length, rows)."""
    # windows of whole periods: a mean over a fraction of a period more or less swings by up
    # to H / (2 omega window), 3 mm for the regular wave, which is not a drift
    window = period * max(1, round(5.0 / period))
    end = float(t[-1])
    edges = end - STEADY_SPAN + window * np.arange(int(STEADY_SPAN // window) + 1)
    rows = []
    for j, x in enumerate(xs):
        if x >= skip_from:
            continue
        levels, heights, hm0 = [], [], []
        for a, b in zip(edges[:-1], edges[1:]):
            w = zero_crossing_waves(t, eta[:, j], a, b)
            inside = (t >= a) & (t < b)
            levels.append(float(np.mean(eta[inside, j])))
            heights.append(w.height)
            hm0.append(significant_height(eta[inside, j]))
        heights, hm0 = np.asarray(heights), np.asarray(hm0)
        # the level's trend (m/s): a line through the windows' means (a line through the
        # record itself takes a slope from the waves' phase at its ends)
        slope = float(np.polyfit(0.5 * (edges[:-1] + edges[1:]), levels, 1)[0])
        rows.append({"x_m": x, "levels_m": levels, "H_m": heights.tolist(), "Hm0_m": hm0.tolist(),
                     "level_trend_mm_per_30s": 1000.0 * STEADY_SPAN * slope,
                     "H_mean_m": float(np.nanmean(heights)),
                     "H_spread_pct": float(100 * (np.nanmax(heights) - np.nanmin(heights))
                                           / np.nanmean(heights)),
                     "Hm0_spread_pct": float(100 * (hm0.max() - hm0.min()) / hm0.mean()),
                     "level_spread_pct_of_H": float(100 * (max(levels) - min(levels))
                                                    / np.nanmean(heights))})
    return window, rows


def steadiness_lines(rows):
    lines = ["| gauge x (m) | mean H (m) | H per window (m) | H spread | Hm0 per window (m) | "
             "Hm0 spread | mean level per window (mm) | mean level spread (% of H) | level trend "
             "(mm / 30 s) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['x_m']:g} | {r['H_mean_m']:.4f} | "
                     f"{' '.join(f'{h:.4f}' for h in r['H_m'])} | {r['H_spread_pct']:.1f} % | "
                     f"{' '.join(f'{h:.4f}' for h in r['Hm0_m'])} | {r['Hm0_spread_pct']:.1f} % | "
                     f"{' '.join(f'{1000 * v:+.1f}' for v in r['levels_m'])} | "
                     f"{r['level_spread_pct_of_H']:.1f} % | {r['level_trend_mm_per_30s']:+.1f} |")
    return lines


def paddle_drift(folder, end):
    """The paddle's mean offset from its target displacement over the last ``STEADY_SPAN`` s,
    and the largest over the run (m)."""
    _, pad = folder.gauge(PADDLE_RECORD)
    late = pad[:, 0] >= end - STEADY_SPAN
    return {"mean_offset_m": float(np.mean(pad[late, 1] - _target_x(folder, pad[late, 0]))),
            "max_abs_offset_m": float(np.max(np.abs(pad[:, 1] - _target_x(folder, pad[:, 0]))))}


def study_long(lab):
    sets = ["geometry.walls=[]", "absorption={}", "damping={}"]
    if lab.args.coarse:
        sets += ["geometry.tank.width=6.0", "geometry.blocks.0.width=6.0"]
    folder, shown, summary = lab.run("long", REGULAR, sets, LONG_END)
    case = folder.case
    theory = regular_theory(case)
    _, data = folder.gauge(ELEVATION)
    from sphwave_cli.case.derived import damping_extent

    window, rows = steadiness_rows(data[:, 0], data[:, 1:], case.gauges.elevation_x,
                                   theory.period, skip_from=damping_extent(case)[0])
    drift = paddle_drift(folder, LONG_END)
    lines = [run_line("long", shown, summary), "",
             "Regular wave, vertical far wall with the damping zone in front of it, active "
             f"absorption at the paddle; over the last 30 s in windows of {window:g} s (whole "
             "periods): the mean water level, the zero-crossing H and Hm0 = 4 sigma at each "
             "gauge. Spread = (max - min) over the windows, as % of the mean; the trend: a "
             "straight line through the windows' mean levels, its rise over 30 s.", ""]
    lines += steadiness_lines(rows)
    lines += ["", f"Paddle: its mean offset from the target displacement over the last 30 s "
              f"{1000 * drift['mean_offset_m']:+.1f} mm, the largest over the run "
              f"{1000 * drift['max_abs_offset_m']:.1f} mm (theory: H = {theory.height:.4f} m)."]
    lab.write("long", "60 s with active absorption and the damping zone: steadiness", lines,
              {"rows": rows, "paddle": drift, "summary": summary, "command": shown})


def study_long_irregular(lab):
    """The paper's irregular case to 60 s with active absorption at the paddle and its own
    1:10 beach at the far end (Kr 1.2 % for the regular wave, bench/flume_beach.md: the beach
    absorbs by breaking, so no damping zone is laid over it)."""
    sets = ["absorption={}"]
    folder, shown, summary = lab.run("long_irregular", IRREGULAR, sets, LONG_END)
    case = folder.case
    wm = case.wavemaker
    if wm.signal != "segments":
        raise SystemExit("flume_lab: long-irregular: the case's paddle signal is not 'segments'")
    # after the last segment's start the paddle runs that segment alone: a regular wave of its
    # period, whose whole periods make the windows
    period = 2.0 * math.pi / wm.omega[-1]
    _, data = folder.gauge(ELEVATION)
    t = data[:, 0]
    window, rows = steadiness_rows(t, data[:, 1:], case.gauges.elevation_x, period)
    drift = paddle_drift(folder, LONG_END)
    # the energy at each gauge over the whole run, in windows of the same length: its approach
    # to the steady state
    edges = np.arange(0.0, t[-1] + 1e-9, window)
    hm0_t = {f"{x:g}": [significant_height(data[(t >= a) & (t < b), j + 1])
                        for a, b in zip(edges[:-1], edges[1:])]
             for j, x in enumerate(case.gauges.elevation_x)}
    lines = [run_line("long_irregular", shown, summary), "",
             f"The paper's irregular waves (5 segments, the last from t = {wm.t_start[-1]:g} s: "
             f"A = {wm.amplitude[-1]:g} m, omega = {wm.omega[-1]:g} rad/s, T = {period:.3f} s), "
             "active absorption at the paddle, the shipped 1:10 beach at the far end; over the "
             f"last 30 s in windows of {window:g} s (whole periods of the last segment): the "
             "mean water level, the zero-crossing H and Hm0 = 4 sigma at each gauge. Spread = "
             "(max - min) over the windows, as % of the mean; the trend: a straight line "
             "through the windows' mean levels, its rise over 30 s.", ""]
    lines += steadiness_lines(rows)
    lines += ["", f"Hm0 per {window:g} s window over the whole run (m), window starts "
              f"{', '.join(f'{a:g}' for a in edges[:-1])} s:", ""]
    for x, v in hm0_t.items():
        lines.append(f"- {x} m: {' '.join(f'{h:.4f}' for h in v)}")
    lines += ["", f"Paddle: its mean offset from the target displacement over the last 30 s "
              f"{1000 * drift['mean_offset_m']:+.1f} mm, the largest over the run "
              f"{1000 * drift['max_abs_offset_m']:.1f} mm."]
    fig, (ax,) = _figure(1, (1200, 500))
    mid = 0.5 * (edges[:-1] + edges[1:])
    for x, v in hm0_t.items():
        ax.plot(mid, v, "o-", label=f"x = {x} m")
    ax.axvline(LONG_END - STEADY_SPAN, color="0.6", ls="--", lw=1)
    ax.set_xlabel("t (s), window centre")
    ax.set_ylabel(f"Hm0 over {window:g} s (m)")
    ax.legend()
    lab.write("long-irregular", "The irregular case to 60 s with active absorption and the "
              "beach: steadiness", lines,
              {"rows": rows, "paddle": drift, "Hm0_by_window": hm0_t,
               "window_edges_s": edges.tolist(), "summary": summary, "command": shown},
              figures=[("hm0", fig)], stats={"rows": rows, "paddle": drift,
                                             "Hm0_by_window": hm0_t,
                                             "window_edges_s": edges.tolist()})


def _target_x(folder, t):
    from sphwave_cli.setup.wavemaker import paddle_signal

    return paddle_signal(folder.case, folder.case_dir).position(t)


# --------------------------------------------------------------------------- main

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("studies", nargs="+", metavar="STUDY", help=f"{', '.join(STUDIES)} or all")
    ap.add_argument("--threads", type=int, default=1, help="threads for the runs (default 1)")
    ap.add_argument("--coarse", action="store_true",
                    help=f"dx = {COARSE_DX} m and shorter flumes: a check of the machinery")
    ap.add_argument("--runs", type=Path, default=ROOT / "out" / "flume_lab",
                    help="where the runs go (default out/flume_lab)")
    ap.add_argument("--bench", type=Path, default=ROOT / "bench",
                    help="where the reports go (default bench/)")
    ap.add_argument("--reuse", action="store_true", help="analyse finished runs again, no rerun")
    ap.add_argument("--set", dest="overrides", action="append", default=[],
                    metavar="KEY.PATH=VALUE",
                    help="a case override for every run, before the study's own (repeatable): "
                         "the wave configuration to measure with")
    ap.add_argument("--periods", type=lambda v: [float(p) for p in v.split(",")], default=None,
                    help="paddle: the regular periods (s), comma-separated (default the case's)")
    ap.add_argument("--tunings", type=lambda v: v.split(","),
                    default=["none", "shallow/lowpass", "design/design"],
                    help=f"paddle: the absorption tunings, comma-separated, from "
                         f"{', '.join(TUNINGS)} (default none,shallow/lowpass,design/design)")
    args = ap.parse_args(argv)
    if any(t not in TUNINGS for t in args.tunings):
        print(f"flume_lab: error: --tunings: choose from {', '.join(TUNINGS)}", file=sys.stderr)
        return 2
    studies = list(STUDIES) if args.studies == ["all"] else args.studies
    bad = [s for s in studies if s not in STUDIES]
    if bad:
        print(f"flume_lab: error: unknown study {bad[0]!r}; choose from {', '.join(STUDIES)} or "
              "all", file=sys.stderr)
        return 2
    lab = Lab(args)
    lab.command = " ".join(["python scripts/flume_lab.py"] + list(argv if argv is not None
                                                                  else sys.argv[1:]))
    funcs = {"irregular": study_irregular, "second-order": study_second_order,
             "damping": study_damping, "beach": study_beach,
             "still-beach": study_still_beach, "paddle": study_paddle,
             "paddle-spectrum": study_paddle_spectrum,
             "long": study_long, "long-irregular": study_long_irregular}
    try:
        for s in studies:
            funcs[s](lab)
    except (SphwaveError, ValueError) as exc:
        print(f"flume_lab: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
