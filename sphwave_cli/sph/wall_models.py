r"""The wall models, as the pair loop sees a fluid particle a next to a wall or paddle particle b:

* ``DynamicWalls`` (the paper's; SPHysics): the wall particles carry their own density by
  continuity and their EOS pressure; the viscous terms see the wall's own velocity; the fluid
  feels the repulsive force of Eq. 14 (``sph.repulsive``).
* ``AdamiNoSlip`` / ``AdamiFreeSlip`` (Adami, Hu & Adams 2012; ``solver.walls``): the wall
  particles take their pressure and density from the fluid around them before the pair loop;
  no repulsive force; density diffusion across fluid-wall pairs too (the walls' densities
  mirror the fluid's: without them the truncated sum drains the density of the fluid along the
  wall). No slip: the viscous terms see the velocity mirrored through the wall,
  :math:`2\mathbf u_w - \tilde{\mathbf u}_w`, which the wall pass writes into ``u``, ``v``;
  free slip: no viscous terms between fluid and wall. Optionally the Eq. 14 force as a
  backstop (``boundary.repulsive``): r0_2 = D = 0 when it is off (its test then never passes).
"""
from typing import NamedTuple

import numpy as np
from numba.extending import overload

from sphwave_cli.sph.repulsive import repulsive_force
from sphwave_cli.sph.terms import instance_of


class DynamicWalls(NamedTuple):
    r0_2: float  # Eq. 14's r0^2, m^2
    D: float  # Eq. 14's D, m^2/s^2


def dynamic_walls(r0: float, D: float) -> DynamicWalls:
    return DynamicWalls(r0 * r0, D)


class AdamiNoSlip(NamedTuple):
    u: np.ndarray  # the velocity the viscous terms see for each wall particle
    v: np.ndarray
    r0_2: float = 0.0  # the Eq. 14 backstop's r0^2 (0: none)
    D: float = 0.0


class AdamiFreeSlip(NamedTuple):
    r0_2: float = 0.0
    D: float = 0.0


def wall_velocity_difference(walls, p_du, p_dv, vx_a, vy_a, j):
    """(du, dv) the viscous terms see between fluid a and wall b (``p_du``: u_a - u_b)."""
    raise NotImplementedError


def wall_force(walls, dx, dy, r2):
    """The model's own force on the fluid particle, per unit mass."""
    raise NotImplementedError


def extrapolated(walls):
    """True when the wall pass sets the walls' state from the fluid (Adami)."""
    raise NotImplementedError


def _adami(walls):
    return instance_of(walls, AdamiNoSlip) or instance_of(walls, AdamiFreeSlip)


@overload(wall_velocity_difference, inline="always")
def _velocity(walls, p_du, p_dv, vx_a, vy_a, j):
    if instance_of(walls, DynamicWalls):
        return lambda walls, p_du, p_dv, vx_a, vy_a, j: (p_du, p_dv)
    if instance_of(walls, AdamiNoSlip):
        return lambda walls, p_du, p_dv, vx_a, vy_a, j: (vx_a - walls.u[j], vy_a - walls.v[j])
    if instance_of(walls, AdamiFreeSlip):
        return lambda walls, p_du, p_dv, vx_a, vy_a, j: (0.0, 0.0)


@overload(wall_force, inline="always")
def _force(walls, dx, dy, r2):
    if instance_of(walls, DynamicWalls):
        return lambda walls, dx, dy, r2: repulsive_force(walls.r0_2, walls.D, dx, dy, r2)
    if _adami(walls):  # the backstop, when there is one
        return lambda walls, dx, dy, r2: repulsive_force(walls.r0_2, walls.D, dx, dy, r2)


@overload(extrapolated, inline="always")
def _extrapolated(walls):
    if instance_of(walls, DynamicWalls):
        return lambda walls: False
    if _adami(walls):
        return lambda walls: True


def mirrors_velocity(walls):
    """True when the wall pass writes the mirrored no-slip velocity (Adami, no slip)."""
    raise NotImplementedError


@overload(mirrors_velocity, inline="always")
def _mirrors(walls):
    if instance_of(walls, AdamiNoSlip):
        return lambda walls: True
    if instance_of(walls, DynamicWalls) or instance_of(walls, AdamiFreeSlip):
        return lambda walls: False


def store_wall_velocity(walls, w, u, v):
    """Write the velocity the viscous terms see for wall particle w (no slip only)."""
    raise NotImplementedError


@overload(store_wall_velocity, inline="always")
def _store(walls, w, u, v):
    if instance_of(walls, AdamiNoSlip):
        def impl(walls, w, u, v):
            walls.u[w] = u
            walls.v[w] = v
        return impl
    if instance_of(walls, DynamicWalls) or instance_of(walls, AdamiFreeSlip):
        return lambda walls, w, u, v: None
