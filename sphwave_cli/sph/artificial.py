r"""Monaghan's artificial viscosity (an option, not in the paper), for approaching pairs:

.. math:: \left(\frac{d\mathbf u_a}{dt}\right)_\Pi = -\sum_b m_b \Pi_{ab} \nabla_a W_{ab},\quad
          \Pi_{ab} = -\frac{\alpha c\, \mu_{ab}}{\bar\rho_{ab}},\quad
          \mu_{ab} = \frac{h\, \mathbf u_{ab}\cdot\mathbf x_{ab}}{x_{ab}^2 + 0.01 h^2}
          \ (\mathbf u_{ab}\cdot\mathbf x_{ab} < 0)
"""
from typing import NamedTuple

from numba.extending import overload

from sphwave_cli.sph.terms import along, instance_of, pair_force


class Artificial(NamedTuple):
    alpha_c: float  # alpha c, m/s


@overload(pair_force, inline="always")
def _artificial(term, p):
    if instance_of(term, Artificial):
        def impl(term, p):
            u_dot_x = p.du * p.dx + p.dv * p.dy
            if u_dot_x >= 0.0:
                return 0.0, 0.0
            mu = p.h * u_dot_x * p.inv_r2_eta2
            return along(term.alpha_c * mu / (0.5 * (p.rho_a + p.rho_b)) * p.f, p)
        return impl
