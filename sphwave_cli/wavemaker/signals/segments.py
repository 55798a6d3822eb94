"""The paper's segmented paddle motion (Eq. 16): sinusoidal segments blended at their boundaries.

Part of ``sphwave_cli.wavemaker.signals`` (conventions and references in its docstring).
"""
from __future__ import annotations

import math

import numpy as np

from sphwave_cli.wavemaker.signals.base import PaddleSignal
from sphwave_cli.wavemaker.signals.ramp import _ramp_text
from sphwave_cli.wavemaker.theory import (
    _non_negative,
    _sech2,
)


class SegmentsSignal(PaddleSignal):
    r"""Segmented sinusoidal paddle motion of the paper's Eq. 16, corrected.

    Segment ``i`` (``i = 0..N-1``, starting at ``t_i``) is

    .. math:: x_i(t) = A_i \sin(\omega_i (t - t_i)), \qquad u_i = A_i \omega_i \cos(\omega_i (t - t_i)).

    The paper (Eq. 16) blends consecutive segments as
    ``x = s1 x_i + s2 x_{i+1}`` with ``s1 = (1 - tanh(k (t - T)))/2``,
    ``s2 = (1 + tanh(k (t - T)))/2``, ``k = max(omega_i, omega_{i+1})``. The
    printed paper centres the switch at ``T = t_i``, which switches segment ``i``
    off at its own start; sphwave centres it at the boundary ``T = t_{i+1}``.

    **Blend used (continuous by construction).** Applying two-segment blends
    piecewise (blend ``(i, i+1)`` between the midpoints ``(t_i+t_{i+1})/2`` and
    ``(t_{i+1}+t_{i+2})/2``) jumps at each midpoint by about
    ``A exp(-k (t_{i+1}-t_i))``, because the tanh weights there are not exactly
    0/1. sphwave instead writes the motion everywhere as one smooth partition of
    unity,

    .. math::

        x(t) = \sum_i w_i(t)\,x_i(t), \qquad
        w_i(t) = \tfrac12\left[\tanh(k_{i-1,i}(t - t_i)) - \tanh(k_{i,i+1}(t - t_{i+1}))\right],

    with ``k_{i,i+1} = max(omega_i, omega_{i+1})``; for the first segment the
    left tanh is replaced by 1, ``w_0 = (1 - tanh(k_{01}(t - t_1)))/2``, and for
    the last the right tanh by -1 (no switch-off),
    ``w_{N-1} = (1 + tanh(k_{N-2,N-1}(t - t_{N-1})))/2``. The weights telescope
    to ``sum_i w_i = 1`` and are C-infinity. Wherever only
    segments ``i`` and ``i+1`` matter, ``w_i = s1``, ``w_{i+1} = s2`` of the
    (corrected) Eq. 16 up to terms of order ``exp(-2 k |t - t_j|)`` from the other
    boundaries; away from the boundaries (``k |t - t_j| >> 1``) the motion is the
    single segment's sinusoid. A single segment is a plain sinusoid.

    **Velocity.** ``u = sum_i (w_i' x_i + w_i u_i)`` with
    ``w_i' = (k_{i-1,i} sech^2(k_{i-1,i}(t-t_i)) - k_{i,i+1} sech^2(k_{i,i+1}(t-t_{i+1})))/2``:
    the exact derivative of ``x``. The paper's printed ``u_p`` omits the
    ``s1', s2'`` terms; with ``k = max omega`` these are of the same order as
    ``A omega`` near each boundary and are included here so that ``u = dx/dt``.

    **Start.** Before ``t_start[0]`` the paddle is at rest at 0. With
    ``ramp_time = 0`` (default, the paper's motion) ``x(t_0) = 0`` up to
    ``max|A| exp(-2 k_{01} (t_1 - t_0))`` (e.g. < 1e-9 m for segments a few
    seconds long) and the paddle starts impulsively with ``u(t_0) ~ A_0 omega_0``;
    with ``ramp_time > 0`` the whole signal is multiplied by the C2 ramp of
    :func:`ramp` (started at ``t_start[0]``) and ``x = u = 0`` exactly at the
    start. The ramp is not part of Eq. 16.

    Parameters
    ----------
    t_start : sequence of float
        Segment start times (s), strictly increasing, ``t_start[0] >= 0``
        (usually 0).
    amplitude : sequence of float
        Segment paddle amplitudes ``A_i`` (m), >= 0.
    omega : sequence of float
        Segment angular frequencies (rad/s), > 0.
    ramp_time : float, optional
        Start-up ramp duration (s); 0 (default) = none.

    Raises
    ------
    ValueError
        Empty or mismatched sequences, non-increasing ``t_start``, negative
        ``t_start[0]``, negative amplitude, non-positive omega.
    """

    def __init__(self, t_start, amplitude, omega, ramp_time=0.0):
        ts = np.atleast_1d(np.asarray(t_start, dtype=float)).ravel()
        amp = np.atleast_1d(np.asarray(amplitude, dtype=float)).ravel()
        om = np.atleast_1d(np.asarray(omega, dtype=float)).ravel()
        if not (len(ts) == len(amp) == len(om)):
            raise ValueError(
                "segments: t_start, amplitude and omega must have the same length, "
                f"got {len(ts)}, {len(amp)}, {len(om)}"
            )
        if len(ts) == 0:
            raise ValueError("segments: at least one segment is required")
        for name, arr in (("t_start", ts), ("amplitude", amp), ("omega", om)):
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"segments: {name} values must be finite")
        if ts[0] < 0.0:
            raise ValueError(f"segments: t_start[0] must be >= 0, got {ts[0]:g}")
        bad = np.nonzero(np.diff(ts) <= 0.0)[0]
        if bad.size:
            i = int(bad[0]) + 1
            raise ValueError(
                f"segments: t_start must be strictly increasing "
                f"(t_start[{i}] = {ts[i]:g} <= t_start[{i - 1}] = {ts[i - 1]:g})"
            )
        if np.any(amp < 0.0):
            i = int(np.nonzero(amp < 0.0)[0][0])
            raise ValueError(f"segments: amplitude must be >= 0 (amplitude[{i}] = {amp[i]:g})")
        if np.any(om <= 0.0):
            i = int(np.nonzero(om <= 0.0)[0][0])
            raise ValueError(f"segments: omega must be > 0 rad/s (omega[{i}] = {om[i]:g})")
        self.t_start = ts
        self.amplitude = amp
        self.omega = om
        self.ramp_time = _non_negative("ramp_time", ramp_time)
        self._t0 = float(ts[0])
        # blend rates at the interior boundaries t_1..t_{N-1}
        self.k_blend = np.maximum(om[:-1], om[1:])
        self._seg = [(float(a), float(b), float(c)) for a, b, c in zip(ts, amp, om)]
        self._bnd = [(float(k), float(tb)) for k, tb in zip(self.k_blend, ts[1:])]

    @property
    def max_omega(self):
        """Largest segment (and blend) rate, rad/s."""
        return float(np.max(self.omega))

    def weights(self, t):
        """Partition-of-unity weights ``w_i(t)`` and derivatives, shape ``(N,) + t.shape``.

        See the class docstring for the formula; ``sum_i w_i = 1`` identically.
        """
        ta = np.asarray(t, dtype=float)
        n = len(self.t_start)
        # switch functions at boundaries j = 1..N-1: th_j = tanh(k_j (t - t_j))
        col = (-1,) + (1,) * ta.ndim
        k = self.k_blend.reshape(col)
        arg = k * (ta[None, ...] - self.t_start[1:].reshape(col))
        th = np.tanh(arg)
        dth = k * _sech2(arg)
        one = np.ones((1,) + ta.shape)
        zero = np.zeros((1,) + ta.shape)
        left = np.concatenate([one, th], axis=0)  # tanh at t_i (1 for i = 0)
        right = np.concatenate([th, -one], axis=0)  # tanh at t_{i+1} (-1 for last)
        dleft = np.concatenate([zero, dth], axis=0)
        dright = np.concatenate([dth, zero], axis=0)
        w = 0.5 * (left - right)
        dw = 0.5 * (dleft - dright)
        assert w.shape[0] == n
        return w, dw

    def segment(self, i, t):
        """Segment ``i`` alone: ``(x_i(t), u_i(t))`` (no blend, no ramp)."""
        ta = np.asarray(t, dtype=float)
        ph = self.omega[i] * (ta - self.t_start[i])
        return self.amplitude[i] * np.sin(ph), self.amplitude[i] * self.omega[i] * np.cos(ph)

    def _raw_scalar(self, t):
        n = len(self._seg)
        th = []
        dth = []
        for k, tb in self._bnd:
            z = k * (t - tb)
            th.append(math.tanh(z))
            e = math.exp(-2.0 * min(abs(z), 300.0))
            dth.append(k * 4.0 * e / (1.0 + e) ** 2)
        x = 0.0
        u = 0.0
        for i, (ti, a, om) in enumerate(self._seg):
            left, dleft = (1.0, 0.0) if i == 0 else (th[i - 1], dth[i - 1])
            right, dright = (-1.0, 0.0) if i == n - 1 else (th[i], dth[i])
            w = 0.5 * (left - right)
            dw = 0.5 * (dleft - dright)
            ph = om * (t - ti)
            xi = a * math.sin(ph)
            x += w * xi
            u += dw * xi + w * a * om * math.cos(ph)
        return x, u

    def _raw(self, t):
        w, dw = self.weights(t)
        ph = self.omega[:, None] * (t[None, :] - self.t_start[:, None])
        xi = self.amplitude[:, None] * np.sin(ph)
        ui = (self.amplitude * self.omega)[:, None] * np.cos(ph)
        x = np.sum(w * xi, axis=0)
        u = np.sum(dw * xi + w * ui, axis=0)
        return x, u

    def describe(self):
        segs = ", ".join(
            f"[t>={t:g} s: A={a:g} m, omega={o:g} rad/s]"
            for t, a, o in zip(self.t_start, self.amplitude, self.omega)
        )
        return f"segmented piston motion (Eq. 16, tanh blend at segment boundaries), {len(self.t_start)} segment(s) {segs}, {_ramp_text(self.ramp_time)}"
