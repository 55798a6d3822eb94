r"""The bodies as the solver holds them: each a contiguous range of the solid particles, its
rigid state at every stage, the particles placed from it.

The solver keeps the fluid first and the solids after it, each body's particles together in
the order of ``Scene.parts`` (a re-sort permutes the fluid only, so the ranges never change).
``BodyLayout`` is what the kernels read of that: each body's range, each solid particle's body
and its position relative to its body's reference point at rest. A ``BodyFrame`` is the rigid
state of every body at one instant (the reference point's position, the angle from rest, their
rates and accelerations, as arrays over the bodies): ``Bodies.frame_at`` makes it for a stage
of the step from each body's motion, ``place_bodies`` puts the moving bodies' particles where
it says (``motions.base``: x_k = R + Q(theta) r_k, u_k = U + omega z x (x_k - R)), and the
wall pass reads it for the wall's acceleration. A fixed body is never placed: its particles
keep their positions and zero velocity.

The paddle with active absorption is driven by velocity (``solver.absorption``): its frame
comes from the absorber, which adds its correction to the target motion.

A free body (``motions.free``) is stepped with the fluid's stages from the loads of the
evaluations: the midpoint schemes predict half a step with the accelerations of the step's
start (symplectic; PEC's first step) or of the last evaluation (PEC), evaluate there, and
correct the whole step from the middle's; Verlet takes the leapfrog from the step's start, with
its Euler restarts. Its particles are then placed from the state, as every moving body's.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from sphwave_cli.motions import RigidState
from sphwave_cli.motions.free import face_table, free_accelerations

# the BodyFrame fields, in order (checkpoint keys ``body_<field>``), and their rows
FRAME_FIELDS = ("x", "y", "angle", "u", "v", "omega", "ax", "ay", "alpha")
X, Y, ANGLE, U, V, OMEGA, AX, AY, ALPHA = range(len(FRAME_FIELDS))
# a free body's stages (``step_free``)
PREDICT_FRESH, PREDICT, LEAPFROG, LEAPFROG_EULER, CORRECT = range(5)


class BodyLayout(NamedTuple):
    """Where each body's particles are among the solids, and their positions in its frame."""

    first: np.ndarray  # int64 per body: its first solid (solid index, 0 = particle n_fluid)
    end: np.ndarray  # one past its last
    moving: np.ndarray  # int64: the bodies that move, in order
    body_of: np.ndarray  # int64 per solid particle
    local_x: np.ndarray  # per solid particle: rest position minus its body's reference point
    local_y: np.ndarray


class BodyFrame(NamedTuple):
    """The rigid state of every body at one instant (absolute position of the reference point,
    angle from rest, their rates and accelerations), arrays over the bodies: the rows of one
    (fields, bodies) array when made by ``new_frame`` (``rows``), which the compiled stages
    take whole."""

    x: np.ndarray
    y: np.ndarray
    angle: np.ndarray
    u: np.ndarray
    v: np.ndarray
    omega: np.ndarray
    ax: np.ndarray
    ay: np.ndarray
    alpha: np.ndarray

    def copy(self) -> "BodyFrame":
        return new_frame(self.rows.copy())

    @property
    def rows(self) -> np.ndarray:
        """The (fields, bodies) array whose rows the fields are (a frame from ``new_frame``)."""
        rows = self.x.base  # checked in part: this runs at every stage of every step
        if rows is None or rows.ndim != 2 or self.alpha.base is not rows:
            raise ValueError("this BodyFrame's fields are not the rows of one array (new_frame)")
        return rows


def new_frame(rows) -> BodyFrame:
    """A BodyFrame whose fields are the rows of ``rows`` ((fields, bodies), its own memory)."""
    rows = np.array(rows, dtype=np.float64, order="C")
    return BodyFrame(*rows)


