r"""Monaghan's repulsive wall force, the paper's Eq. 14, read as in Monaghan (1994) with dynamic
walls: only for x_ab < r0, where it pushes fluid away (the printed condition r0/x_ab <= 1 would
pull fluid onto the wall), on the fluid particle only:

.. math:: \mathbf f_a = D \left[\left(\frac{r_0}{x_{ab}}\right)^{12} -
          \left(\frac{r_0}{x_{ab}}\right)^4\right] \frac{\mathbf x_{ab}}{x_{ab}^2}
"""
from numba import njit


@njit(cache=True, inline="always")
def repulsive_force(r0_2, D, dx, dy, r2):
    """The acceleration of the fluid particle (x_ab = (dx, dy) from the wall particle, r0_2 =
    r0^2 in m^2, D in m^2/s^2)."""
    if r2 >= r0_2:
        return 0.0, 0.0
    s4 = r0_2 / r2
    s4 = s4 * s4
    coef = D * (s4 * s4 * s4 - s4) / r2
    return coef * dx, coef * dy
