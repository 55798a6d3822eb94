"""Every value derived from a case, computed here once.

Set-up, solver, output and ``case.resolved.toml`` (its ``[derived]`` table) all read these from
one ``Derived`` object instead of recomputing them: the smoothing lengths, the still-water
level and depth, the repulsive-force constants, the EOS constants, the density-diffusion and
SPS coefficients. Nothing here looks at particles: it is the case alone.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from sphwave_cli.case.schema import Case

# The paper's paddle particles have their own smoothing length, 0.3 dx (Sec. 4): with dynamic
# walls a paddle that makes the fluid's h would push the fluid a whole h ahead of its face.
PADDLE_H_FACTOR_DYNAMIC = 0.3


def gravity_magnitude(case: Case) -> float:
    """|g| of the case (m/s^2); ``Derived.g``."""
    return math.hypot(*case.fluid.gravity)


def bed_level(case: Case) -> float:
    """y of the tank bottom, or of the lowest block without a tank."""
    tank = case.geometry.tank
    return tank.y0 if tank is not None else min(b.y0 for b in case.geometry.blocks)


def still_water_level(case: Case) -> float:
    """y of the highest still-water surface of the fluid blocks (a block's ``surface``, or
    its top)."""
    return max((b.surface if b.surface is not None else b.y0 + b.height)
               for b in case.geometry.blocks)


# r0 / dx of the Eq. 14 force at adami walls (boundary.repulsive, on in the wave model): a
# backstop that acts only on fluid closer than 0.75 dx to a wall particle, a quarter of dx
# nearer than the fluid's rest distance dx, so still water and waves never feel it. Measured
# (issue 19, bench/walls.md): at h = 2 dx the adami pressure force alone let a dam-break
# impact take fluid 0.83 dx behind the wall face (past the first layer); with r0 = 0.75 dx
# none passed the face, and the standing wave's decay moved by 0.04 point (r0 = dx: 1.7).
ADAMI_REPULSIVE_R0 = 0.75
# The support radius of every kernel over h (sph.kernels: each kernel type carries it too,
# and a test holds them equal)
KERNEL_SUPPORT = 2.0


def still_water_depth(case: Case) -> float:
    """The still-water depth: the highest block surface above the bed (the wavemaker signals'
    default depth, the water column of the default D and of the c advice)."""
    return still_water_level(case) - bed_level(case)


def paddle_depth(case: Case) -> float | None:
    """The still-water depth the wavemaker's signals and prediction use: ``wavemaker.depth``,
    else the still-water depth; None without a wavemaker. ``Derived.paddle_depth``."""
    wm = case.wavemaker
    if wm is None:
        return None
    return wm.depth if wm.depth is not None else still_water_depth(case)


def paddle_theory(case: Case):
    """The linear theory of the case's paddle (``wavemaker.theory.PaddleTheory``): the piston,
    or the flap with its hinge over the depth at the paddle (``hinge / paddle_depth``, the
    depth the signals and the prediction use); None without a wavemaker. ValueError for a
    hinge at or above the still water (``checks`` reports it first, naming the key)."""
    from sphwave_cli.wavemaker.theory import PISTON, PaddleTheory

    wm = case.wavemaker
    if wm is None:
        return None
    if wm.kind == "flap":
        depth = paddle_depth(case)
        if not wm.hinge < depth:
            raise ValueError(f"the flap's hinge ({wm.hinge:g} m above the bed) must lie below "
                             f"the still water ({depth:g} m above the bed at the paddle)")
        return PaddleTheory("flap", wm.hinge / depth)
    return PISTON


def flume_extent(case: Case) -> tuple[float, float]:
    """(start, far end) of the flume along x: the paddle's rest face (else the tank's left face,
    else the fluid's left edge) and the tank's right face (else the fluid's right edge)."""
    tank, blocks = case.geometry.tank, case.geometry.blocks
    if case.wavemaker is not None:
        start = case.wavemaker.x0
    elif tank is not None:
        start = tank.x0
    else:
        start = min(b.x0 for b in blocks)
    end = tank.x0 + tank.width if tank is not None else max(b.x0 + b.width for b in blocks)
    return start, end


def design_period(case: Case):
    """The period that sizes the flume's absorbers (damping-zone length, drift time): the
    regular wave's period, the spectrum's peak period, the longest segment period; None for a
    series signal (it states no period) or without a wavemaker."""
    wm = case.wavemaker
    if wm is None:
        return None
    if wm.signal == "regular":
        return wm.period
    if wm.signal == "spectrum":
        return wm.tp
    if wm.signal == "segments" and wm.omega:
        return 2.0 * math.pi / min(wm.omega)
    return None


def absorption_period(case: Case):
    """The period active absorption's 'design' gain and delay are tuned to:
    ``absorption.period``, else ``design_period`` (None when neither gives one)."""
    ab = case.absorption
    return ab.period if ab.period is not None else design_period(case)


PROBE_DEPTH_FRACTION = 0.2  # default absorption.probe_x = max(d / 5, 4 h)
PROBE_H = 4.0


def absorption_probe_x(case: Case, derived: "Derived") -> float:
    """``absorption.probe_x``, by default ``max(d / 5, 4 h)``: close to the paddle, so that the
    evanescent near field is in the target and the wave's travel to the face is short, but 4 h
    out, so that the probe's kernel does not reach into the paddle's particles (DualSPHysics
    puts its AWAS gauge 4-10 h out)."""
    ab = case.absorption
    if ab.probe_x is not None:
        return ab.probe_x
    return max(PROBE_DEPTH_FRACTION * derived.paddle_depth, PROBE_H * derived.h)


def design_wavelength(case: Case):
    """Linear-theory wavelength ``2 pi / k`` of ``design_period`` at the paddle's depth (None
    when there is no design period, or no gravity)."""
    from sphwave_cli.wavemaker.theory import wavenumber

    period = design_period(case)
    g = gravity_magnitude(case)
    depth = paddle_depth(case)
    if period is None or not g > 0.0 or not depth > 0.0:
        return None
    return 2.0 * math.pi / wavenumber(2.0 * math.pi / period, depth, g)


def damping_extent(case: Case):
    """(x0, length) of the damping zone with its defaults filled in (see ``schema.Damping``),
    None without a [damping] table or when the length cannot be defaulted."""
    zone = case.damping
    if zone is None:
        return None
    length = zone.length if zone.length is not None else design_wavelength(case)
    if length is None:
        return None
    x0 = zone.x0 if zone.x0 is not None else flume_extent(case)[1] - length
    return x0, length


def paddle_h_factor(case: Case) -> float | None:
    """The paddle particles' h over dx: the case's, else 0.3 with dynamic walls (the paper) and
    the fluid's with adami walls (the paddle is then a wall like any other)."""
    wm = case.wavemaker
    if wm is None:
        return None
    if wm.h_factor is not None:
        return wm.h_factor
    return PADDLE_H_FACTOR_DYNAMIC if case.boundary.model == "dynamic" else case.particles.h_factor


@dataclass(frozen=True)
class Derived:
    dx: float
    h: float  # fluid and wall smoothing length
    h_paddle: float | None  # None without a wavemaker
    h_max: float
    support: float  # the kernels' reach, 2 h_max (every kernel of sph.kernels has support 2h)
    g: float  # |gravity|
    paddle_depth: float | None  # still-water depth at the paddle; None without a wavemaker
    gravity: tuple[float, float]
    bed: float
    still_water_level: float
    still_water_depth: float
    r0: float | None  # repulsive force (dynamic walls), None with adami walls
    D: float | None
    rho0: float
    c: float
    gamma: float
    tait_b: float  # rho0 c^2 / gamma (Eq. 7)
    density_diffusion_hc: float | None  # delta h c, None when off
    sps_cs_dx2: float | None  # (Cs dx)^2, None when SPS is off
    sps_ci_dx2: float | None  # CI dx^2

    @staticmethod
    def from_case(case: Case) -> "Derived":
        p, fl, ph, bd = case.particles, case.fluid, case.physics, case.boundary
        dx = p.dx
        h = p.h_factor * dx
        hp = paddle_h_factor(case)
        h_paddle = hp * dx if hp is not None else None
        g = gravity_magnitude(case)
        depth = still_water_depth(case)
        dynamic = bd.model == "dynamic" if bd.repulsive is None else bd.repulsive  # Eq. 14 on
        return Derived(
            dx=dx, h=h, h_paddle=h_paddle, h_max=max(h, h_paddle or 0.0),
            support=KERNEL_SUPPORT * max(h, h_paddle or 0.0), g=g,
            paddle_depth=paddle_depth(case),
            gravity=(float(fl.gravity[0]), float(fl.gravity[1])), bed=bed_level(case),
            still_water_level=still_water_level(case), still_water_depth=depth,
            r0=(bd.r0 if bd.r0 is not None else
                dx * (1.0 if bd.model == "dynamic" else ADAMI_REPULSIVE_R0)) if dynamic else None,
            # Ritter's dam-break front speed 2 sqrt(g H), squared (Monaghan 1994's D ~ u_max^2)
            D=(bd.D if bd.D is not None else 4.0 * g * depth) if dynamic else None,
            rho0=fl.rho0, c=fl.c, gamma=fl.gamma, tait_b=fl.rho0 * fl.c ** 2 / fl.gamma,
            density_diffusion_hc=(ph.density_diffusion * h * fl.c
                                  if ph.density_diffusion > 0.0 else None),
            sps_cs_dx2=(ph.sps_cs * dx) ** 2 if ph.sps else None,
            sps_ci_dx2=ph.sps_ci * dx * dx if ph.sps else None)

    def as_table(self) -> dict:
        """For the ``[derived]`` table of ``case.resolved.toml`` (None left out: TOML has none)."""
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(self).items()
                if v is not None}


