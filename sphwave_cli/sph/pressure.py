r"""The symmetric pressure gradient, the paper's Eq. 5:

.. math:: \left(\frac{d\mathbf u_a}{dt}\right)_P = -\sum_b m_b \left(\frac{P_a}{\rho_a^2} +
          \frac{P_b}{\rho_b^2}\right) \nabla_a W_{ab}

``pterm`` holds P / rho^2 of every particle (``solver.rates.pressure_terms``; walls: their own
EOS pressure, or the Adami extrapolation).
"""
from typing import NamedTuple

import numpy as np
from numba.extending import overload

from sphwave_cli.sph.terms import along, instance_of, pair_force


class Pressure(NamedTuple):
    pterm: np.ndarray  # P / rho^2, m^5 / (kg s^2)


@overload(pair_force, inline="always")
def _pressure(term, p):
    if instance_of(term, Pressure):
        def impl(term, p):
            return along(-(term.pterm[p.i] + term.pterm[p.j]) * p.f, p)
        return impl
