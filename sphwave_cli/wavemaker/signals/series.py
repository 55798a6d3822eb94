"""A paddle motion given as a time series (CSV), interpolated by a cubic spline.

Part of ``sphwave_cli.wavemaker.signals`` (conventions and references in its docstring).
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from sphwave_cli.wavemaker.signals.base import PaddleSignal



class SeriesSignal(PaddleSignal):
    r"""Paddle displacement given as a time series, interpolated by a cubic spline.

    ``x(t)`` is the :class:`scipy.interpolate.CubicSpline` through the knots
    ``(t_j, x_j)`` with ``bc_type='clamped'`` (zero first derivative at both
    ends), and ``u(t)`` is the spline's analytic derivative. Clamped ends were
    chosen so that the paddle starts and stops at rest and the hold outside the
    data range is C1: for ``t < t_0`` the paddle is at rest at ``x_0`` (which must
    be 0) and for ``t > t_end`` it holds ``x_end`` with zero velocity. The spline
    passes through every knot exactly. The acceleration generally jumps at
    ``t_0`` and ``t_end`` (only C1 there; C2 inside); data that should start
    smoothly should start with a few samples near 0. No ramp is applied.

    Requirements (checked, ``ValueError`` otherwise): at least 4 knots, finite
    values, strictly increasing times, ``t_0 >= 0`` and ``|x_0| <= 1e-6`` m (the
    displacement is an offset from the paddle's rest position, where it starts).

    Parameters
    ----------
    times : array_like
        Knot times (s).
    positions : array_like
        Paddle displacement at the knots (m).
    source : str, optional
        Where the data came from (file name), used in messages and ``describe``.
    """

    MIN_ROWS = 4
    START_TOL = 1e-6

    def __init__(self, times, positions, source=None):
        from scipy.interpolate import CubicSpline

        where = f"paddle signal file {source}" if source is not None else "paddle series"
        t = np.asarray(times, dtype=float).ravel()
        x = np.asarray(positions, dtype=float).ravel()
        if t.shape != x.shape:
            raise ValueError(f"{where}: times and positions differ in length ({t.size} vs {x.size})")
        if t.size == 0:
            raise ValueError(f"{where}: no data rows")
        if t.size < self.MIN_ROWS:
            raise ValueError(f"{where}: needs at least {self.MIN_ROWS} data rows, found {t.size}")
        if not np.all(np.isfinite(t)) or not np.all(np.isfinite(x)):
            j = int(np.nonzero(~(np.isfinite(t) & np.isfinite(x)))[0][0])
            raise ValueError(f"{where}: non-finite value in data row {j + 1}")
        bad = np.nonzero(np.diff(t) <= 0.0)[0]
        if bad.size:
            j = int(bad[0]) + 1
            raise ValueError(
                f"{where}: times must be strictly increasing "
                f"(data row {j + 1}: t = {t[j]:g} s after t = {t[j - 1]:g} s)"
            )
        if t[0] < 0.0:
            raise ValueError(f"{where}: times must start at t >= 0, first time is {t[0]:g} s")
        if abs(x[0]) > self.START_TOL:
            raise ValueError(
                f"{where}: the first displacement must be 0 (paddle starts at rest "
                f"position), got {x[0]:g} m"
            )
        self.times = t
        self.positions = x
        self.source = source
        self.ramp_time = 0.0
        self._t0 = 0.0
        self._spline = CubicSpline(t, x, bc_type="clamped")
        self._dspline = self._spline.derivative()

    @classmethod
    def from_csv(cls, path):
        """Read a two-column CSV (time in s, displacement in m) into a signal.

        Format: lines starting with ``#`` and blank lines are ignored; the
        first remaining line is a header (column names free, e.g. ``time,x``;
        a first line that reads as two numbers is taken as data instead);
        every other line holds exactly two numbers separated by a comma (``;``,
        tabs or spaces are accepted too).

        Raises
        ------
        ValueError
            One-line message naming the file and the problem: file missing or
            unreadable, no / too few data rows, wrong column count, a value that
            is not a number, non-finite values, non-increasing times, or a
            non-zero first displacement.
        """
        p = Path(path)
        where = f"paddle signal file {p}"
        if not p.exists():
            raise ValueError(f"{where}: file not found")
        if not p.is_file():
            raise ValueError(f"{where}: not a regular file")
        try:
            text = p.read_text(encoding="utf-8-sig")
        except (OSError, UnicodeDecodeError) as exc:
            raise ValueError(f"{where}: cannot be read ({type(exc).__name__})") from None
        rows = []
        header_seen = False
        for lineno, raw in enumerate(text.splitlines(), start=1):
            line = raw.strip()
            if not line or line.startswith("#"):
                continue
            fields = [f for f in re.split(r"[,;\s]+", line) if f]
            if not header_seen:
                header_seen = True
                try:
                    vals = [float(f) for f in fields]
                except ValueError:
                    continue  # header row
                if len(vals) != 2:
                    raise ValueError(
                        f"{where}: line {lineno}: expected 2 columns (time, displacement), got {len(fields)}"
                    )
                rows.append(vals)
                continue
            if len(fields) != 2:
                raise ValueError(
                    f"{where}: line {lineno}: expected 2 columns (time, displacement), got {len(fields)}"
                )
            try:
                rows.append([float(fields[0]), float(fields[1])])
            except ValueError:
                bad = next(f for f in fields if not _is_float(f))
                raise ValueError(f"{where}: line {lineno}: cannot read {bad!r} as a number") from None
        data = np.asarray(rows, dtype=float).reshape(-1, 2)
        return cls(data[:, 0], data[:, 1], source=str(p))

    @property
    def max_omega(self):
        """Nyquist rate of the knots, ``pi / min(dt)`` (rad/s)."""
        return float(math.pi / np.min(np.diff(self.times)))

    def _raw(self, t):
        tc = np.clip(t, self.times[0], self.times[-1])
        x = self._spline(tc)
        u = self._dspline(tc)
        inside = (t > self.times[0]) & (t < self.times[-1])
        x = np.where(t >= self.times[-1], self.positions[-1], x)
        x = np.where(t <= self.times[0], self.positions[0], x)
        u = np.where(inside, u, 0.0)
        x = np.where(np.isnan(t), np.nan, x)
        return x, u

    def describe(self):
        src = self.source if self.source is not None else "array"
        return (
            f"paddle displacement series from {src}: {self.times.size} points, "
            f"t = {self.times[0]:g}..{self.times[-1]:g} s, max |x| = {np.max(np.abs(self.positions)):.4g} m "
            "(clamped cubic spline, held at the last value afterwards)"
        )


def _is_float(s):
    try:
        float(s)
    except ValueError:
        return False
    return True
