r"""The pair loop's vocabulary: the pair it hands to every term, and the generic per-pair
functions each term type implements.

Every term of the momentum and continuity sums is a small immutable value (a ``NamedTuple``:
its coefficients, and the per-particle arrays it reads) in a module of its own under ``sph/``.
Numba types each class as its own tuple type, so the pair loop, written once as a sum of calls
to the functions below, is compiled once per combination of term types with each term's code
inlined. A term that is switched off is ``Off()``: every function below compiles it to a
constant zero (or ``False``), which LLVM folds away, so an off term costs nothing.

The generic functions, for the pair (a, b) with x_ab = x_a - x_b and grad_a W_ab = F x_ab:

* ``pair_force(term, p)``: the force per unit mass of the partner, (f_x, f_y): particle a
  gains m_b f, particle b loses m_a f (momentum is conserved pair by pair);
* ``is_on(term)``: False for ``Off``, True otherwise (a compile-time constant);

and the term-specific ones declared in each term's module (``xsph_weight``, the SPS velocity
gradient, ``pair_diffusion``). Adding a force term: one module with its type and its
overloads; one field in ``solver.rates.Terms``, its line in ``rates._force`` and its place among
``rates._rates_parallel``'s flat arguments (numba's parallel loops take no nested tuples); its
value in ``Simulation._pair_terms``; one schema key.
"""
from __future__ import annotations

from typing import NamedTuple

from numba import njit
from numba.extending import overload


class Off(NamedTuple):
    """A term that is switched off."""


class Pair(NamedTuple):
    """Everything the loop knows of one pair within the support, computed once for all terms."""

    kernel: object  # the sph.kernels value
    i: int  # particle a (always fluid)
    j: int  # particle b
    dx: float  # x_a - x_b
    dy: float
    r2: float  # |x_ab|^2
    q: float  # |x_ab| / h
    f: float  # F_ab = (dW/dr) / r, 1/m^4
    nw: float  # sigma / h^2: W_ab = nw shape_w(kernel, q)
    h: float  # h_ab
    inv_r2_eta2: float  # 1 / (|x_ab|^2 + 0.01 h^2)
    du: float  # u_a - u_b
    dv: float
    du_v: float  # the velocity difference the viscous terms see (walls: the wall model's)
    dv_v: float
    rho_a: float
    rho_b: float


def instance_of(term, cls) -> bool:
    """In an overload: is the numba type ``term`` that of a ``cls`` value?"""
    return getattr(term, "instance_class", None) is cls


def pair_force(term, p):
    """(f_x, f_y): the pair force on a per unit mass of b (see the module docstring)."""
    raise NotImplementedError(f"{type(term).__name__} has no pair force")


def is_on(term):
    """False for ``Off()``, True for any other term (a compile-time constant in jitted code)."""
    return not isinstance(term, Off)


@overload(pair_force, inline="always")
def _pair_force_off(term, p):
    if instance_of(term, Off):
        return lambda term, p: (0.0, 0.0)


@overload(is_on, inline="always")
def _is_on(term):
    if instance_of(term, Off):
        return lambda term: False
    return lambda term: True


@njit(cache=True, inline="always")
def along(coefficient, p):
    """A force along x_ab: (coefficient x_ab, coefficient y_ab)."""
    return coefficient * p.dx, coefficient * p.dy
