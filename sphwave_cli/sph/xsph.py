r"""XSPH, the paper's Eq. 13 (Monaghan 1989): particles move with a velocity nudged toward
their fluid neighbours' mean, :math:`\delta\mathbf u_a = -\epsilon \sum_b V_b\, \mathbf u_{ab} W_{ab}`
(fluid pairs only)."""
from typing import NamedTuple

from numba.extending import overload

from sphwave_cli.sph.kernels import shape_w
from sphwave_cli.sph.terms import Off, instance_of


class XSPH(NamedTuple):
    eps: float


def xsph_weight(term, p):
    """eps W_ab: a's correction gains -V_b u_ab times it, b's +V_a u_ab (0 when off)."""
    raise NotImplementedError


@overload(xsph_weight, inline="always")
def _xsph_weight(term, p):
    if instance_of(term, Off):
        return lambda term, p: 0.0
    if instance_of(term, XSPH):
        return lambda term, p: term.eps * p.nw * shape_w(p.kernel, p.q)