@njit(cache=True)
def place_bodies(first, end, moving, local_x, local_y, frame, n_fluid, x, y, vx, vy):
    """Place every moving body's particles (``BodyLayout``'s arrays) from the frame's rows
    (``BodyFrame.rows``): x_k = R + Q(theta) r_k and u_k = U + omega z x (x_k - R). On one
    thread: a few nanoseconds a particle, less than waking the threads costs for a body of a
    few hundred, at every stage of every step. Plain arrays, not the layout's NamedTuple:
    numba's dispatch unboxed that tuple in 4 us a call, three times the placement of a
    336-particle box."""
    for m in range(moving.shape[0]):
        b = moving[m]
        c, s = math.cos(frame[ANGLE, b]), math.sin(frame[ANGLE, b])
        bx, by, bu, bv, bw = frame[X, b], frame[Y, b], frame[U, b], frame[V, b], frame[OMEGA, b]
        for k in range(first[b], end[b]):
            lx, ly = local_x[k], local_y[k]
            rx = c * lx - s * ly
            ry = s * lx + c * ly
            i = n_fluid + k
            x[i] = bx + rx
            y[i] = by + ry
            vx[i] = bu - bw * ry
            vy[i] = bv + bw * rx


@njit(cache=True)
def step_free(mode, b, dt, dt_prev, params, outline, faces, now, half, out, fluid, u_prev,
              external):
    """Free body b's state at one stage of the step, into ``out`` (frame rows, as ``now`` and
    ``half``), from the state ``now``, the fluid's load ``fluid`` (Fx, Fy, Mz) of the last
    evaluation and the body's dynamics (``motions.free.free_accelerations``; the spring's and
    contact's loads go to ``external``). ``mode``: PREDICT_FRESH / PREDICT, the midpoint
    schemes' half step with the accelerations of an evaluation at the step's start or those
    stored now; CORRECT, the whole step from the middle's (the 'half' stage's state and the
    loads evaluated there); LEAPFROG / LEAPFROG_EULER, Verlet's step from the step's start
    (``u_prev``, the body's velocity at n-1, and ``dt_prev`` the last step's dt; the Euler
    restart). Compiled with the placement's cost in mind: it runs at every stage."""
    p0, p1, p2 = now[X, b], now[Y, b], now[ANGLE, b]
    w0, w1, w2 = now[U, b], now[V, b], now[OMEGA, b]
    if mode == PREDICT_FRESH or mode == PREDICT:
        if mode == PREDICT_FRESH:
            a0, a1, a2 = free_accelerations(params, outline, faces, p0, p1, p2, w0, w1, w2,
                                            fluid[0], fluid[1], fluid[2], external)
        else:
            a0, a1, a2 = now[AX, b], now[AY, b], now[ALPHA, b]
        n0, n1, n2 = p0 + 0.5 * dt * w0, p1 + 0.5 * dt * w1, p2 + 0.5 * dt * w2
        v0, v1, v2 = w0 + 0.5 * dt * a0, w1 + 0.5 * dt * a1, w2 + 0.5 * dt * a2
    elif mode == LEAPFROG or mode == LEAPFROG_EULER:
        a0, a1, a2 = free_accelerations(params, outline, faces, p0, p1, p2, w0, w1, w2,
                                        fluid[0], fluid[1], fluid[2], external)
        n0 = p0 + dt * w0 + 0.5 * dt * dt * a0
        n1 = p1 + dt * w1 + 0.5 * dt * dt * a1
        n2 = p2 + dt * w2 + 0.5 * dt * dt * a2
        if mode == LEAPFROG_EULER:
            v0, v1, v2 = w0 + dt * a0, w1 + dt * a1, w2 + dt * a2
        else:
            # over the two steps it spans (the fluid's leapfrog takes 2 dt: the same while dt
            # holds, exact for a steady acceleration when it does not)
            v0 = u_prev[b, 0] + (dt_prev + dt) * a0
            v1 = u_prev[b, 1] + (dt_prev + dt) * a1
            v2 = u_prev[b, 2] + (dt_prev + dt) * a2
        u_prev[b, 0], u_prev[b, 1], u_prev[b, 2] = w0, w1, w2
    else:  # CORRECT
        a0, a1, a2 = free_accelerations(params, outline, faces, half[X, b], half[Y, b],
                                        half[ANGLE, b], half[U, b], half[V, b], half[OMEGA, b],
                                        fluid[0], fluid[1], fluid[2], external)
        v0, v1, v2 = w0 + dt * a0, w1 + dt * a1, w2 + dt * a2
        n0 = p0 + 0.5 * dt * (w0 + v0)
        n1 = p1 + 0.5 * dt * (w1 + v1)
        n2 = p2 + 0.5 * dt * (w2 + v2)
    out[X, b], out[Y, b], out[ANGLE, b] = n0, n1, n2
    out[U, b], out[V, b], out[OMEGA, b] = v0, v1, v2
    out[AX, b], out[AY, b], out[ALPHA, b] = a0, a1, a2


