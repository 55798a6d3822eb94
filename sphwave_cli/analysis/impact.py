"""Impact pressure on a wall: the first-impact peak of a sensor's signal, its moving average and
resampling, and the experiment it is compared with (Lobovsky et al. 2014).

Used by ``scripts/check_impact_pressure.py``; each function is checked on synthetic signals
with known answers (``tests/unit/test_impact.py``).

First-impact peak. A sensor's signal is NaN or about zero until fluid reaches its face; it then
jumps (the front strikes the wall) and decays towards the pressure of the run-up climbing the
wall, which much later falls back and strikes again (of order 2 u / g after the impact: 0.5 s
for a front at u = 2.7 m/s). The first-impact peak is the largest value within ``window`` after
the *arrival*, the first sample at or above ``threshold``: the arrival pins where the impact
starts even when a droplet brushed the face earlier at a lower pressure, and the window, long
against the impact (milliseconds) and short against the fall-back, keeps out everything later.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from importlib import resources

import numpy as np

LOBOVSKY_FILE = "lobovsky_2014_h300_peaks.csv"
MBAR = 100.0  # Pa


@dataclass(frozen=True)
class SensorStatistics:
    """The experiment's first-impact peak at one sensor, gauge pressure in Pa."""

    sensor: int
    y: float  # height above the bed, m
    median: float
    p2_5: float
    p97_5: float


def lobovsky_h300() -> list[SensorStatistics]:
    """Table 2 of Lobovsky et al. (2014), H = 300 mm, sensors 1-4, shipped with the package
    (``sphwave_cli/data/lobovsky_2014_h300_peaks.csv``; its header gives the provenance)."""
    text = (resources.files("sphwave_cli") / "data" / LOBOVSKY_FILE).read_text(encoding="utf-8")
    rows = csv.DictReader(line for line in text.splitlines() if not line.startswith("#"))
    return [SensorStatistics(int(r["sensor"]), float(r["y_mm"]) * 1e-3,
                             float(r["median_mbar"]) * MBAR, float(r["p2_5_mbar"]) * MBAR,
                             float(r["p97_5_mbar"]) * MBAR) for r in rows]


def moving_average(t, p, window):
    """Centred moving average of the samples ``p`` at times ``t`` (increasing): at each t_i, the
    mean of the samples with |t_j - t_i| <= window / 2, NaN where any of them is NaN (a face
    not wetted all through the window has no average over it). For evenly spaced samples this
    is the box filter of that width; sphwave's gauge rows come at the first step at or after
    each multiple of the gauge interval, close enough to even."""
    t, p = np.asarray(t, float), np.asarray(p, float)
    finite = np.isfinite(p)
    sums = np.concatenate([[0.0], np.cumsum(np.where(finite, p, 0.0))])
    gaps = np.concatenate([[0], np.cumsum(~finite)])
    lo = np.searchsorted(t, t - 0.5 * window, side="left")
    hi = np.searchsorted(t, t + 0.5 * window, side="right")
    mean = (sums[hi] - sums[lo]) / (hi - lo)
    return np.where(gaps[hi] - gaps[lo] == 0, mean, np.nan)


def resample(t, p, rate):
    """The signal at ``rate`` samples per second from its first time on (linear interpolation
    between the samples; NaN where either neighbour is NaN): what a recorder sampling at that
    rate would have kept of it."""
    t, p = np.asarray(t, float), np.asarray(p, float)
    n = int(math.floor((t[-1] - t[0]) * rate + 1e-9)) + 1
    times = t[0] + np.arange(n) / rate
    k = np.clip(np.searchsorted(t, times, side="right") - 1, 0, len(t) - 2)
    f = (times - t[k]) / (t[k + 1] - t[k])
    return times, p[k] + f * (p[k + 1] - p[k])


@dataclass(frozen=True)
class Peak:
    arrival: float  # first time the signal reaches the threshold, s (NaN: never)
    time: float  # time of the peak, s
    value: float  # the peak, Pa


def first_impact_peak(t, p, threshold, window) -> Peak:
    """The largest sample within ``window`` seconds from the first sample at or above
    ``threshold`` (the arrival); NaN throughout if the signal never reaches it. Of equal
    largest samples the earliest is taken."""
    t, p = np.asarray(t, float), np.asarray(p, float)
    hits = np.flatnonzero(p >= threshold)  # NaN compares False
    if len(hits) == 0:
        return Peak(math.nan, math.nan, math.nan)
    start = hits[0]
    stop = np.searchsorted(t, t[start] + window, side="right")
    k = start + int(np.nanargmax(p[start:stop]))
    return Peak(float(t[start]), float(t[k]), float(p[k]))
