"""Turn a case's geometry into particles: fluid lattices, tank walls, polyline walls, the paddle.

Conventions (sketch of a tank corner, ``o`` fluid, ``#`` wall, spacing dx)::

      #  #  #  #  |  o  o  o
      #  #  #  #  |  o  o  o        fluid centres sit dx/2 inside the wall face,
      #  #  #  #  |  o  o  o        wall layer k sits (k + 1/2) dx behind it, so the
      ------------+----------       closest fluid-wall distance is dx = r0 (Eq. 14 is
      #  #  #  #     #  #  #        then exactly zero at the start).

Initial density is hydrostatic (Eq. 15, generalised to any gamma: it inverts Eq. 7 for
p = rho0 g (H - y)). Wall particles get the pressure of the water column beside or above them,
so the fluid next to a wall is in balance from the first step.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sphwave_cli import polygons
from sphwave_cli.case.derived import Derived
from sphwave_cli.case.schema import TANK_PARTS, Case
from sphwave_cli.errors import CaseError
from sphwave_cli.particles import Kind, ParticleArrays
from sphwave_cli.sph.eos import tait_density


@dataclass(frozen=True)
class Scene:
    """The particles of a case, its bodies, the case's derived values, and the lengths of the
    layout."""

    particles: ParticleArrays
    derived: Derived
    bounds: tuple[float, float, float, float]  # xmin, xmax, ymin, ymax: leaving it is escaping
    grid_bounds: tuple[float, float, float, float]  # the cell grid (particles above it are
    # binned into its top row: still correct, only slower if many fly that high)
    bed_y: float  # tank bottom face (surge-front gauge line)
    back_wall_x: float  # tank left face (column-height gauge line)
    parts: tuple = ()  # setup.bodies.Part of each body; particles.body indexes them
    paddle_signal: object = None  # the wavemaker's signal (wavemaker.signals), or None

    def part(self, name):
        """The part called ``name`` (KeyError if none)."""
        for p in self.parts:
            if p.name == name:
                return p
        raise KeyError(name)


def build_scene(case: Case, case_dir=None) -> Scene:
    """The particles and bodies of the whole case. ``case_dir``: the folder relative files of
    the case (a series signal, a motion table) are found in (default: the current folder).
    Raises ``CaseError`` (key paths, no file name: the caller adds it) for a block left without
    fluid by the walls and bodies, or a body without particles."""
    from sphwave_cli.setup.bodies import (body_parts, fixed_part, motion_problems,
                                          polyline_face, swept, tank_faces, tank_part_of,
                                          with_counts)
    from sphwave_cli.setup.wavemaker import paddle_part, paddle_signal, paddle_travel

    derived = Derived.from_case(case)
    dx, h = derived.dx, derived.h
    rho0, gamma, c, g = derived.rho0, derived.gamma, derived.c, derived.g
    mass = rho0 * dx * dx
    geo = case.geometry
    signal = paddle_signal(case, case_dir, derived) if case.wavemaker is not None else None
    travel = paddle_travel(case, signal)

    # the fixed walls, deduplicated together (a beach meets the floor): their parts
    walls, labels, parts = [], [], []
    tank = geo.tank
    floor_left = None
    if tank is not None:
        extra = _floor_extension(case, travel)
        tank_xy = tank_walls(tank, dx, extra_left=extra)
        floor_left = tank.x0 - (tank.layers * dx if "left" in tank.walls else extra)
        walls.append(tank_xy)
        labels.append(tank_part_of(tank_xy, tank, dx))
        faces = tank_faces(tank, floor_left)
        for name in TANK_PARTS:
            parts.append(fixed_part(name, Kind.WALL, name in tank.forces, [faces[name]]))
    for i, w in enumerate(geo.walls):
        pts = polyline_wall(np.asarray(w.points, float), w.layers, w.solid, dx)
        walls.append(pts)
        labels.append(np.full(len(pts), len(parts)))
        parts.append(fixed_part(w.name or f"wall{i + 1}", Kind.WALL, w.forces,
                                [polyline_face(w.points, w.solid)]))
    wall_xy = np.vstack(walls) if walls else np.empty((0, 2))
    kept = dedupe_index(wall_xy, 0.5 * dx)
    wall_xy = wall_xy[kept]
    wall_body = (np.concatenate(labels) if labels else np.empty(0, np.int64))[kept]
    bodies = body_parts(case, derived, case_dir)

    fluid_parts, surfaces = [], []
    rng = np.random.default_rng(case.particles.seed)
    walls_xy = [(np.asarray(w.points, float), w.solid) for w in geo.walls]
    for i, b in enumerate(geo.blocks):
        xy = block_lattice(b.x0, b.y0, b.width, b.height, dx)
        spacing = np.full(len(xy), dx)  # each particle's height; its area is dx * spacing
        fill = case.particles.fill_slopes and walls_xy
        if case.particles.jitter > 0.0 and not fill:
            xy = xy + rng.uniform(-1.0, 1.0, xy.shape) * case.particles.jitter * dx
        for points, solid in walls_xy:
            keep = signed_distance(xy, points, solid) >= 0.5 * dx - 1e-12
            xy, spacing = xy[keep], spacing[keep]
        if fill:  # on the lattice, then the jitter (which the wall cut above would undo)
            xy, spacing = fill_sloped_beds(xy, walls_xy, b.y0, dx)
            if case.particles.jitter > 0.0:
                xy = xy + rng.uniform(-1.0, 1.0, xy.shape) * case.particles.jitter * dx
        for part, _ in bodies:  # a body placed in the water displaces it
            if part.extra["displace"]:
                keep = polygons.signed_distance(xy, part.extra["carve"]) >= 0.5 * dx - 1e-12
                xy, spacing = xy[keep], spacing[keep]
        if len(xy) == 0:
            raise CaseError(f"geometry.blocks[{i}]: no fluid left once the part on the solid side "
                            "of the wall polylines and inside the bodies is removed")
        surface = b.surface if b.surface is not None else b.y0 + b.height
        pressure = rho0 * g * np.maximum(surface - xy[:, 1], 0.0)
        fluid_parts.append(ParticleArrays.block(xy[:, 0], xy[:, 1], Kind.FLUID,
                                                rho0 * dx * spacing, h,
                                                tait_density(pressure, rho0, c, gamma)))
        surfaces.append((b.x0, b.x0 + b.width, surface))

    if case.standing_wave is not None:
        fluid_parts[0].vx[:], fluid_parts[0].vy[:] = standing_wave_velocity(
            fluid_parts[0].x, fluid_parts[0].y, geo.tank.x0, geo.tank.y0, geo.tank.width,
            geo.blocks[0].height, case.standing_wave.amplitude, case.standing_wave.mode, g)

    reach = 2 * h + 10 * dx
    wall_p = _wall_pressure(wall_xy, surfaces, rho0 * g, reach=reach)
    blocks = fluid_parts + [ParticleArrays.block(wall_xy[:, 0], wall_xy[:, 1], Kind.WALL, mass, h,
                                                 tait_density(wall_p, rho0, c, gamma), wall_body)]
    solid_xy = {k: wall_xy[wall_body == k] for k in range(len(parts))}

    if case.wavemaker is not None:
        for part, xy, h_part in paddle_part(case, derived, signal, floor_left):
            p_pad = rho0 * g * np.maximum(derived.still_water_level - xy[:, 1], 0.0)
            blocks.append(ParticleArrays.block(xy[:, 0], xy[:, 1], part.kind, mass, h_part,
                                               tait_density(p_pad, rho0, c, gamma), len(parts)))
            solid_xy[len(parts)] = xy
            parts.append(part)
    for k, (part, xy) in enumerate(bodies):
        if len(xy) == 0:
            raise CaseError(f"bodies[{k}] ({part.name!r}): no particles at dx = {dx:g} m; make "
                            "it larger than dx or refine particles.dx")
        p_body = _wall_pressure(xy, surfaces, rho0 * g, reach=reach)
        blocks.append(ParticleArrays.block(xy[:, 0], xy[:, 1], Kind.BODY, mass, h,
                                           tait_density(p_body, rho0, c, gamma), len(parts)))
        solid_xy[len(parts)] = xy
        parts.append(part)
    particles = ParticleArrays.concatenate(blocks)
    parts = tuple(with_counts(p, solid_xy[k]) for k, p in enumerate(parts))
    problems = motion_problems(case, parts)
    if problems:
        raise CaseError(problems)

    water_level = derived.still_water_level
    height = geo.tank.height if geo.tank is not None else float(np.ptp(particles.y))
    margin_top = geo.margin_top if geo.margin_top is not None else 3.0 * height
    pad = derived.support
    # the moving bodies' particles wherever their motion takes them
    reach_xy = [np.column_stack([particles.x, particles.y])]
    reach_xy += [swept(p, solid_xy[k], case.end_time) for k, p in enumerate(parts) if p.moves]
    if travel != (0.0, 0.0):  # a piston's foot, with what active absorption may add
        pad_xy = solid_xy[[p.name for p in parts].index("paddle")]
        reach_xy += [pad_xy + (travel[0], 0.0), pad_xy + (travel[1], 0.0)]
    reach_xy = np.vstack(reach_xy)
    wall_top = max(float(reach_xy[:, 1].max()), water_level)
    bounds = (float(reach_xy[:, 0].min()) - pad, float(reach_xy[:, 0].max()) + pad,
              float(reach_xy[:, 1].min()) - pad, wall_top + margin_top)
    closed = geo.tank is not None and "top" in geo.tank.walls
    grid_bounds = bounds[:3] + (min(bounds[3], wall_top + (pad if closed else height)),)
    return Scene(particles=particles, derived=derived, bounds=bounds, grid_bounds=grid_bounds,
                 bed_y=tank.y0 if tank else float(wall_xy[:, 1].max()) if len(wall_xy) else 0.0,
                 back_wall_x=tank.x0 if tank else float(particles.x.min()),
                 parts=parts, paddle_signal=signal)


def standing_wave_velocity(x, y, x0, y0, width, depth, amplitude, mode, g):
    r"""Velocity of the linear standing wave :math:`\eta = a \cos(k x') \sin(\omega t)` at
    t = 0 (surface flat, velocity largest), with x' = x - x0, k = n pi / width and
    :math:`\omega^2 = g k \tanh(k d)` (Dean & Dalrymple 1991, Sec. 4.3): from the potential
    :math:`\phi = (a\omega/k) \cosh(k (y - y_0)) / \sinh(k d) \cos(k x') \cos(\omega t)`,

    .. math:: u = -a\omega \frac{\cosh k(y - y_0)}{\sinh kd} \sin kx', \quad
              v = a\omega \frac{\sinh k(y - y_0)}{\sinh kd} \cos kx'.

    u vanishes at both side walls and v at the bottom. The pressure at t = 0 is hydrostatic
    (the dynamic part, -rho d phi / dt, is zero then), so the hydrostatic start fits it."""
    k = mode * math.pi / width
    omega = math.sqrt(g * k * math.tanh(k * depth))
    scale = amplitude * omega / math.sinh(k * depth)
    xs, ys = k * (np.asarray(x) - x0), k * (np.asarray(y) - y0)
    return -scale * np.cosh(ys) * np.sin(xs), scale * np.sinh(ys) * np.cos(xs)


def block_lattice(x0, y0, width, height, dx):
    """Square lattice of spacing dx filling the rectangle, centres dx/2 inside its edges."""
    nx, ny = int(round(width / dx)), int(round(height / dx))
    xs = x0 + (np.arange(nx) + 0.5) * dx
    ys = y0 + (np.arange(ny) + 0.5) * dx
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    return np.column_stack([gx.ravel(), gy.ravel()])


# Rows of a column above a sloped bed that share its gap (fill_sloped_beds): enough that the
# spacing stays within 0.875-1.17 dx where the column is deep, few enough that the lattice
# above is untouched.
FILL_ROWS = 3


def bed_faces(walls, max_slope=1.0):
    """The segments of the polyline walls that are a bed: fluid above, solid below, no steeper
    than ``max_slope``; as (x_lo, x_hi, y at x_lo, slope)."""
    faces = []
    for points, solid in walls:
        for a, b in zip(points[:-1], points[1:]):
            dx_seg, dy_seg = b - a
            # the fluid's side is the left of travel when the solid is on the right
            up = dx_seg > 0.0 if solid == "right" else dx_seg < 0.0
            if dx_seg != 0.0 and up and abs(dy_seg) <= max_slope * abs(dx_seg):
                lo, hi = (a, b) if dx_seg > 0.0 else (b, a)
                faces.append((lo[0], hi[0], lo[1], (hi[1] - lo[1]) / (hi[0] - lo[0])))
    return faces


def fill_sloped_beds(xy, walls, y_bottom, dx):
    """Close the gap that a square lattice leaves above a sloped bed (a beach).

    The wall cut keeps a lattice point when it is at least dx/2 from the face, so above a slope
    the lowest particle of each column sits between dx/2 and 3 dx/2 above the face: on average a
    strip dx/2 thick with no water in it. The fluid settles into it in the first second, and the
    volume it takes (0.06 m2 on the 5 m beach of cases/regular_wave.toml at its dx = 0.025 m)
    leaves the rest of the flume as a long wave: the still water's level at the gauges fell by
    11.7 mm and came back over a seiche of 10-11 s (bench/flume_still_beach.md).

    In each lattice column above a bed face (``bed_faces``: no steeper than 1:1), the lowest
    ``FILL_ROWS`` particles and the gap g below them are shared out again: as many particles as
    the height K dx + g holds to the nearest whole one, evenly spaced from the face, each with
    its height as its spacing (its mass is rho0 dx spacing). The column's water is then the
    height between the face and the surface, exactly. Columns whose lowest particle stands on
    the block's bottom (``y_bottom``) or on the tank floor are left alone.

    Returns the points (columns in the order given, the filled ones re-made) and each one's
    spacing."""
    faces = bed_faces(walls)
    spacing = np.full(len(xy), dx)
    if not faces or len(xy) == 0:
        return xy, spacing
    columns = np.round(xy[:, 0] / dx * 2.0).astype(np.int64)  # lattice columns, exactly
    order = np.lexsort((xy[:, 1], columns))
    xy, columns = xy[order], columns[order]
    starts = np.flatnonzero(np.r_[True, columns[1:] != columns[:-1]])
    ends = np.r_[starts[1:], len(xy)]
    out_xy, out_spacing = [], []
    for s, e in zip(starts, ends):
        x, ys = xy[s, 0], xy[s:e, 1]
        y_low = ys[0]
        under = [y0 + slope * (x - x_lo) for x_lo, x_hi, y0, slope in faces
                 if x_lo <= x <= x_hi and y0 + slope * (x - x_lo) < y_low]
        y_face = max(under) if under else -np.inf
        gap = y_low - 0.5 * dx - y_face
        if y_face <= y_bottom or not 0.0 < gap < 1.5 * dx:
            out_xy.append(xy[s:e])
            out_spacing.append(np.full(e - s, dx))
            continue
        run = 1 + int(np.argmax(np.r_[np.diff(ys) > 1.5 * dx, True]))  # the stack on the face
        rows = min(FILL_ROWS, run)
        height = rows * dx + gap
        count = max(1, int(round(height / dx)))
        step = height / count
        new_ys = y_face + (np.arange(count) + 0.5) * step
        out_xy.append(np.column_stack([np.full(count + (e - s) - rows, x),
                                       np.r_[new_ys, ys[rows:]]]))
        out_spacing.append(np.r_[np.full(count, step), np.full(e - s - rows, dx)])
    return np.vstack(out_xy), np.concatenate(out_spacing)


def tank_walls(tank, dx, extra_left=0.0):
    """Wall layers of a rectangular tank; the bottom runs under the side walls (corners filled)
    and, when the tank has no left wall, ``extra_left`` further left (under a paddle)."""
    n = tank.layers
    x0, y0, x1, y1 = tank.x0, tank.y0, tank.x0 + tank.width, tank.y0 + tank.height
    offsets = (np.arange(n) + 0.5) * dx
    pts = []
    side_ys = y0 + (np.arange(int(round(tank.height / dx))) + 0.5) * dx
    if "left" in tank.walls:
        pts += [np.column_stack([np.full_like(side_ys, x0 - o), side_ys]) for o in offsets]
    if "right" in tank.walls:
        pts += [np.column_stack([np.full_like(side_ys, x1 + o), side_ys]) for o in offsets]
    left = x0 - n * dx if "left" in tank.walls else x0 - extra_left
    right = x1 + n * dx if "right" in tank.walls else x1
    nb = int(round((right - left) / dx))
    xs = left + (np.arange(nb) + 0.5) * dx
    if "bottom" in tank.walls:
        pts += [np.column_stack([xs, np.full_like(xs, y0 - o)]) for o in offsets]
    if "top" in tank.walls:
        pts += [np.column_stack([xs, np.full_like(xs, y1 + o)]) for o in offsets]
    return np.vstack(pts) if pts else np.empty((0, 2))


def polyline_wall(points, layers, solid, dx):
    """Wall layers along a polyline, spaced dx along the line, layer k at (k + 1/2) dx on the
    solid side. Points closer than dx/2 at corners are removed later (``_dedupe``)."""
    out = []
    sign = -1.0 if solid == "right" else 1.0  # left normal of the travel direction, flipped
    carry = 0.5 * dx  # arc length to the first particle of the next segment
    for a, b in zip(points[:-1], points[1:]):
        seg = b - a
        length = float(np.hypot(*seg))
        t = seg / length
        normal = sign * np.array([-t[1], t[0]])
        s = np.arange(carry, length, dx)
        carry = (s[-1] + dx - length) if len(s) else carry - length
        base = a + np.outer(s, t)
        for k in range(layers):
            out.append(base + (k + 0.5) * dx * normal)
    return np.vstack(out) if out else np.empty((0, 2))


def signed_distance(xy, points, solid, open_ends=False):
    """Distance from each point to the polyline, positive on the fluid side, negative on the
    solid side (side taken from the nearest segment). With ``open_ends``, a point whose nearest
    point is an end of the polyline (beyond its first or last point) counts as fluid side: an
    open line has no inside there (a gap under a baffle's tip)."""
    xy = np.asarray(xy, float)
    best = np.full(len(xy), np.inf)
    signed = np.zeros(len(xy))
    sign = 1.0 if solid == "right" else -1.0  # fluid is on the left of travel when solid is right
    last = len(points) - 2
    for k, (a, b) in enumerate(zip(points[:-1], points[1:])):
        seg = b - a
        length2 = float(seg @ seg)
        t_raw = ((xy - a) @ seg) / length2
        t = np.clip(t_raw, 0.0, 1.0)
        nearest = a + np.outer(t, seg)
        d = np.hypot(*(xy - nearest).T)
        cross = seg[0] * (xy[:, 1] - a[1]) - seg[1] * (xy[:, 0] - a[0])
        side = np.where(cross * sign >= 0.0, d, -d)
        if open_ends:
            beyond = ((k == 0) & (t_raw < 0.0)) | ((k == last) & (t_raw > 1.0))
            side = np.where(beyond, d, side)
        closer = d < best - 1e-12
        best = np.where(closer, d, best)
        signed = np.where(closer, side, signed)
    return signed


def paddle_particles(case, dx):
    """The piston: ``layers`` columns behind its wet face x0, from below the floor to its top."""
    wm, tank = case.wavemaker, case.geometry.tank
    y0 = tank.y0 if tank is not None else min(b.y0 for b in case.geometry.blocks)
    top = y0 + (wm.height if wm.height is not None else (tank.height if tank else
                max(b.y0 + b.height for b in case.geometry.blocks)))
    ys = y0 + (np.arange(int(round((top - y0) / dx))) + 0.5) * dx
    cols = [np.column_stack([np.full_like(ys, wm.x0 - (k + 0.5) * dx), ys]) for k in range(wm.layers)]
    return np.vstack(cols)


def _floor_extension(case, paddle_travel):
    """How far the floor reaches left of a tank without a left wall: under the paddle's layers
    at its most backward position, plus the wall thickness. A whole number of dx, so that the
    floor's particles stay on the columns of the fluid lattice."""
    tank, wm = case.geometry.tank, case.wavemaker
    dx = case.particles.dx
    if "left" in tank.walls:
        return 0.0
    if wm is None:
        return tank.layers * dx
    back = tank.x0 - (wm.x0 + paddle_travel[0] - wm.layers * dx)
    return (math.ceil(max(back, 0.0) / dx - 1e-9) + tank.layers) * dx


def _wall_pressure(wall_xy, surfaces, rho_g, reach):
    """Hydrostatic pressure of the water beside or above each wall particle."""
    p = np.zeros(len(wall_xy))
    for x_lo, x_hi, surface in surfaces:
        near = (wall_xy[:, 0] >= x_lo - reach) & (wall_xy[:, 0] <= x_hi + reach)
        p = np.where(near, np.maximum(p, rho_g * (surface - wall_xy[:, 1])), p)
    return np.maximum(p, 0.0)


def dedupe(xy, min_dist):
    """The points, less those closer than ``min_dist`` to an earlier one."""
    return xy[dedupe_index(xy, min_dist)]


def dedupe_index(xy, min_dist) -> np.ndarray:
    """Indices of the points kept when each point closer than ``min_dist`` to an earlier kept
    point is dropped (overlapping wall layers), in their order."""
    if len(xy) == 0:
        return np.empty(0, np.int64)
    cell = min_dist
    keys = np.floor(xy / cell).astype(np.int64)
    grid: dict[tuple[int, int], list[int]] = {}
    keep = []
    for i, (kx, ky) in enumerate(keys):
        clash = False
        for ox in (-1, 0, 1):
            for oy in (-1, 0, 1):
                for j in grid.get((kx + ox, ky + oy), ()):
                    if (xy[i, 0] - xy[j, 0]) ** 2 + (xy[i, 1] - xy[j, 1]) ** 2 < min_dist ** 2:
                        clash = True
                        break
                if clash:
                    break
            if clash:
                break
        if not clash:
            grid.setdefault((kx, ky), []).append(i)
            keep.append(i)
    return np.array(keep, dtype=np.int64)