class Bodies:
    """The scene's bodies in the solver: layout, motions, the state now.

    Parameters
    ----------
    parts : sequence of setup.bodies.Part
    body : the body index of every particle, in the solver's order (fluid first, -1)
    x, y, h : the particles' rest positions and smoothing lengths, in that order
    absorber : solver.absorption.Absorber or None, which drives the paddle when given
    leapfrog : a free body steps by the Verlet leapfrog (else by the midpoint schemes'
        predictor and corrector), as the integrator's ``leapfrog`` says
    """

    def __init__(self, parts, body, x, y, h, absorber=None, leapfrog=False):
        self.parts = tuple(parts)
        self.leapfrog = leapfrog
        n = len(self.parts)
        self.n_fluid = n_fluid = int(np.count_nonzero(body < 0))
        solid_body = np.ascontiguousarray(body[n_fluid:], dtype=np.int64)
        if np.any(np.diff(solid_body) < 0):
            raise ValueError("the solids must be ordered by body")
        first = np.searchsorted(solid_body, np.arange(n), side="left").astype(np.int64)
        end = np.searchsorted(solid_body, np.arange(n), side="right").astype(np.int64)
        self.rest_x = np.array([p.reference[0] for p in self.parts], dtype=np.float64)
        self.rest_y = np.array([p.reference[1] for p in self.parts], dtype=np.float64)
        moving = np.array([k for k, p in enumerate(self.parts) if p.moves], dtype=np.int64)
        xs, ys = x[n_fluid:], y[n_fluid:]
        self.layout = BodyLayout(first, end, moving, solid_body,
                                 np.ascontiguousarray(xs - self.rest_x[solid_body]),
                                 np.ascontiguousarray(ys - self.rest_y[solid_body]))
        self.h = np.array([float(h[n_fluid + first[k]]) if end[k] > first[k] else 0.0
                           for k in range(n)])
        self.radius = np.array([p.radius for p in self.parts], dtype=np.float64)
        self.moving = [int(k) for k in moving]
        # the moving bodies' ranges of the solids (the pair loop's cell list re-bins them)
        self.moving_ranges = (np.ascontiguousarray(first[moving]), np.ascontiguousarray(end[moving]))
        self.absorber = absorber
        self.paddle = next((k for k, p in enumerate(self.parts) if p.name == "paddle"), None)
        self.free = [k for k, p in enumerate(self.parts) if getattr(p.motion, "free", False)]
        # the fixed walls' faces, which a free body's outline cannot pass (motions.free)
        self.face_rows = face_table([(a, b) for p in self.parts if not p.moves and p.count
                                     for face in p.faces for a, b in zip(face[:-1], face[1:])])
        # each free body's packed dynamics and outline (motions.free), and its external loads
        # (spring, contact) of its last evaluation, rows of the array the stage writes
        self._dynamics = {b: (self.parts[b].motion.packed(),
                              np.ascontiguousarray(self.parts[b].motion.outline_rel))
                          for b in self.free}
        self._external = {b: np.zeros((2, 3)) for b in self.free}
        self.free_loads = {b: {"spring": e[0], "contact": e[1]} for b, e in self._external.items()}
        self.u_prev = np.zeros((len(self.parts), 3))  # Verlet: a free body's (u, v, omega) at n-1
        self.dt_prev = 0.0  # Verlet: the last step's dt (the leapfrog spans it and this one)
        self.now = self._empty()
        self._stages = {"half": self._empty(), "new": self._empty()}
        self._fill(self.now, 0.0, None)
        for b in self.free:
            f = self.now
            f.u[b], f.v[b], f.omega[b], f.angle[b] = self.parts[b].motion.initial()
            self.u_prev[b] = (f.u[b], f.v[b], f.omega[b])

    @property
    def any_moving(self) -> bool:
        return bool(self.moving)

    def _empty(self) -> BodyFrame:
        frame = new_frame(np.zeros((len(FRAME_FIELDS), len(self.parts))))
        frame.x[:], frame.y[:] = self.rest_x, self.rest_y
        return frame

    def _set(self, frame, b, s: RigidState):
        frame.x[b] = self.rest_x[b] + s.dx
        frame.y[b] = self.rest_y[b] + s.dy
        frame.angle[b], frame.u[b], frame.v[b], frame.omega[b] = s.angle, s.u, s.v, s.omega
        frame.ax[b], frame.ay[b], frame.alpha[b] = s.ax, s.ay, s.alpha

    def _fill(self, frame, t, sim):
        for b in self.moving:
            if b == self.paddle and self.absorber is not None and sim is not None:
                continue
            if b in self.free:
                continue
            self._set(frame, b, self.parts[b].motion.state(t))
        if self.absorber is not None and self.paddle is not None and sim is not None:
            step, u = self.absorber.motion(sim, t)
            frame.x[self.paddle] = self.now.x[self.paddle] + step
            frame.u[self.paddle] = u
            frame.ax[self.paddle] = self.absorber.acceleration(t)

    def frame_at(self, t, sim, stage="new", dt=0.0, fresh=True, euler=False) -> BodyFrame:
        """The bodies' frame at time t within the current step (``stage``: 'half' or 'new',
        each its own buffer). A free body is stepped from the state now by ``dt`` (half of it
        for 'half'): ``fresh``, the loads of an evaluation at the step's start are in
        ``sim.fluid_loads`` (else the half step predicts with the accelerations stored now);
        ``euler``: Verlet's restart step."""
        frame = self._stages[stage]
        self._fill(frame, t, sim)
        if self.free:
            if stage == "half":
                mode = PREDICT_FRESH if fresh else PREDICT
            elif self.leapfrog:
                mode = LEAPFROG_EULER if euler else LEAPFROG
            else:
                mode = CORRECT
            now, half, out = self.now.rows, self._stages["half"].rows, frame.rows
            for b in self.free:
                params, outline = self._dynamics[b]
                step_free(mode, b, dt, self.dt_prev, params, outline, self.face_rows, now, half,
                          out, sim.fluid_loads(b), self.u_prev, self._external[b])
        return frame

    def place(self, frame, x, y, vx, vy):
        if self.moving:
            lay = self.layout
            place_bodies(lay.first, lay.end, lay.moving, lay.local_x, lay.local_y, frame.rows,
                         self.n_fluid, x, y, vx, vy)

    def commit(self, frame, dt):
        """The step of ``dt`` is taken: ``frame`` is the state now."""
        self.now.rows[:] = frame.rows
        self.dt_prev = dt

    @property
    def paddle_x(self) -> float:
        """The paddle's displacement from rest now (0 without a paddle)."""
        return 0.0 if self.paddle is None else float(self.now.x[self.paddle] - self.rest_x[self.paddle])

    def wall_speed(self):
        """(h, speed) of the moving body that limits Eq. 12's moving-wall term most (the
        smallest h / speed, speed = |U| + |omega| r_max), or (0, 0) when none moves."""
        best, out = math.inf, (0.0, 0.0)
        f = self.now
        for b in self.moving:
            speed = math.hypot(f.u[b], f.v[b]) + abs(f.omega[b]) * self.radius[b]
            if speed > 0.0 and self.h[b] / speed < best:
                best, out = self.h[b] / speed, (float(self.h[b]), speed)
        return out

    # -------------------------------------------------------------- checkpoints
    def state(self) -> dict:
        out = {f"body_{k}": getattr(self.now, k).copy() for k in FRAME_FIELDS}
        out["body_u_prev"] = self.u_prev.copy()
        out["body_dt_prev"] = np.array(self.dt_prev)
        return out

    def load_state(self, state) -> None:
        for k in FRAME_FIELDS:
            getattr(self.now, k)[:] = state[f"body_{k}"]
        self.u_prev[:] = state["body_u_prev"]
        self.dt_prev = float(state["body_dt_prev"])


