"""Scalar results of one run folder, for a sweep's summary table and the benchmark scripts.

Everything here is read back from what ``sphwave run`` wrote (``summary.json``,
``gauges_*.csv``, ``case.resolved.toml``, and the final state in ``checkpoint.npz``), so the
numbers are the same wherever and however the run went:

* the run: simulated time reached, max density deviation, largest fluid speed;
* every gauge column: max, min, mean and standard deviation over its record (NaN samples, a
  surface not found, left out);
* a dam break whose column has the experiment's shape (``viz.plot.dam_break_scales``): the
  surge-front error in X* against Koshizuka & Oka (1996) for t* <= 3.2, raw and with the one
  time shift that fits best (``analysis.flow.curve_error``, ``analysis.flow.best_shift``).
"""
from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from sphwave_cli.output.run_folder import (CHECKPOINT, RESOLVED, SURGE, case_fields, has_resolved,
                                           read_checkpoint, read_gauge_csv, read_resolved,
                                           read_summary)

GAUGE_STATS = (("max", np.nanmax), ("min", np.nanmin), ("mean", np.nanmean), ("std", np.nanstd))
SUMMARY_RESULTS = ("sim_time", "max_density_deviation_pct", "max_fluid_speed", "dt_min", "dt_max")


def resolved_case(folder: Path) -> dict:
    """The folder's ``case.resolved.toml`` without the sphwave/derived tables."""
    return case_fields(read_resolved(folder))


def final_state(folder: Path) -> SimpleNamespace:
    """The particles at the end of the run (the checkpoint written when it ended: finished, or
    the last good state of a numerical failure) as attributes x, y, vx, vy, rho, mass, kind,
    t, ``case`` (the resolved ``Case``), and the bodies: ``parts`` (``Scene.parts``) and
    ``frame`` (where they were, a ``solver.bodies.BodyFrame``)."""
    from sphwave_cli.case import case_from_dict

    from sphwave_cli.output.run_folder import read_run_folder
    from sphwave_cli.setup.geometry import build_scene
    from sphwave_cli.solver.bodies import FRAME_FIELDS, new_frame

    folder = Path(folder)
    state, _ = read_checkpoint(folder / CHECKPOINT)
    case = case_from_dict(resolved_case(folder), source=str(folder / RESOLVED))
    # the bodies (the paddle among them) and where they were: for the guard's count
    parts = build_scene(case, read_run_folder(folder).case_dir).parts
    frame = new_frame([state[f"body_{k}"] for k in FRAME_FIELDS])
    return SimpleNamespace(case=case, t=float(state["t"]), parts=parts, frame=frame,
                           **{k: state[k] for k in ("x", "y", "vx", "vy", "rho", "mass", "kind")})


def gauge_statistics(folder: Path) -> dict:
    """``{column_stat: value}`` over every measured gauge CSV of the folder (the predictions
    the run writes beside them, ``run_folder.PREDICTIONS``, share their column names and would
    overwrite the measured values)."""
    import warnings

    from sphwave_cli.output.run_folder import PREDICTIONS

    out = {}
    for path in sorted(Path(folder).glob("gauges_*.csv")):
        if path.name in PREDICTIONS:
            continue
        header, data = read_gauge_csv(path)
        for k, col in enumerate(header[1:], start=1):
            values = data[:, k]
            if not np.isfinite(values).any():
                continue
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                for stat, fn in GAUGE_STATS:
                    out[f"{col}_{stat}"] = float(fn(values))
    return out


def front_errors(folder: Path) -> dict:
    """Surge-front errors of a dam break with the experiment's column (else {})."""
    from sphwave_cli.analysis.flow import (FRONT_T_STAR_MAX, best_shift, curve_error,
                                      dam_break_dimensionless, experiment_front)
    from sphwave_cli.viz.plot import dam_break_scales

    path = Path(folder) / SURGE
    if not path.exists():
        return {}
    header, data = read_gauge_csv(path)
    if "front_x" not in header or len(data) < 2:
        return {}
    from sphwave_cli.case import case_from_dict

    s = dam_break_scales(case_from_dict(resolved_case(folder), source=str(Path(folder) / RESOLVED)))
    if not s["experiment"]:
        return {}
    height = data[:, header.index("column_height")] if "column_height" in header else data[:, 0]
    t_star, x_star, _ = dam_break_dimensionless(data[:, 0], data[:, header.index("front_x")],
                                                height, s["a"], s["g"], s["x_back"])
    exp = experiment_front()
    rms, mx, npts = curve_error(t_star, x_star, exp[:, 0], exp[:, 1], FRONT_T_STAR_MAX)
    shift = best_shift(t_star, x_star, exp[:, 0], exp[:, 1], FRONT_T_STAR_MAX)
    rms_s, mx_s, _ = curve_error(t_star, x_star, exp[:, 0], exp[:, 1], FRONT_T_STAR_MAX, shift)
    return {"front_rms": rms, "front_max": mx, "front_points": npts, "front_shift_t_star": shift,
            "front_rms_shifted": rms_s, "front_max_shifted": mx_s}


def case_results(folder: Path) -> dict:
    """Every scalar result of a run folder ({} when it holds no summary yet)."""
    summary = read_summary(folder)
    if summary is None:
        return {}
    out = {k: summary[k] for k in SUMMARY_RESULTS if summary.get(k) is not None}
    out.update(gauge_statistics(folder))
    if has_resolved(folder):
        out.update(front_errors(folder))
    return {k: v for k, v in out.items() if not (isinstance(v, float) and math.isnan(v))}
