r"""Laminar viscosity, the paper's Eq. 6 (Monaghan 1992; 8 = 2 (d + 2) in 2D), nu_a = nu_b = nu:

.. math:: \left(\frac{d\mathbf u_a}{dt}\right)_\nu = \sum_b m_b\, \frac{16 \nu}{\rho_a + \rho_b}
          \frac{\mathbf u_{ab}\cdot\mathbf x_{ab}}{x_{ab}^2 + 0.01 h^2} \nabla_a W_{ab}

At a wall the velocity difference is the wall model's (``sph.wall_models``): the wall's own
(dynamic), the mirrored no-slip one (Adami), or none (free slip).
"""
from typing import NamedTuple

from numba.extending import overload

from sphwave_cli.sph.terms import along, instance_of, pair_force


class Laminar(NamedTuple):
    nu16: float  # 16 nu, m^2/s


def laminar(nu: float) -> Laminar:
    return Laminar(16.0 * nu)


@overload(pair_force, inline="always")
def _laminar(term, p):
    if instance_of(term, Laminar):
        def impl(term, p):
            return along(term.nu16 / (p.rho_a + p.rho_b) * (p.du_v * p.dx + p.dv_v * p.dy)
                         * p.inv_r2_eta2 * p.f, p)
        return impl
