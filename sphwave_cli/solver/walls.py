r"""Pressure-extrapolated walls: the generalised wall boundary of Adami, Hu & Adams (2012).

Each solid particle w (a wall, the paddle, any body) takes its pressure from the fluid around
it, so that the pressure gradient across the wall is the one the fluid's momentum equation
needs there (Adami et al. 2012, J. Comput. Phys. 231, Eq. 27):

.. math::
    p_w = \frac{\sum_f p_f W_{wf} + (\mathbf g - \mathbf a_w) \cdot \sum_f \rho_f\,
    \mathbf x_{wf} W_{wf}}{\sum_f W_{wf}}, \qquad \mathbf x_{wf} = \mathbf x_w - \mathbf x_f,

with :math:`\mathbf a_w` the wall particle's acceleration, that of its body's rigid motion
(zero for a fixed wall; ``solver.bodies``), and the
density from the inverse of Eq. 7, :math:`\rho_w = \rho_0 (1 + p_w / B)^{1/\gamma}`. In a
hydrostatic column :math:`p_f = \rho g (H - y_f)`, and the extrapolation gives
:math:`\rho g (H - y_w)` exactly, whatever the one-sided kernel sum. No slip: the viscous terms
see the wall with the velocity :math:`2 \mathbf u_w - \tilde{\mathbf u}_w`,
:math:`\tilde{\mathbf u}_w = \sum_f \mathbf u_f W_{wf} / \sum_f W_{wf}` (the fluid's velocity
mirrored through the wall; Adami et al. Eq. 22-23).

Why this wall model rather than mDBC (English et al. 2021): it needs no wall normals and no
ghost nodes, so the corners (the paddle on the floor, the toe of a beach where a sloping
polyline meets the floor) need no special treatment; the extrapolation is one gather pass over
the wall particles' fluid neighbours, O(N_wall) work a step.

The same gather gives dynamic walls (the paper's) their density by continuity,
:math:`d\rho_w/dt = \sum_f m_f\, \mathbf u_{wf}\cdot\nabla_w W_{wf}`: the pair loop
(``solver.rates``) writes only to fluid particles. Both visit fluid candidates only
(``sph.neighbours.BandGrid``), test r^2 against the support before any square root, and a wall
particle with no fluid in reach costs its stencil's range look-ups and nothing else.
"""
import math
from typing import NamedTuple

from numba import njit, prange

from sphwave_cli.sph.kernels import shape_f, shape_w
from sphwave_cli.sph.neighbours import cell_range
from sphwave_cli.sph.wall_models import extrapolated, mirrors_velocity, store_wall_velocity


class WallState(NamedTuple):
    """What the Adami extrapolation reads besides the particles, and the arrays it writes.
    (Flat: numba's parallel loops take no nested tuples. The frame's arrays are those of the
    ``solver.bodies.BodyFrame`` of the evaluation's instant.)"""

    body_of: object  # the body of each solid particle (BodyLayout.body_of)
    body_x: object  # each body's reference point now, and its rigid motion's rates
    body_y: object
    body_omega: object
    body_ax: object
    body_ay: object
    body_alpha: object
    pressure: object  # fluid: the EOS pressure (in); walls: the extrapolated one (out)
    pterm: object  # out for walls: P / rho^2
    gx: float
    gy: float
    rho0: float
    tait_b: float
    inv_gamma: float
    clamp: bool  # keep p_w >= 0 (walls never pull the fluid in)


# No fastmath here (unlike the pair loop): with it, the code numba compiles afresh and the code
# it loads from its cache sum a wall particle's neighbours with different fused operations, so
# a run that compiled and a run that read the cache differed in the last bits, and a resumed run
# was not bit for bit the one it continued (measured on the coarse dam break, wave model: 4e-12
# of the wall pressure at the first step). Nor is it faster: it vectorises the neighbour sums
# with gathers, 350-470 us a pass against 270 without (the regular wave, one thread).
@njit(cache=True, parallel=True, error_model="numpy")
def wall_pass(kernel, particles, grid, walls, state, drho):
    """For every solid particle: with Adami walls, pressure, density, P/rho^2 and
    volume from its fluid neighbours (the particle arrays are overwritten for the solids only)
    and, for no slip, the mirrored velocity into the wall model's arrays; with dynamic walls,
    its continuity rate into ``drho``."""
    # Wall particles are dealt to the threads in turn: only those near fluid have work, and
    # they lie together (the floor under the water, not the wall above it), so equal blocks
    # would not be equal work. Each is independent: the result does not depend on the dealing.
    # A lane's work is a function of its own: numba loses writes made to a tuple's arrays
    # directly in (or inlined into) a parallel loop's body.
    lanes = grid.threads
    for lane in prange(lanes):
        _wall_lane(lane, lanes, kernel, particles, grid, walls, state, drho)