# A circle's outline (its faces for the pressure integral and the guard) has a vertex every
# dx / CIRCLE_VERTICES_PER_DX of arc, and at least MIN_CIRCLE_VERTICES.
CIRCLE_VERTICES_PER_DX = 4.0
MIN_CIRCLE_VERTICES = 64


@dataclass(frozen=True)
class BodyShape:
    """A body's outline at rest and what follows from its shape alone (exact for a circle, not
    its polygon's), per metre of breadth."""

    outline: "object"  # (k, 2) counter-clockwise vertices
    area: float  # m^2
    centroid: tuple[float, float]
    inertia_area: float  # polar second moment of area about the centroid, m^4
    reference: tuple[float, float]  # the body's reference point at rest


def body_shape(body, dx: float) -> BodyShape:
    """The outline and area properties of a ``[[bodies]]`` entry (``schema.Body``); the shape's
    keys must be complete (``case.checks`` reports what is missing first)."""
    from sphwave_cli import polygons

    if body.shape == "circle":
        cx, cy = body.center
        n = max(MIN_CIRCLE_VERTICES,
                math.ceil(2.0 * math.pi * body.radius * CIRCLE_VERTICES_PER_DX / dx))
        outline = polygons.circle((cx, cy), body.radius, n)
        area = math.pi * body.radius ** 2
        center = (float(cx), float(cy))
        inertia = 0.5 * area * body.radius ** 2
    else:
        if body.shape == "box":
            outline = polygons.rectangle(body.x0, body.y0, body.width, body.height)
        else:
            outline = polygons.counter_clockwise(body.points)
        area = abs(polygons.signed_area(outline))
        center = polygons.centroid(outline)
        inertia = polygons.second_moment(outline, center)
    ref = tuple(float(v) for v in body.reference) if body.reference is not None else center
    return BodyShape(outline=outline, area=area, centroid=center, inertia_area=inertia,
                     reference=ref)
