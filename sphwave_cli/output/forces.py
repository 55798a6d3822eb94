r"""The fluid's force and moment on each body, two ways, and the moving bodies' rigid state.

For every body that asks (``forces = true``; ``geometry.tank.forces``; ``wavemaker.forces``)
``forces_<name>.csv`` holds, per metre of breadth, at the gauge interval:

* ``Fx_pairs, Fy_pairs, Mz_pairs`` (N/m, N m/m): method (a), the reaction of every pair force
  the fluid feels from the body's particles (pressure, viscous, the repulsive Eq. 14 force),
  summed in the pair loop (``sph.loads``) at its last evaluation (PEC and the symplectic
  scheme: the middle of the last step; Verlet: its start; NaN in the row at t = 0, before the
  first). Where a face meets the floor (a tank's side wall, the paddle), the floor particles
  behind it stand for both faces: their horizontal reaction counts for the side, their
  vertical one for the floor (``solver.bodies.WallShares``);
* ``Fx_face, Fy_face, Mz_face``: method (b), the fluid's pressure integrated over the body's
  wetted faces, :math:`\mathbf F = -\oint p\,\mathbf n\,ds`, n the normal into the fluid, p
  extrapolated from the fluid in front of each face point as Adami's walls do
  (``sph.probes.face_pressure``: exact for a hydrostatic field), at nodes every
  dx / ``FACE_NODES_PER_DX`` of the faces where the body is now (midpoint rule); a dry node
  carries nothing;
* moving bodies also ``power_pairs`` (W/m): -(F . U + M omega) by method (a), the power the
  body gives the fluid: for a wavemaker, what its drive must deliver (less its own inertia).

Moments are about the body's reference point now (``summary.json`` names it), counter-clockwise
positive. Neither method includes the body's weight, the atmosphere or, for (b), shear. A body
at rest in still water feels its buoyancy: rho g V upward.

Every moving body writes ``body_<name>.csv``: its reference point (x, y), angle (rad,
counter-clockwise from rest), velocity, angular velocity; a free body (``motions.free``) also
the loads that move it at the last evaluation: the fluid's (method (a)), its spring's, its
contacts' and its constant force.
"""
from __future__ import annotations

import math

import numpy as np

from sphwave_cli.output.run_folder import body_file, forces_file
from sphwave_cli.sph.probes import face_pressure

FACE_NODES_PER_DX = 4
FORCE_COLUMNS = ["Fx_pairs", "Fy_pairs", "Mz_pairs", "Fx_face", "Fy_face", "Mz_face"]
POWER_COLUMNS = ["power_pairs"]
STATE_COLUMNS = ["x", "y", "angle_rad", "u", "v", "omega_rad_s"]
# a free body's record adds the loads that move it: the fluid's (method (a)), the spring's, the
# contact's (moments about the reference point) and the constant force
FREE_COLUMNS = ["Fx_fluid", "Fy_fluid", "Mz_fluid", "Fx_spring", "Fy_spring", "Mz_spring",
                "Fx_contact", "Fy_contact", "Mz_contact", "Fx_const", "Fy_const"]


class FaceIntegral:
    """Nodes along a body's faces at rest (midpoints of pieces at most dx / FACE_NODES_PER_DX
    long), their lengths and normals into the fluid; ``loads`` integrates the pressure there
    where the body is now."""

    def __init__(self, part, dx):
        nodes, lengths, normals = [], [], []
        for face in part.faces:
            for a, b in zip(face[:-1], face[1:]):
                seg = b - a
                length = float(np.hypot(*seg))
                if length == 0.0:
                    continue
                n = max(int(math.ceil(length * FACE_NODES_PER_DX / dx)), 1)
                s = (np.arange(n) + 0.5) / n
                nodes.append(a + np.outer(s, seg))
                lengths.append(np.full(n, length / n))
                t = seg / length
                normals.append(np.tile([-t[1], t[0]], (n, 1)))  # left of travel: the fluid
        self.rest = np.vstack(nodes) - np.asarray(part.reference)
        self.ds = np.concatenate(lengths)
        self.normal = np.vstack(normals)

    def loads(self, sim, b):
        """(Fx, Fy, Mz about the reference point) of body b now."""
        f = sim.bodies.now
        c, s = math.cos(f.angle[b]), math.sin(f.angle[b])
        rx = c * self.rest[:, 0] - s * self.rest[:, 1]
        ry = s * self.rest[:, 0] + c * self.rest[:, 1]
        nx = c * self.normal[:, 0] - s * self.normal[:, 1]
        ny = s * self.normal[:, 0] + c * self.normal[:, 1]
        om2 = f.omega[b] ** 2
        ax = np.ascontiguousarray(f.ax[b] - f.alpha[b] * ry - om2 * rx)
        ay = np.ascontiguousarray(f.ay[b] + f.alpha[b] * rx - om2 * ry)
        px, py = np.ascontiguousarray(f.x[b] + rx), np.ascontiguousarray(f.y[b] + ry)
        g = sim.current_grid()
        p = np.empty(len(px))
        gx, gy = sim.terms.gravity
        on_face = np.zeros(len(px))  # the nodes are on the face
        face_pressure(sim.kernel, px, py, np.ascontiguousarray(nx), np.ascontiguousarray(ny),
                      on_face, ax, ay, gx, gy, sim.stepping.clamp_walls, sim.x, sim.y, sim.rho,
                      sim.h, sim.kind, sim.pressure_now(), g.xmin, g.ymin, g.size, g.ncx, g.ncy,
                      g.reach, g.start, g.index, p)
        fx, fy = -p * nx * self.ds, -p * ny * self.ds
        return float(fx.sum()), float(fy.sum()), float((rx * fy - ry * fx).sum())