class WallShares:
    """Which load each solid particle's horizontal and vertical pair reactions count for
    (``sph.loads``' two slots per solid).

    A particle counts for its own body, except at a corner of the tank's floor, where the solid
    below the bed and behind a vertical face stands for both faces: the fluid at the corner is
    pushed off the side face and off the bed by the same particles. As the continuum's corner
    splits (the pressure on the side face is horizontal, on the bed vertical), their horizontal
    reaction counts for the side (a tank's side wall, whose corners they are,
    ``setup.bodies.tank_part_of``; a load-carrying body whose face meets the bed and whose solid
    region, where it is now, holds them: the floor under a piston's layers) and their vertical
    one for the floor. With
    the floor's corner counted for the floor, the piston's force by the pairs lacked
    0.45-0.5 dx of the bed's pressure (9 % at dx = 0.05 m, 4.7 % at 0.025 m in the
    regular-wave flume, against the face integral and rho g d^2 / 2). A moving body's share
    follows it, set before each evaluation; the rest is set once.

    Parameters
    ----------
    parts : the scene's bodies; layout : ``BodyLayout``; slot : (solids, 2) int64, each
    solid's own body's slot (-1: not summed), set here; force_parts : the bodies in slot
    order; bed : the floor's face (``Scene.bed_y``)
    """

    def __init__(self, parts, layout, slot, force_parts, bed):
        names = [p.name for p in parts]
        slot_of = {b: k for k, b in enumerate(force_parts)}
        rest_x = np.array([p.reference[0] for p in parts], dtype=np.float64)
        rest_y = np.array([p.reference[1] for p in parts], dtype=np.float64)
        # where the solids are at rest (the floor's particles never move)
        x = layout.local_x + rest_x[layout.body_of]
        y = layout.local_y + rest_y[layout.body_of]
        floor = names.index("floor") if "floor" in names else None
        for side in ("left", "right"):  # a side wall's corner below the bed: y to the floor
            if side in names and floor is not None:
                corner = (layout.body_of == names.index(side)) & (y < bed)
                slot[corner, 1] = slot_of.get(floor, -1)
        self.floor = np.flatnonzero(layout.body_of == floor).astype(np.int64) \
            if floor is not None else np.zeros(0, np.int64)
        self.x, self.y = np.ascontiguousarray(x), np.ascontiguousarray(y)
        self.base = np.ascontiguousarray(slot[:, 0])  # the horizontal slots, no body's share
        self.moving = []  # (slot, body, region relative to the reference point at rest)
        for k, b in enumerate(force_parts):
            part = parts[b]
            # only a face that meets the bed has the floor's corner behind it (not a flap
            # hinged above the bed: its fixed base below the hinge has it)
            meets_bed = any(float(np.min(np.asarray(f)[:, 1])) <= bed + 1e-9 for f in part.faces)
            if part.region is None or not len(self.floor) or not meets_bed:
                continue
            region = np.ascontiguousarray(np.asarray(part.region, float) - part.reference)
            if part.moves:
                self.moving.append((k, b, region))
            else:  # its share, once
                _share(self.base, self.base, self.floor, self.x, self.y,
                       rest_x[b], rest_y[b], 0.0, region, k)
        slot[:, 0] = self.base

    @property
    def active(self) -> bool:
        """Whether a moving body's share must be set before each evaluation."""
        return bool(self.moving)

    def assign(self, slot, frame):
        """Set the horizontal slots (``slot[:, 0]``) for the moving bodies where ``frame``
        puts them."""
        out = slot[:, 0]
        for m, (k, b, region) in enumerate(self.moving):
            _share(out, self.base if m == 0 else out, self.floor, self.x, self.y,
                   frame.x[b], frame.y[b], frame.angle[b], region, k)


@njit(cache=True)
def _share(out, base, candidates, xs, ys, bx, by, angle, region, k):
    """out[i] = k for each candidate solid i inside ``region`` (vertices relative to the
    body's reference point at rest) posed at (bx, by, angle), else base[i]."""
    c, s = math.cos(angle), math.sin(angle)
    lo_x, hi_x = region[:, 0].min(), region[:, 0].max()
    lo_y, hi_y = region[:, 1].min(), region[:, 1].max()
    nv = region.shape[0]
    for m in range(candidates.shape[0]):
        i = candidates[m]
        dx, dy = xs[i] - bx, ys[i] - by
        lx, ly = c * dx + s * dy, -s * dx + c * dy  # in the body's frame
        inside = False
        if lo_x <= lx <= hi_x and lo_y <= ly <= hi_y:
            for v in range(nv):  # even-odd ray casting
                ax, ay = region[v, 0], region[v, 1]
                qx, qy = region[(v + 1) % nv, 0], region[(v + 1) % nv, 1]
                if (ay > ly) != (qy > ly):
                    if lx < ax + (ly - ay) * (qx - ax) / (qy - ay):
                        inside = not inside
        out[i] = k if inside else base[i]
