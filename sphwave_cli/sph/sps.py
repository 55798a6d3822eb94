r"""Sub-particle-scale (SPS) turbulence, the paper's Eq. 8-11 (Smagorinsky LES as SPHysics).

The force, Eq. 11: :math:`\sum_b m_b (\tau_a/\rho_a^2 + \tau_b/\rho_b^2)\cdot\nabla_a W_{ab}`.
It needs the stress of both particles of a pair: the pair loop accumulates the velocity
gradient :math:`\partial u_i/\partial x_j = -\sum_b V_b u_{ab,i} \partial_j W_{ab}` (the minus
sign printed in the paper's Eq. 10 belongs here), ``sps_stress`` turns it into the stress
(O(N)), and the next evaluation uses it, one step (~h/4c) late: the stress changes on flow time
scales, thousands of steps, and so SPS rides on the single pass over neighbours.

``SPS`` carries the stress it reads (s_ij = tau_ij / rho^2) and the gradient it fills.
"""
import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange
from numba.extending import overload

from sphwave_cli.particles import Kind
from sphwave_cli.sph.terms import instance_of, pair_force, Off


class SPS(NamedTuple):
    sxx: np.ndarray  # tau / rho^2 of the last evaluation
    sxy: np.ndarray
    syy: np.ndarray
    dudx: np.ndarray  # the velocity gradient this evaluation accumulates
    dudy: np.ndarray
    dvdx: np.ndarray
    dvdy: np.ndarray


@overload(pair_force, inline="always")
def _sps_force(term, p):
    if instance_of(term, SPS):
        def impl(term, p):
            t_xx = term.sxx[p.i] + term.sxx[p.j]
            t_xy = term.sxy[p.i] + term.sxy[p.j]
            t_yy = term.syy[p.i] + term.syy[p.j]
            return p.f * (t_xx * p.dx + t_xy * p.dy), p.f * (t_xy * p.dx + t_yy * p.dy)
        return impl


def gradient_pair(term, p, vol_a, vol_b):
    """Add b's share of the pair's velocity gradient to b (from b: -u_ba V_a x_ba F =
    -u_ab V_a x_ab F) and return a's four increments."""
    raise NotImplementedError


def gradient_one(term, p, vol_b):
    """a's four increments only (a fluid particle and a wall: the wall has no gradient)."""
    raise NotImplementedError


@overload(gradient_pair, inline="always")
def _gradient_pair(term, p, vol_a, vol_b):
    if instance_of(term, Off):
        return lambda term, p, vol_a, vol_b: (0.0, 0.0, 0.0, 0.0)
    if instance_of(term, SPS):
        def impl(term, p, vol_a, vol_b):
            fdu = p.f * p.du_v
            fdv = p.f * p.dv_v
            j = p.j
            term.dudx[j] -= vol_a * fdu * p.dx
            term.dudy[j] -= vol_a * fdu * p.dy
            term.dvdx[j] -= vol_a * fdv * p.dx
            term.dvdy[j] -= vol_a * fdv * p.dy
            return (-vol_b * fdu * p.dx, -vol_b * fdu * p.dy, -vol_b * fdv * p.dx,
                    -vol_b * fdv * p.dy)
        return impl


@overload(gradient_one, inline="always")
def _gradient_one(term, p, vol_b):
    if instance_of(term, Off):
        return lambda term, p, vol_b: (0.0, 0.0, 0.0, 0.0)
    if instance_of(term, SPS):
        def impl(term, p, vol_b):
            fdu = p.f * p.du_v
            fdv = p.f * p.dv_v
            return (-vol_b * fdu * p.dx, -vol_b * fdu * p.dy, -vol_b * fdv * p.dx,
                    -vol_b * fdv * p.dy)
        return impl


@njit(cache=True, parallel=True, error_model="numpy", fastmath=True)
def sps_stress(rho, kind, term, cs_delta2, ci_delta2, nu_turb):
    r"""The SPS stress from the velocity gradient the pair loop accumulated in ``term``: the
    strain rate S_ij = (du_i/dx_j + du_j/dx_i)/2, nu_t = (Cs Delta)^2 |S| with
    |S| = sqrt(2 S_ij S_ij), and tau/rho = 2 nu_t S - 2/3 k I with Yoshizawa's
    k = CI Delta^2 |S|^2 (SPHysics). Stores tau / rho^2 in the term's stress arrays and nu_t
    (for the viscous time-step limit); walls get 0."""
    # the body is a function of its own: numba loses writes made to a tuple's arrays directly
    # in (or inlined into) a parallel loop's body
    for i in prange(rho.shape[0]):
        _sps_particle(i, rho, kind, term, cs_delta2, ci_delta2, nu_turb)


@njit(cache=True, error_model="numpy", fastmath=True)
def _sps_particle(i, rho, kind, term, cs_delta2, ci_delta2, nu_turb):
    if kind[i] != Kind.FLUID:
        term.sxx[i] = 0.0
        term.sxy[i] = 0.0
        term.syy[i] = 0.0
        nu_turb[i] = 0.0
        return
    s_xx = term.dudx[i]
    s_yy = term.dvdy[i]
    s_xy = 0.5 * (term.dudy[i] + term.dvdx[i])
    s_abs = math.sqrt(2.0 * (s_xx * s_xx + s_yy * s_yy + 2.0 * s_xy * s_xy))
    nu_t = cs_delta2 * s_abs
    k23 = (2.0 / 3.0) * ci_delta2 * s_abs * s_abs
    inv_rho = 1.0 / rho[i]
    term.sxx[i] = (2.0 * nu_t * s_xx - k23) * inv_rho
    term.sxy[i] = (2.0 * nu_t * s_xy) * inv_rho
    term.syy[i] = (2.0 * nu_t * s_yy - k23) * inv_rho
    nu_turb[i] = nu_t


def zero_gradient(term, i):
    """Zero particle i's velocity gradient before its first pair (nothing when SPS is off)."""
    raise NotImplementedError


def add_gradient(term, i, g_xx, g_xy, g_yx, g_yy):
    """Add particle i's own sums to its velocity gradient (nothing when SPS is off)."""
    raise NotImplementedError


@overload(zero_gradient, inline="always")
def _zero_gradient(term, i):
    if instance_of(term, Off):
        return lambda term, i: None
    if instance_of(term, SPS):
        def impl(term, i):
            term.dudx[i] = 0.0
            term.dudy[i] = 0.0
            term.dvdx[i] = 0.0
            term.dvdy[i] = 0.0
        return impl


@overload(add_gradient, inline="always")
def _add_gradient(term, i, g_xx, g_xy, g_yx, g_yy):
    if instance_of(term, Off):
        return lambda term, i, g_xx, g_xy, g_yx, g_yy: None
    if instance_of(term, SPS):
        def impl(term, i, g_xx, g_xy, g_yx, g_yy):
            term.dudx[i] += g_xx
            term.dudy[i] += g_xy
            term.dvdx[i] += g_yx
            term.dvdy[i] += g_yy
        return impl