def force_series(scene):
    """The gauge series (``output.gauges.GaugeSeries``) of the bodies' forces and motions."""
    from sphwave_cli.output.gauges import GaugeSeries

    out = []
    dx = scene.derived.dx
    for b, part in enumerate(scene.parts):
        if part.forces:
            out.append(GaugeSeries(forces_file(part.name),
                                   FORCE_COLUMNS + (POWER_COLUMNS if part.moves else []),
                                   _force_row(b, FaceIntegral(part, dx), part.moves)))
        if part.moves:
            free = getattr(part.motion, "free", False)
            out.append(GaugeSeries(body_file(part.name),
                                   STATE_COLUMNS + (FREE_COLUMNS if free else []),
                                   _state_row(b, free)))
    return out


def _force_row(b, face, moves):
    def row(sim):
        if sim.stats.steps == 0:  # no evaluation yet: the pair loop has summed nothing
            fx = fy = mz = math.nan
        else:
            fx, fy, mz = (float(v) for v in sim.fluid_loads(b))
        values = [fx, fy, mz, *face.loads(sim, b)]
        if moves:
            f = sim.bodies.now
            # the body pushes the fluid with -F: the power it gives the fluid is -F . U
            values.append(-(fx * f.u[b] + fy * f.v[b] + mz * f.omega[b]))
        return values
    return row


def _state_row(b, free):
    def row(sim):
        f = sim.bodies.now
        values = [float(f.x[b]), float(f.y[b]), float(f.angle[b]), float(f.u[b]),
                  float(f.v[b]), float(f.omega[b])]
        if free:
            motion = sim.scene.parts[b].motion
            fluid = sim.fluid_loads(b) if sim.stats.steps else (math.nan,) * 3
            last = sim.bodies.free_loads[b]
            values += [*(float(v) for v in fluid), *(float(v) for v in last["spring"]),
                       *(float(v) for v in last["contact"]), *motion.params.force]
        return values
    return row


def force_summary(scene, rows) -> dict:
    """For summary.json: per force-writing body, its reference point at rest and the peak
    (the value of largest magnitude, with its sign and time) and mean of each column over the
    rows written so far (``rows``: file name -> rows of the gauge writer)."""
    out = {}
    for part in scene.parts:
        if not part.forces:
            continue
        data = np.asarray(rows.get(forces_file(part.name)) or [], float)
        columns = FORCE_COLUMNS + (POWER_COLUMNS if part.moves else [])
        entry = {"reference": list(part.reference), "file": forces_file(part.name)}
        for k, col in enumerate(columns, start=1):
            if len(data) == 0:
                entry[col] = None
                continue
            finite = np.isfinite(data[:, k])
            if not finite.any():
                entry[col] = None
                continue
            values, times = data[finite, k], data[finite, 0]
            i = int(np.argmax(np.abs(values)))
            entry[col] = {"peak": float(values[i]), "peak_t": float(times[i]),
                          "mean": float(values.mean())}
        out[part.name] = entry
    return out


def motion_summary(scene, rows) -> dict:
    """For summary.json: per moving body, the extremes of its reference point's x and y and of
    its angle (degrees) over the rows written so far, and its largest speed."""
    out = {}
    for part in scene.parts:
        if not part.moves:
            continue
        data = np.asarray(rows.get(body_file(part.name)) or [], float)
        if len(data) == 0:
            continue
        x, y, angle, u, v = data[:, 1], data[:, 2], np.degrees(data[:, 3]), data[:, 4], data[:, 5]
        out[part.name] = {"x": [float(x.min()), float(x.max())],
                          "y": [float(y.min()), float(y.max())],
                          "angle_deg": [float(angle.min()), float(angle.max())],
                          "max_speed": float(np.hypot(u, v).max()),
                          "file": body_file(part.name)}
    return out
