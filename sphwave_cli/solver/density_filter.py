r"""Shepard density re-initialisation (beyond the paper; SPHysics' zeroth-order filter).

Every N steps each fluid particle's density is replaced by the Shepard-normalised kernel sum

.. math::
    \rho_a \leftarrow \frac{\sum_b m_b W_{ab}}{\sum_b (m_b / \rho_b) W_{ab}},

over all its neighbours (fluid, walls, paddle: the same particles the continuity sums see),
itself included. The sum is a kernel-weighted average of the neighbours' densities, so a
uniform density is kept exactly, the hydrostatic gradient is kept to O(h^2), and the
particle-scale oscillations the undamped scheme grows from step to step are averaged away.
The normalisation makes it exact near the free surface and the walls too, where the kernel is
truncated. Wall and paddle densities are left to the continuity equation.

Why it is needed: the paper's scheme has nothing that damps acoustic noise, and at the Eq. 12
time step that noise grows by a little every step (``docs/physics.md``): still water at
dx = 1/40 reached spurious speeds of 1.5 sqrt(g H) after 10 s. SPHysics, the code of the
paper's lineage, offers this filter every ~30 steps for the same reason.
"""
import math

from numba import njit, prange

from sphwave_cli.sph.kernels import kernel_w

FLUID = 0


@njit(cache=True, parallel=True)
def shepard_filter(x, y, rho, mass, h, kind, cell, start, index, ncx, ncy, reach, rho_out):
    """rho_out = the Shepard-filtered density of the fluid; other particles copy ``rho``.
    The cell list must be current for (x, y)."""
    for a in prange(x.shape[0]):
        if kind[a] != FLUID:
            rho_out[a] = rho[a]
            continue
        ca = cell[a]
        cx, cy = ca % ncx, ca // ncx
        num = 0.0
        den = 0.0
        for oy in range(max(cy - reach, 0), min(cy + reach + 1, ncy)):
            for ox in range(max(cx - reach, 0), min(cx + reach + 1, ncx)):
                c = oy * ncx + ox
                for k in range(start[c], start[c + 1]):
                    b = index[k]
                    hab = 0.5 * (h[a] + h[b])
                    r = math.sqrt((x[a] - x[b]) ** 2 + (y[a] - y[b]) ** 2)
                    if r < 2.0 * hab:
                        w = mass[b] * kernel_w(r, hab)
                        num += w
                        den += w / rho[b]
        rho_out[a] = num / den  # den > 0: the particle itself is in the sum
