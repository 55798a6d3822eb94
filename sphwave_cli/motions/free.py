r"""``motion = { kind = "free", ... }``: a body moved by the fluid (surge, heave, roll).

Newton's laws for a rigid body in the plane, per metre of breadth:

.. math::
    m \dot{\mathbf U} = \mathbf F_{fluid} + m \mathbf g + \mathbf F_{spring} + \mathbf F_{contact}
                        + \mathbf F_{const}, \qquad
    I \dot\omega = M_{fluid} + M_{spring} + M_{contact} + M_{g},

with the fluid's load the reaction of the pair forces on the body's particles (method (a) of
``output.forces``: its exact opposite is what the fluid gains from the body, so momentum is
conserved between them, as DualSPHysics and PySPH couple a floating body). m comes from the
body's density and area, or is given; its centre of mass and moment of inertia come from its
shape, uniformly dense (``case.derived.body_shape``), never from a particle sum that depends on
dx (DualSPHysics #72 and #236 in ``bodies-notes.md``).

* **Degrees of freedom**: any of surge, heave and roll may be fixed. A body that translates
  turns about its centre of mass (its reference point); a body free to roll alone turns about
  its reference point (a hinge), with I taken there (parallel axes) and the weight's moment.
* **Spring** (a simple mooring): a linear spring and dashpot from an anchor to a point of the
  body, ``F = k (L - L0) e - c (v_P . e) e``, e the unit vector from the point to the anchor.
* **Contact**: a penalty normal force, spring and dashpot, on each vertex of the body's outline
  that passes a fixed wall's face (the tank's faces, the wall polylines, fixed bodies). Why
  this: it needs nothing but the outline and the faces, which the run has, it acts only past
  the face (the fluid between body and wall is untouched until they touch), and it can hold a
  body at rest (a box on the bed rests on its two lower corners). The stiffness makes the body's
  dry weight sink ``CONTACT_PENETRATION`` dx into the face, with the dashpot at critical
  damping: the contact period is then ~2 pi sqrt(0.02 dx / g), over a hundred time steps. No
  friction: a body on the bed is held sideways by the fluid alone.

The stages of the step are the fluid's (``solver.bodies``): predicted with the rates of the
last evaluation (PEC) or of the step's start (symplectic), corrected with those at the
middle; Verlet's leapfrog with its Euler restarts.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np
from numba import njit

from sphwave_cli.motions.base import Motion
from sphwave_cli.spec import spec
from sphwave_cli.units import STANDARD_GRAVITY

DOFS = ("surge", "heave", "roll")
CONTACT_PENETRATION = 0.02  # of dx: how far the dry weight presses a body into a face
CONTACT_DAMPING = 1.0  # of the critical damping of the contact spring
CONTACT_REACH = 3.0  # in dx: a vertex further behind a face than this is not touching it


@dataclass(frozen=True)
class Spring:
    anchor: list[float] = spec(doc="fixed end of the spring [x, y]", unit="m", required=True,
                               length=2)
    stiffness: float = spec(doc="spring constant per metre of breadth", unit="N/m/m",
                            required=True, ge=0.0)
    damping: float = spec(0.0, "dashpot constant along the spring, per metre of breadth",
                          "N s/m/m", ge=0.0)
    rest_length: float = spec(0.0, "length at which the spring pulls nothing", "m", ge=0.0)
    attach: Optional[list[float]] = spec(None, "point of the body the spring holds, at rest; "
                                         "default its reference point", "m", length=2)


@dataclass(frozen=True)
class Params:
    kind: str = spec("free", "moved by the fluid (surge, heave, roll)", choices=("free",))
    density: Optional[float] = spec(None, "the body's density (mass = density x area); give "
                                    "this or mass", "kg/m^3", gt=0.0)
    mass: Optional[float] = spec(None, "the body's mass per metre of breadth", "kg/m", gt=0.0)
    dofs: list[str] = spec(doc="the free degrees of freedom (the others are fixed)",
                           factory=lambda: list(DOFS), choices=DOFS)
    velocity: list[float] = spec(doc="velocity of the reference point at the start", unit="m/s",
                                 factory=lambda: [0.0, 0.0], length=2)
    angular_velocity: float = spec(0.0, "angular velocity at the start (counter-clockwise)",
                                   "rad/s")
    angle: float = spec(0.0, "angle the body starts at, turned about its reference point from "
                        "its outline in the case (counter-clockwise)", "degrees", ge=-180.0,
                        le=180.0)
    force: list[float] = spec(doc="a constant external force on the reference point", unit="N/m",
                              factory=lambda: [0.0, 0.0], length=2)
    spring: Optional[Spring] = spec(None, "a linear spring and dashpot to an anchor (a mooring)")


class Free(Motion):
    """A free body's dynamics: mass, inertia, constraints and external loads (module
    docstring). It is stepped by the solver (``solver.bodies``), not prescribed: ``state`` is
    only its rest."""

    moves = True
    free = True

    def __init__(self, params: Params, mass, inertia, centre, reference, outline, gravity, dx):
        self.params = params
        self.mass = float(mass)
        self.inertia = float(inertia)  # about the reference point
        self.free_dofs = tuple(d in params.dofs for d in DOFS)
        self.gravity = tuple(float(v) for v in gravity)
        self.centre_rel = np.asarray(centre, float) - np.asarray(reference, float)  # at rest
        self.outline_rel = np.asarray(outline, float) - np.asarray(reference, float)
        self.outline_radius = float(np.hypot(self.outline_rel[:, 0], self.outline_rel[:, 1]).max())
        g = math.hypot(*self.gravity) or STANDARD_GRAVITY
        # two vertices carry the dry weight at CONTACT_PENETRATION dx each
        self.contact_k = 0.5 * self.mass * g / (CONTACT_PENETRATION * dx)
        self.contact_c = 2.0 * CONTACT_DAMPING * math.sqrt(self.contact_k * 0.5 * self.mass)
        self.contact_reach = CONTACT_REACH * dx
        spring = params.spring
        self.spring_rel = None
        if spring is not None:
            attach = spring.attach if spring.attach is not None else reference
            self.spring_rel = np.asarray(attach, float) - np.asarray(reference, float)

    def state(self, t):
        from sphwave_cli.motions.base import REST

        return REST

    def initial(self):
        """(u, v, omega, angle) at the start."""
        u, v = self.params.velocity
        return (u if self.free_dofs[0] else 0.0, v if self.free_dofs[1] else 0.0,
                self.params.angular_velocity if self.free_dofs[2] else 0.0,
                math.radians(self.params.angle))

    def travel(self, t_end):
        return ((0.0, 0.0),) * 3

    def max_speed(self, t_end, radius):
        u, v, omega, _ = self.initial()
        return math.hypot(u, v) + abs(omega) * radius

    def describe(self):
        p = self.params
        free = ", ".join(p.dofs) or "none"
        extra = ""
        if p.spring is not None:
            extra += f", moored to {p.spring.anchor} (k = {p.spring.stiffness:g} N/m/m)"
        return f"free ({free}), mass {self.mass:.4g} kg/m, inertia {self.inertia:.4g} kg m{extra}"

    # ------------------------------------------------------------------ the dynamics
    def packed(self) -> np.ndarray:
        """Mass, inertia, loads, constraints, spring and contact as the compiled dynamics read
        them (``free_accelerations``; the ``P_*`` indices)."""
        p = np.zeros(P_SIZE)
        p[P_MASS], p[P_INERTIA] = self.mass, self.inertia
        p[P_GX], p[P_GY] = self.gravity
        p[P_FX], p[P_FY] = self.params.force
        p[P_SURGE:P_ROLL + 1] = self.free_dofs
        p[P_CX], p[P_CY] = self.centre_rel
        sp = self.params.spring
        if sp is not None:
            p[P_SPRING] = 1.0
            p[P_ANCHOR_X], p[P_ANCHOR_Y] = sp.anchor
            p[P_STIFFNESS], p[P_DAMPING], p[P_REST_LENGTH] = sp.stiffness, sp.damping, sp.rest_length
            p[P_ATTACH_X], p[P_ATTACH_Y] = self.spring_rel
        p[P_CONTACT_K], p[P_CONTACT_C] = self.contact_k, self.contact_c
        p[P_REACH], p[P_RADIUS] = self.contact_reach, self.outline_radius
        return p


# The packed parameters of a free body (``Free.packed``), by index.
(P_MASS, P_INERTIA, P_GX, P_GY, P_FX, P_FY, P_SURGE, P_HEAVE, P_ROLL, P_CX, P_CY, P_SPRING,
 P_ANCHOR_X, P_ANCHOR_Y, P_STIFFNESS, P_DAMPING, P_REST_LENGTH, P_ATTACH_X, P_ATTACH_Y,
 P_CONTACT_K, P_CONTACT_C, P_REACH, P_RADIUS, P_SIZE) = range(24)


def face_table(faces) -> np.ndarray:
    """The fixed walls' face segments ((k, 2, 2), fluid on their left) as rows of (start x,
    start y, unit tangent x, y, normal into the fluid x, y, length) for ``free_accelerations``."""
    faces = np.asarray(faces, float).reshape(-1, 2, 2)
    a, b = faces[:, 0], faces[:, 1]
    seg = b - a
    length = np.hypot(seg[:, 0], seg[:, 1])
    t = seg / length[:, None] if len(faces) else seg
    return np.ascontiguousarray(np.column_stack([a, t, -t[:, 1], t[:, 0], length]))


@njit(cache=True)
def free_accelerations(p, outline, faces, x, y, angle, u, v, omega, fx, fy, mz, external):
    """(ax, ay, alpha) of a free body (its packed parameters ``p``, outline relative to its
    reference point at rest) in the state (x, y, angle, u, v, omega) of its reference point,
    the fluid's load (fx, fy, mz about the reference point) of that state; the spring's and the
    contact's (Fx, Fy, Mz) go to external[0] and external[1]. Compiled: it runs at every stage
    of every step, where Python's cost per call was a percent of a small scene's step."""
    m = p[P_MASS]
    gx, gy = p[P_GX], p[P_GY]
    total_x = fx + m * gx + p[P_FX]
    total_y = fy + m * gy + p[P_FY]
    cos_a, sin_a = math.cos(angle), math.sin(angle)
    # the weight's moment when the body turns about a hinge away from its centre of mass
    c_x = cos_a * p[P_CX] - sin_a * p[P_CY]
    c_y = sin_a * p[P_CX] + cos_a * p[P_CY]
    moment = mz + (c_x * m * gy - c_y * m * gx)
    external[:, :] = 0.0
    if p[P_SPRING] != 0.0:
        # F = k (L - L0) e - c (v_P . e) e, e the unit vector from the point to the anchor
        rx = cos_a * p[P_ATTACH_X] - sin_a * p[P_ATTACH_Y]
        ry = sin_a * p[P_ATTACH_X] + cos_a * p[P_ATTACH_Y]
        dx, dy = p[P_ANCHOR_X] - (x + rx), p[P_ANCHOR_Y] - (y + ry)
        length = math.hypot(dx, dy)
        if length > 0.0:
            ex, ey = dx / length, dy / length
            vpx, vpy = u - omega * ry, v + omega * rx
            pull = p[P_STIFFNESS] * (length - p[P_REST_LENGTH]) - p[P_DAMPING] * (vpx * ex + vpy * ey)
            external[0, 0], external[0, 1] = pull * ex, pull * ey
            external[0, 2] = rx * external[0, 1] - ry * external[0, 0]
    _contact(p, outline, faces, x, y, cos_a, sin_a, u, v, omega, external)
    total_x += external[0, 0] + external[1, 0]
    total_y += external[0, 1] + external[1, 1]
    moment += external[0, 2] + external[1, 2]
    ax = total_x / m if p[P_SURGE] != 0.0 else 0.0
    ay = total_y / m if p[P_HEAVE] != 0.0 else 0.0
    alpha = moment / p[P_INERTIA] if p[P_ROLL] != 0.0 else 0.0
    return ax, ay, alpha


@njit(cache=True)
def _contact(p, outline, faces, x, y, cos_a, sin_a, u, v, omega, external):
    """The penalty contact of the outline's vertices with the faces, summed into external[1]
    (the reference point at (x, y))."""
    # Most steps touch nothing: no vertex is farther than the outline's radius from the
    # reference point, so none is behind a face whose line that point is farther in front of
    # (the margin covers the rounding of the test, not of the contact's gap).
    clear = p[P_RADIUS] * (1.0 + 1e-9) + 1e-12
    near = False
    for j in range(faces.shape[0]):
        if (x - faces[j, 0]) * faces[j, 4] + (y - faces[j, 1]) * faces[j, 5] <= clear:
            near = True
            break
    if not near:
        return
    k_c, c_c, reach = p[P_CONTACT_K], p[P_CONTACT_C], p[P_REACH]
    for k in range(outline.shape[0]):
        rx = cos_a * outline[k, 0] - sin_a * outline[k, 1]
        ry = sin_a * outline[k, 0] + cos_a * outline[k, 1]
        vx, vy = u - omega * ry, v + omega * rx
        for j in range(faces.shape[0]):
            relx, rely = x + rx - faces[j, 0], y + ry - faces[j, 1]
            along = relx * faces[j, 2] + rely * faces[j, 3]
            gap = relx * faces[j, 4] + rely * faces[j, 5]
            if gap < 0.0 and gap > -reach and along >= 0.0 and along <= faces[j, 6]:
                nx, ny = faces[j, 4], faces[j, 5]
                vn = vx * nx + vy * ny
                push = -k_c * gap - (c_c * vn if vn < 0.0 else 0.0)
                f_x, f_y = push * nx, push * ny
                external[1, 0] += f_x
                external[1, 1] += f_y
                external[1, 2] += rx * f_y - ry * f_x


def build(params: Params, case_dir=None):
    raise TypeError("a free body is built with its shape (setup.bodies.free_motion)")
