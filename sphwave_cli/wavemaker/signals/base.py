"""The paddle-signal interface (``PaddleSignal``) and what is computed from any signal: the
largest paddle speed (time-step bound) and the motion table (``sphwave motion``).

Part of ``sphwave_cli.wavemaker.signals`` (conventions and references in its docstring).
"""
from __future__ import annotations

import math

import numpy as np

from sphwave_cli.wavemaker.signals.ramp import ramp, _ramp_scalar
from sphwave_cli.wavemaker.theory import (
    _as_time,
    _non_negative,
    _out,
    _positive,
)


class PaddleSignal:
    """Base class of paddle signals: ramp handling and the common interface.

    Subclasses implement ``_raw(t) -> (x0, u0)`` for an array of times at or after
    the start ``self._t0`` (the un-ramped motion and its exact derivative). The
    public motion is, with ``s = t - t0`` and the ramp ``r`` of :func:`ramp`,

    .. math:: x(t) = r(s)\\,x_0(t), \\qquad u(t) = r'(s)\\,x_0(t) + r(s)\\,u_0(t)

    for ``t >= t0`` and ``x = u = 0`` before ``t0``. ``u`` is the exact time
    derivative of ``x`` (product rule).
    """

    _t0 = 0.0
    ramp_time = 0.0

    def _raw(self, t):  # pragma: no cover - abstract
        raise NotImplementedError

    def _raw_scalar(self, t):
        """``_raw`` for one float time; subclasses may override with a math-only path."""
        x0, u0 = self._raw(np.array([t]))
        return float(x0[0]), float(u0[0])

    def _eval(self, t):
        if isinstance(t, (float, int)) and not isinstance(t, bool):
            # fast path for the solver's one-time-per-step calls (same formulas)
            t = float(t)
            if t < self._t0:
                return 0.0, 0.0, True
            x0, u0 = self._raw_scalar(t)
            r, dr = _ramp_scalar(t - self._t0, self.ramp_time)
            return r * x0, dr * x0 + r * u0, True
        ta, scalar = _as_time(t)
        flat = ta.reshape(-1)
        x = np.zeros_like(flat)
        u = np.zeros_like(flat)
        m = ~(flat < self._t0)  # NaN propagates through _raw
        if np.any(m):
            tm = flat[m]
            x0, u0 = self._raw(tm)
            r, dr = ramp(tm - self._t0, self.ramp_time)
            x[m] = r * x0
            u[m] = dr * x0 + r * u0
        return x.reshape(ta.shape), u.reshape(ta.shape), scalar

    def position(self, t):
        """Paddle offset ``x(t)`` (m) from its rest position; float or array like ``t``."""
        x, _, scalar = self._eval(t)
        return _out(x, scalar)

    def velocity(self, t):
        """Paddle velocity ``u(t) = dx/dt`` (m/s), exact; float or array like ``t``."""
        _, u, scalar = self._eval(t)
        return _out(u, scalar)

    def state(self, t):
        """``(position(t), velocity(t))`` from a single evaluation (cheaper than both calls)."""
        x, u, scalar = self._eval(t)
        return _out(x, scalar), _out(u, scalar)

    def linear_part(self):
        """The part of the motion whose waves linear theory propagates (the prediction of
        ``sphwave_cli.wavemaker.prediction``): the whole signal, except for a second-order
        paddle (``RegularSignal.linear_part``)."""
        return self

    @property
    def max_omega(self):
        """Highest angular frequency (rad/s) in the signal, used to choose sampling."""
        raise NotImplementedError  # pragma: no cover

    def describe(self):  # pragma: no cover - abstract
        """One-line human-readable description."""
        raise NotImplementedError

    def __repr__(self):
        return f"<{type(self).__name__}: {self.describe()}>"


def _check_signal(signal):
    if not (hasattr(signal, "position") and hasattr(signal, "velocity")):
        raise ValueError("signal must have position(t) and velocity(t) methods")


def max_speed(signal, t_end, n=None):
    """Largest paddle speed ``max |u(t)|`` over ``[0, t_end]`` by dense sampling.

    Samples ``n`` equally spaced times including both ends. By default
    ``n = max(2001, 64 * t_end * max_omega / (2 pi) + 1)``, i.e. at least 64
    samples per shortest period, so for a sinusoid the maximum is
    underestimated by at most ``1 - cos(pi/64)`` ~ 0.12 %; capped at 2e6
    samples. Used to bound the time step and for default speed scales.

    Parameters
    ----------
    signal : PaddleSignal
        Any signal with ``velocity(t)`` (and optionally ``max_omega``).
    t_end : float
        End time (s), >= 0.
    n : int, optional
        Number of samples (>= 2).

    Returns
    -------
    float
        ``max |u|`` (m/s).
    """
    _check_signal(signal)
    t_end = _non_negative("t_end", t_end)
    if n is None:
        try:
            w = float(signal.max_omega)
        except (AttributeError, TypeError, ValueError, NotImplementedError):
            w = 0.0
        n = int(min(2_000_000, max(2001, 64.0 * t_end * w / (2.0 * math.pi) + 1)))
    n = int(n)
    if n < 2:
        raise ValueError(f"n must be >= 2, got {n}")
    t = np.linspace(0.0, t_end, n)
    return float(np.max(np.abs(signal.velocity(t))))


def motion_table(signal, t_end, dt):
    """Paddle motion sampled at ``t = 0, dt, 2 dt, ... <= t_end`` (paper's Fig. 5).

    Parameters
    ----------
    signal : PaddleSignal
        Any signal with ``position(t)`` and ``velocity(t)``.
    t_end : float
        End time (s), >= 0; included when it is a multiple of ``dt`` (to 1e-9).
    dt : float
        Sampling interval (s), > 0.

    Returns
    -------
    (t, x, u) : tuple of numpy.ndarray
        Times (s), paddle offsets (m), paddle velocities (m/s).
    """
    _check_signal(signal)
    t_end = _non_negative("t_end", t_end)
    dt = _positive("dt", dt)
    n = int(math.floor(t_end / dt + 1e-9)) + 1
    t = dt * np.arange(n, dtype=float)
    return t, np.asarray(signal.position(t)), np.asarray(signal.velocity(t))
