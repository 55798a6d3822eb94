r"""Tait equation of state (Batchelor 1967; the paper's Eq. 7) and its inverse (Eq. 15).

.. math:: P = \frac{\rho_0 c^2}{\gamma} \left[ \left(\frac{\rho}{\rho_0}\right)^\gamma - 1 \right]

``gamma_int`` > 0 selects an exact power by repeated multiplication (gamma = 7: four multiplies
instead of a ``pow`` per particle per step); 0 means use the general power.
"""
import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def tait_pressure(rho, rho0, b, gamma, gamma_int):
    """P(rho) with b = rho0 c^2 / gamma; Pa."""
    ratio = rho / rho0
    if gamma_int == 7:
        r2 = ratio * ratio
        power = r2 * r2 * r2 * ratio
    elif gamma_int > 0:
        power = 1.0
        for _ in range(gamma_int):
            power *= ratio
    else:
        power = ratio ** gamma
    return b * (power - 1.0)


def tait_pressure_array(rho, rho0, b, gamma):
    """P of every density of an array (numpy: output and set-up, not the time loop)."""
    return b * ((np.asarray(rho, float) / rho0) ** gamma - 1.0)


def tait_density(pressure, rho0, c, gamma):
    """rho(P), the inverse of ``tait_pressure`` (numpy, used at set-up)."""
    return rho0 * (1.0 + gamma * np.asarray(pressure, float) / (rho0 * c * c)) ** (1.0 / gamma)


def integer_gamma(gamma: float) -> int:
    """The exponent as an int when it is a whole number (fast path), else 0."""
    return int(gamma) if float(gamma).is_integer() and 1 <= gamma <= 16 else 0
