r"""Monaghan's (2000) tensile correction (an option for the cubic spline): the pressure term
gains

.. math:: -\sum_b m_b (R_a + R_b) f_{ab}^4 \nabla_a W_{ab}, \quad f_{ab} = W(x_{ab}) / W(\Delta p),

with :math:`R_a = \epsilon |P_a| / \rho_a^2` (``solver.rates.pressure_terms``: eps = 0.2 at
negative pressure, 0.01 at positive, as SPHysics). A short-range repulsion: it stops the cubic
spline's pairing and clumping at negative pressure.
"""
from typing import NamedTuple

import numpy as np
from numba.extending import overload

from sphwave_cli.sph.kernels import shape_w
from sphwave_cli.sph.terms import along, instance_of, pair_force

# R_a = eps |P_a| / rho_a^2: eps at negative pressure (tensile instability) and at positive
# pressure (pairing), the values SPHysics uses.
TENSILE_EPS_NEGATIVE = 0.2
TENSILE_EPS_POSITIVE = 0.01


class Tensile(NamedTuple):
    r: np.ndarray  # R_a per particle
    dp: float  # the particle spacing Delta p, m


@overload(pair_force, inline="always")
def _tensile(term, p):
    if instance_of(term, Tensile):
        def impl(term, p):
            # loop-invariant at constant h: hoisted out of the pair loop by the compiler
            inv_w_dp = 1.0 / shape_w(p.kernel, term.dp / p.h)
            fab = shape_w(p.kernel, p.q) * inv_w_dp
            fab2 = fab * fab
            return along(-(term.r[p.i] + term.r[p.j]) * fab2 * fab2 * p.f, p)
        return impl