@njit(cache=True, error_model="numpy")
def _wall_lane(lane, lanes, kernel, particles, grid, walls, state, drho):
    """The wall particles lane, lane + lanes, ... of the solid cell list."""
    # One call a lane and the particle's body inlined into it: a call per particle passes the
    # particle, grid and state tuples every time, and LLVM inlines it or not by its size (the
    # body frame's reads tipped it over: 600 us a pass of the regular wave against 270 inlined).
    for s in range(lane, particles.x.shape[0] - grid.n_fluid, lanes):
        _wall_particle(grid.n_fluid + s, s, kernel, particles, grid, walls, state, drho)


@njit(cache=True, error_model="numpy", inline="always")
def _wall_particle(w, s, kernel, particles, grid, walls, state, drho):
    """Wall particle w (solid cell list entry s): see ``wall_pass``."""
    P = particles
    x, y, vx, vy, rho, h = P.x, P.y, P.vx, P.vy, P.rho, P.h
    f_start, f_index = grid.fluid_start, grid.fluid_index
    n_a, n_b, reach = grid.n_a, grid.n_b, grid.reach
    sigma = kernel.sigma
    c = grid.solid_cell[s]
    ca, cb = c // n_b, c % n_b
    a_lo, a_hi = cell_range(ca, n_a, reach)
    b_lo, b_hi = cell_range(cb, n_b, reach)
    xw, yw = x[w], y[w]
    # every fluid particle has the same h: the pair's kernel factors are this particle's
    hwf = 0.5 * (h[w] + P.h_fluid)
    inv_h = 1.0 / hwf
    cut2 = (kernel.support * hwf) ** 2
    norm_w = sigma * inv_h * inv_h
    norm_f = norm_w * inv_h * inv_h
    sum_w = 0.0
    sum_pw = 0.0
    sum_rx = 0.0
    sum_ry = 0.0
    sum_u = 0.0
    sum_v = 0.0
    d_rho = 0.0
    for oa in range(a_lo, a_hi):
        for k in range(f_start[oa * n_b + b_lo], f_start[oa * n_b + b_hi]):
            f = f_index[k]
            dx = xw - x[f]
            dy = yw - y[f]
            r2 = dx * dx + dy * dy
            if r2 >= cut2:
                continue
            q = math.sqrt(r2) * inv_h
            if extrapolated(walls):
                wgt = norm_w * shape_w(kernel, q)
                sum_w += wgt
                sum_pw += state.pressure[f] * wgt
                rw = rho[f] * wgt
                sum_rx += rw * dx
                sum_ry += rw * dy
                if mirrors_velocity(walls):
                    sum_u += vx[f] * wgt
                    sum_v += vy[f] * wgt
            else:
                grad = norm_f * shape_f(kernel, q)
                d_rho += P.mass[f] * ((vx[w] - vx[f]) * dx + (vy[w] - vy[f]) * dy) * grad
    if extrapolated(walls):
        # the wall particle's acceleration in its body's rigid motion: A + alpha z x r - omega^2 r
        b = state.body_of[s]
        rx, ry = xw - state.body_x[b], yw - state.body_y[b]
        om2 = state.body_omega[b] * state.body_omega[b]
        ax_w = state.body_ax[b] - state.body_alpha[b] * ry - om2 * rx
        ay_w = state.body_ay[b] + state.body_alpha[b] * rx - om2 * ry
        p = 0.0
        if sum_w > 0.0:
            p = (sum_pw + (state.gx - ax_w) * sum_rx + (state.gy - ay_w) * sum_ry) / sum_w
        if state.clamp and p < 0.0:
            p = 0.0
        r_w = state.rho0 * (1.0 + p / state.tait_b) ** state.inv_gamma
        rho[w] = r_w
        state.pressure[w] = p
        state.pterm[w] = p / (r_w * r_w)
        P.vol[w] = P.mass[w] / r_w
        if sum_w > 0.0:
            store_wall_velocity(walls, w, 2.0 * vx[w] - sum_u / sum_w, 2.0 * vy[w] - sum_v / sum_w)
        else:
            store_wall_velocity(walls, w, vx[w], vy[w])
    else:
        drho[w] = d_rho
