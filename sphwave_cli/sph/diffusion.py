r"""Density diffusion (delta-SPH), beyond the paper: two forms, each its own value type.

For fluid particles a, b (x_ab = x_a - x_b, grad_a W_ab = F_ab x_ab, V_b = m_b / rho_b):

.. math::
    \left(\frac{d\rho_a}{dt}\right)_{diff} = \delta h c \sum_b V_b\, \psi_{ab}\,
    \frac{-\mathbf x_{ab}\cdot\nabla_a W_{ab}}{x_{ab}^2 + 0.01 h^2}

* **Molteni & Colagrossi (2009)**: :math:`\psi_{ab} = 2 (\rho_b - \rho_a)`. In still water it
  acts on the hydrostatic density gradient itself and, where the kernel is truncated (the
  free surface, the walls), drives a spurious flow.
* **Fourtakas et al. (2019)**: :math:`\psi_{ab} = 2 [(\rho_b - \rho_a) - \rho^H_{ba}]` with
  the hydrostatic part taken out. Their :math:`\rho^H_{ba} = \rho_0 [(1 + \rho_0 g z_{ab} /
  C_B)^{1/\gamma} - 1]` is used at first order in :math:`\rho_0 g z_{ab} / C_B` (at most
  ~1e-3 across a kernel support: the second-order term is below 1e-6 relative),
  :math:`\rho^H_{ba} = (\rho_0 / c^2)\, \mathbf g \cdot (\mathbf x_b - \mathbf x_a)`, which is
  exactly antisymmetric in a and b, so the diffusion still conserves mass.

``pair_diffusion(form, ...)`` is inlined into the pair loop per form (numba types each form's
tuple as its own type): no branch per pair, no copy of the loop.
"""
from typing import NamedTuple

from numba import njit
from numba.extending import overload

from sphwave_cli.sph.terms import Off, instance_of


class MolteniColagrossi(NamedTuple):
    delta_hc: float  # delta h c, m^2/s


class Fourtakas(NamedTuple):
    delta_hc: float
    gx_c2: float  # rho0 g_x / c^2, kg/m^4
    gy_c2: float


def diffusion_form(name: str, delta_hc: float, rho0: float, c: float, gravity):
    """The form of ``physics.density_diffusion_form`` with its constants."""
    if name == "fourtakas":
        return Fourtakas(delta_hc, rho0 * gravity[0] / (c * c), rho0 * gravity[1] / (c * c))
    return MolteniColagrossi(delta_hc)


@njit(cache=True, inline="always")
def _molteni(form, rho_a, rho_b, dx, dy):
    return form.delta_hc * 2.0 * (rho_b - rho_a)


@njit(cache=True, inline="always")
def _fourtakas(form, rho_a, rho_b, dx, dy):
    hydrostatic = -(form.gx_c2 * dx + form.gy_c2 * dy)  # rho^H_b - rho^H_a
    return form.delta_hc * 2.0 * ((rho_b - rho_a) - hydrostatic)


_FORMS = {MolteniColagrossi: _molteni, Fourtakas: _fourtakas}


def pair_diffusion(form, rho_a, rho_b, dx, dy):
    """delta h c psi_ab for the pair (dx, dy = x_a - x_b); inlined per form in jitted code."""
    return _FORMS[type(form)](form, rho_a, rho_b, dx, dy)


@overload(pair_diffusion, inline="always")
def _pair_diffusion_jit(form, rho_a, rho_b, dx, dy):
    if instance_of(form, Off):
        return lambda form, rho_a, rho_b, dx, dy: 0.0
    psi = _FORMS.get(getattr(form, "instance_class", None))
    if psi is None:
        return None

    def impl(form, rho_a, rho_b, dx, dy):
        return psi(form, rho_a, rho_b, dx, dy)
    return impl
