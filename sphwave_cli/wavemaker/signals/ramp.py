"""The smooth start-up ramp shared by all paddle signals (quintic smoothstep, C2).

Part of ``sphwave_cli.wavemaker.signals`` (conventions and references in its docstring).
"""
from __future__ import annotations


import numpy as np

from sphwave_cli.wavemaker.theory import (
    _as_time,
    _non_negative,
    _out,
)


def ramp(t, ramp_time):
    r"""Smooth start-up ramp ``r(t)`` and its derivative ``r'(t)``.

    Quintic smoothstep (C2):

    .. math::

        r(t) = \begin{cases}
            0 & t \le 0 \\
            10\tau^3 - 15\tau^4 + 6\tau^5,\ \tau = t/T_r & 0 < t < T_r \\
            1 & t \ge T_r
        \end{cases}, \qquad
        r'(t) = \frac{30\,\tau^2 (1-\tau)^2}{T_r}

    ``r``, ``r'`` and ``r''`` are continuous (``r'(0) = r''(0) = r'(T_r) =
    r''(T_r) = 0``), so a ramped paddle starts with zero position, velocity and
    acceleration: no impulsive pressure load on the first steps. (A half-cosine
    ramp would leave a jump in acceleration at both ends.) ``ramp_time = 0``
    means no ramp: ``r = 1``, ``r' = 0`` for every ``t``.

    Parameters
    ----------
    t : float or array_like
        Time (s) since the start of the signal.
    ramp_time : float
        Ramp duration ``T_r`` (s), >= 0.

    Returns
    -------
    (r, dr) : tuple of float or numpy.ndarray
        Ramp value and time derivative (1/s), same shape as ``t``.
    """
    ramp_time = _non_negative("ramp_time", ramp_time)
    ta, scalar = _as_time(t)
    if ramp_time == 0.0:
        r = np.ones_like(ta)
        dr = np.zeros_like(ta)
    else:
        tau = np.clip(ta / ramp_time, 0.0, 1.0)
        r = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
        dr = 30.0 * tau**2 * (1.0 - tau) ** 2 / ramp_time
    return _out(r, scalar), _out(dr, scalar)


def _ramp_scalar(s, ramp_time):
    """:func:`ramp` for one float ``s >= 0`` (no validation; same formula)."""
    if ramp_time == 0.0 or s >= ramp_time:
        return 1.0, 0.0
    tau = max(s / ramp_time, 0.0)
    return tau**3 * (10.0 - 15.0 * tau + 6.0 * tau * tau), 30.0 * tau * tau * (1.0 - tau) ** 2 / ramp_time


def _ramp_text(ramp_time):
    return "no ramp" if ramp_time == 0.0 else f"ramp {ramp_time:g} s"
