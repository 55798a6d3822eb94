"""Every key of a case file, with its default, unit, allowed range and meaning, in one place.

A case states only what differs from these defaults. ``load.py`` checks a parsed TOML document
against these dataclasses (unknown keys, types, ranges) and builds the frozen ``Case``; the
resolved case, every default filled in, is written next to the output as ``case.resolved.toml``.

Field metadata (see ``spec``): ``doc`` (one line), ``unit``, ``required``, and the checks ``gt``,
``ge``, ``lt``, ``le`` (numbers or list elements) and ``choices`` (strings).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from sphwave_cli.motions import PARAMS as MOTION_PARAMS
from sphwave_cli.spec import spec
from sphwave_cli.units import STANDARD_GRAVITY

GRAVITY = STANDARD_GRAVITY
# The bodies a tank's walls make, by the name of the wall in ``Tank.walls``
TANK_PARTS = ("left", "floor", "right", "top")
TANK_WALL_PART = {"left": "left", "bottom": "floor", "right": "right", "top": "top"}


@dataclass(frozen=True)
class Fluid:
    rho0: float = spec(1000.0, "reference density (Eq. 7, 15)", "kg/m^3", gt=0.0)
    gamma: float = spec(7.0, "Tait exponent (Eq. 7)", "", ge=1.0, le=10.0)
    c: float = spec(doc="numerical speed of sound (Eq. 7); >= 10x the largest flow speed",
                    unit="m/s", required=True, gt=0.0)
    nu: float = spec(1.0e-6, "kinematic viscosity (Eq. 6); water at 20 C is 1e-6", "m^2/s", ge=0.0)
    gravity: list[float] = spec(doc="gravitational acceleration (x, y)", unit="m/s^2",
                                factory=lambda: [0.0, -GRAVITY], length=2)


@dataclass(frozen=True)
class Particles:
    dx: float = spec(doc="initial particle spacing", unit="m", required=True, gt=0.0)
    kernel: str = spec("cubic", "smoothing kernel: cubic (the paper's cubic spline) or wendland "
                       "(Wendland C2, which does not pair particles at large h; use it with "
                       "h_factor 1.7-2)", choices=("cubic", "wendland"))
    h_factor: float = spec(1.3, "smoothing length h = h_factor * dx (the paper: 1.3)", "",
                           ge=0.5, le=3.0)
    jitter: float = spec(0.0, "random displacement of the initial fluid positions, as a fraction "
                         "of dx (uniform in [-jitter, jitter] per axis; stress testing)", "",
                         ge=0.0, le=0.3)
    seed: int = spec(0, "seed of the jitter", "", ge=0)
    fill_slopes: bool = spec(False, "re-space the lowest rows of each lattice column above a "
                             "sloped wall (a beach, up to 1:1) so that the water reaches the "
                             "face: without it the lattice leaves a gap of dx/2 on average, the "
                             "fluid settles into it and sends a long wave down the flume "
                             "(model wave: on)")


@dataclass(frozen=True)
class Tank:
    x0: float = spec(0.0, "x of the tank's inner left face", "m")
    y0: float = spec(0.0, "y of the tank's inner bottom face", "m")
    width: float = spec(doc="inner width", unit="m", required=True, gt=0.0)
    height: float = spec(doc="inner height of the side walls", unit="m", required=True, gt=0.0)
    layers: int = spec(4, "layers of wall particles, spaced dx", "", ge=1, le=10)
    walls: list[str] = spec(doc="which walls the tank has", factory=lambda: ["left", "bottom", "right"],
                            choices=("left", "bottom", "right", "top"))
    forces: list[str] = spec(doc="tank walls whose fluid force and moment are written "
                             "(forces_<name>.csv): each wall is a body named left, floor (the "
                             "bottom), right or top; the floor's corners under the side walls "
                             "belong to the side walls", factory=list,
                             choices=TANK_PARTS)


@dataclass(frozen=True)
class Block:
    x0: float = spec(doc="left edge of the fluid rectangle", unit="m", required=True)
    y0: float = spec(doc="bottom edge of the fluid rectangle", unit="m", required=True)
    width: float = spec(doc="width", unit="m", required=True, gt=0.0)
    height: float = spec(doc="height", unit="m", required=True, gt=0.0)
    surface: Optional[float] = spec(None, "still-water level for the hydrostatic start (Eq. 15); "
                                    "default: the block's top", "m")


@dataclass(frozen=True)
class Polyline:
    points: list[list[float]] = spec(doc="wall line vertices [[x, y], ...] (the fluid-facing surface)",
                                     unit="m", required=True, min_items=2, length=2)
    layers: int = spec(4, "layers of wall particles, spaced dx", "", ge=1, le=10)
    solid: str = spec("right", "side of the line, walking from the first point, where the solid "
                      "(wall layers) lies", choices=("left", "right"))
    name: Optional[str] = spec(None, "the wall's name as a body (its forces file, the VTU's body "
                               "field); default wall1, wall2, ... in the order of the walls")
    forces: bool = spec(False, "write the fluid force and moment on this wall "
                        "(forces_<name>.csv)")


@dataclass(frozen=True)
class Geometry:
    tank: Optional[Tank] = spec(None, "rectangular tank with walls of particle layers")
    blocks: list[Block] = spec(doc="rectangles of fluid (array of tables [[geometry.blocks]])",
                               factory=list, min_items=1)
    walls: list[Polyline] = spec(doc="extra walls as polylines, e.g. a sloping beach "
                                 "([[geometry.walls]]); fluid on their solid side is removed",
                                 factory=list)
    margin_top: float = spec(None, "free space above the walls before a particle counts as "
                             "escaped (an open tank lets splashes fly); default: 3x the tank "
                             "height", "m", ge=0.0)


@dataclass(frozen=True)
class Boundary:
    model: str = spec("dynamic", "wall and paddle particles: dynamic (the paper: density by "
                      "continuity, plus the repulsive force of Eq. 14) or adami (pressure "
                      "extrapolated from the fluid around each wall particle, Adami, Hu & Adams "
                      "2012; no repulsive force)", choices=("dynamic", "adami"))
    slip: str = spec("no_slip", "adami walls: no_slip (viscous terms see the wall velocity "
                     "mirrored through the wall) or free_slip (no viscous stress from walls)",
                     choices=("no_slip", "free_slip"))
    repulsive: Optional[bool] = spec(None, "the short-range repulsive wall force of Eq. 14 "
                                     "(zero beyond r0): default on with dynamic walls, off with "
                                     "adami walls (on in the wave model, where it stops fluid "
                                     "going through the walls at impacts)")
    r0: Optional[float] = spec(None, "range of the repulsive wall force (Eq. 14); default dx "
                               "with dynamic walls, 0.75 dx with adami walls (a backstop that "
                               "fluid at its rest distance dx never feels)", "m", gt=0.0)
    D: Optional[float] = spec(None, "strength of the repulsive force (Eq. 14), the square of the "
                              "largest flow speed; default 4 g H (Ritter: u_max = 2 sqrt(g H))",
                              "m^2/s^2", ge=0.0)
    clamp_wall_density: bool = spec(True, "keep wall-particle density >= rho0 (adami: pressure "
                                    ">= 0) so walls never pull fluid in (as DualSPHysics does)")


@dataclass(frozen=True)
class Physics:
    laminar_viscosity: bool = spec(True, "laminar viscosity, Eq. 6 (uses fluid.nu)")
    sps: bool = spec(True, "SPS / Smagorinsky LES turbulence, Eq. 8-11")
    sps_cs: float = spec(0.12, "Smagorinsky constant Cs (filter width Delta = dx)", "", ge=0.0, le=1.0)
    sps_ci: float = spec(0.0066, "Yoshizawa constant for the sub-grid energy k = CI Delta^2 |S|^2; "
                         "0 folds k into the pressure", "", ge=0.0, le=1.0)
    xsph_eps: float = spec(0.03, "XSPH position correction epsilon (Eq. 13); 0 is off", "", ge=0.0, le=1.0)
    artificial_alpha: float = spec(0.0, "Monaghan artificial viscosity alpha; 0 is off (the paper)",
                                   "", ge=0.0, le=10.0)
    density_diffusion: float = spec(0.0, "delta-SPH density diffusion coefficient, beyond the "
                                    "paper; 0 is off, 0.1 is usual", "", ge=0.0, le=1.0)
    density_diffusion_form: str = spec("molteni", "molteni (Molteni & Colagrossi 2009) or "
                                       "fourtakas (Fourtakas et al. 2019: the hydrostatic part "
                                       "of the density difference taken out, so the diffusion "
                                       "does not act on the hydrostatic gradient)",
                                       choices=("molteni", "fourtakas"))
    density_filter: str = spec("mls", "density re-initialisation every density_filter_every "
                               "steps from the fluid neighbours, beyond the paper's equations "
                               "(SPHysics' filters): mls (first order, keeps linear density "
                               "fields such as the hydrostatic one and that under waves), "
                               "shepard (zeroth order) or none (the paper as printed, whose "
                               "acoustic noise grows)", choices=("mls", "shepard", "none"))
    density_filter_every: int = spec(30, "steps between density filter passes (SPHysics: 30)", "",
                                     ge=1, le=10000)
    tensile_correction: bool = spec(False, "Monaghan (2000) artificial pressure against particle "
                                    "pairing/clumping, as SPHysics applies with the cubic spline "
                                    "(eps 0.2 at negative, 0.01 at positive pressure, n = 4); "
                                    "beyond the paper's equations")


@dataclass(frozen=True)
class TimeStepping:
    integrator: str = spec("verlet", "verlet (DualSPHysics, one force evaluation per step), "
                           "symplectic (position Verlet, two per step) or pec (predictor-"
                           "evaluate-corrector: the symplectic half steps, one evaluation per "
                           "step)", choices=("verlet", "symplectic", "pec"))
    cfl_sound: float = spec(0.25, "Eq. 12 factor of h/c", "", gt=0.0, le=1.0)
    cfl_force: float = spec(0.25, "Eq. 12 factor of sqrt(h/|f|)", "", gt=0.0, le=1.0)
    cfl_viscous: float = spec(0.125, "Eq. 12 factor of h^2/nu", "", gt=0.0, le=1.0)
    iota: float = spec(0.005, "Eq. 12 factor of h_w/u_w for a moving wall", "", gt=0.0, le=1.0)
    verlet_euler_every: int = spec(40, "Verlet: an Euler step every N steps to keep the two "
                                   "leapfrog chains together; with a density filter on, the Euler "
                                   "steps are taken at the filter passes instead", "", ge=1, le=1000)


@dataclass(frozen=True)
class Output:
    snapshot_interval: float = spec(0.05, "time between VTU snapshots", "s", gt=0.0)
    gauge_interval: float = spec(0.01, "time between gauge samples (CSV rows)", "s", gt=0.0)
    snapshots: bool = spec(True, "write VTU snapshots and the .pvd collection")
    compression: bool = spec(False, "zlib-compress the VTU data (smaller, slower to write)")
    float32: bool = spec(False, "write VTU fields in single precision (half the size)")
    checkpoint_interval: float = spec(None, "time between full-state checkpoints for --resume; "
                                      "default: every snapshot", "s", gt=0.0)


@dataclass(frozen=True)
class PressureSensor:
    x: float = spec(doc="x of the centre of the sensor's face (on a wall or a fixed body's "
                    "face)", unit="m", required=True)
    y: float = spec(doc="y of the centre of the sensor's face (on a wall or a fixed body's "
                    "face)", unit="m", required=True)
    diameter: float = spec(doc="diameter of the sensor's circular face; the pressure is averaged "
                           "over it", unit="m", required=True, gt=0.0)
    normal: list[float] = spec(doc="unit normal of the wall into the fluid, e.g. [-1, 0] on a "
                               "right-hand wall, [0, 1] on a deck's top; the face lies across "
                               "it", required=True, length=2)
    offset: float = spec(0.0, "distance into the fluid along the normal at which the face is "
                         "sampled (0: on the wall face; see output/gauges.py)", "m", ge=0.0)
    method: str = spec("shepard", "how each point of the face takes the fluid's pressure: "
                       "shepard (the kernel average of the fluid in front of the face around it: the pressure of "
                       "the fluid about h in front of the face, which under gravity on a floor "
                       "or a deck's top reads rho g h/2 or so low) or extrapolated (that "
                       "average carried to the point along gravity and the face's motion, as "
                       "the Adami walls and the bodies' face loads take it: exact for "
                       "hydrostatic pressure on any face); see output/gauges.py",
                       choices=("shepard", "extrapolated"))


@dataclass(frozen=True)
class Gauges:
    surge_front: bool = spec(False, "dam-break surge front: furthest x along the tank bed where "
                             "the fluid fraction is >= 0.5 (column front_x)")
    column_height: bool = spec(False, "dam-break column height at the tank's left wall (column "
                               "column_height)")
    elevation_x: list[float] = spec(doc="free-surface elevation gauges at these x (eta = surface "
                                    "- datum)", unit="m", factory=list)
    datum: Optional[float] = spec(None, "still-water level that eta is measured from; default: "
                                  "the highest block surface", "m")
    pressure_points: list[list[float]] = spec(doc="pressure probes at [[x, y], ...]", unit="m",
                                              factory=list, length=2)
    energy: bool = spec(False, "kinetic and potential energy of the fluid per unit width "
                        "(columns kinetic, potential; potential from the tank bottom), J/m")
    pressure_sensors: list[PressureSensor] = spec(doc="wall pressure sensors averaging over a "
                                                  "circular face, on a tank wall, a wall "
                                                  "polyline or a fixed body's face "
                                                  "([[gauges.pressure_sensors]]; columns "
                                                  "p_sensor1, p_sensor2, ...)",
                                                  factory=list)
    deck: Optional[str] = spec(None, "the body whose top is a deck (a fixed box of [[bodies]], "
                               "by name): green water on it is written to gauges_deck.csv, the "
                               "water area per metre above its top between its front and back "
                               "edges (column volume_on_deck, m^2/m) and the depth at "
                               "deck_depth_x")
    deck_depth_x: list[float] = spec(doc="water depth on the deck at these x: the free surface "
                                     "(as elevation_x finds it, phi = 0.5) above the deck's "
                                     "top, 0 where it is dry (columns depth_x<x>; needs "
                                     "gauges.deck)", unit="m", factory=list)
    reference: Optional[str] = spec(None, "the experiment the pressure sensors are compared with "
                                    "(a data set shipped in sphwave_cli/data, analysis/impact.py "
                                    "REFERENCES): each sensor at the height above the bed of one "
                                    "of its sensors gets that sensor's first-impact peak median "
                                    "and 2.5-97.5 % band in `sphwave plot` and "
                                    "scripts/check_impact_pressure.py",
                                    choices=("lobovsky_2014_h300", "lobovsky_2014_h600"))


@dataclass(frozen=True)
class Guard:
    max_density_deviation: float = spec(0.3, "stop when any |rho/rho0 - 1| exceeds this", "",
                                        gt=0.0, le=10.0)


@dataclass(frozen=True)
class Wavemaker:
    """The paddle on the left of the fluid: a piston (``kind = "piston"``, the default: the
    whole paddle moves by the signal's displacement ``X(t)``) or a flap (``kind = "flap"``).

    For a flap **the signal is the flap's horizontal displacement at the still-water level**:
    its wet face, a straight line through the hinge ``(x0, bed + hinge)``, crosses the still
    water (``bed + d``, ``d`` the depth at the paddle) at ``x0 + X(t)``, so it has turned by

        theta = atan(X / (d - hinge))

    about the hinge (positive: the top towards the fluid). ``stroke`` is the full stroke
    there, ``2 max |X|``, as Dean & Dalrymple (1991, Sec. 6.2) state the flap's ``H/S``, and
    ``wave_height`` and ``spectrum`` size it by the flap's transfer function
    (``wavemaker.theory.flap_transfer``). Below a hinge above the bed the paddle is a fixed
    wall. ``order = 2`` (Madsen's theory, the piston's) is not available for a flap.
    """

    x0: float = spec(doc="rest position of the paddle's wet face", unit="m", required=True)
    kind: str = spec("piston", "the paddle: piston (moves as a whole) or flap (rotates about a "
                     "hinge at (x0, bed + hinge); the signal is then its displacement at the "
                     "still-water level)", choices=("piston", "flap"))
    hinge: float = spec(0.0, "flap: height of the hinge above the bed (0: hinged at the bed); "
                        "below the still-water level, the paddle under it a fixed wall", "m",
                        ge=0.0)
    layers: int = spec(4, "layers of paddle particles behind the face, spaced dx", "", ge=1, le=10)
    h_factor: Optional[float] = spec(None, "paddle particles' smoothing length over dx; "
                                     "default: 0.3 with dynamic walls (the paper), the fluid's "
                                     "with adami walls", "", ge=0.1, le=3.0)
    height: Optional[float] = spec(None, "paddle height above the tank bottom; default: the tank "
                                   "height", "m", gt=0.0)
    signal: str = spec("regular", "paddle motion", choices=("segments", "regular", "series", "spectrum"))
    ramp_time: float = spec(0.0, "smooth start over this time (all signals but series)", "s", ge=0.0)
    order: int = spec(1, "generation order: 1 (linear theory) or 2 (a regular piston only: "
                      "Madsen 1971's second harmonic of the paddle cancels the spurious free "
                      "second harmonic; valid for H L^2 / d^3 < 8 pi^2 / 3)", "", ge=1, le=2)
    stream_function: bool = spec(False, "regular piston with wave_height: move the paddle for "
                                 "Fenton's stream-function wave of that height, every harmonic "
                                 "(Zhang & Schaffer 2007; in place of order = 2: for steep "
                                 "waves in intermediate depth; Fenton's wave from raschii)")
    # segments (the paper's Eq. 16)
    t_start: list[float] = spec(doc="segments: start time of each segment", unit="s", factory=list)
    amplitude: list[float] = spec(doc="segments: paddle amplitude of each segment", unit="m",
                                  factory=list)
    omega: list[float] = spec(doc="segments: angular frequency of each segment", unit="rad/s",
                              factory=list, gt=0.0)
    # regular
    stroke: Optional[float] = spec(None, "regular: full paddle stroke S (2x amplitude; a flap's "
                                   "at the still-water level)", "m", gt=0.0)
    wave_height: Optional[float] = spec(None, "regular: target wave height (sets the stroke by "
                                        "linear theory); give this or stroke", "m", gt=0.0)
    period: Optional[float] = spec(None, "regular: wave period", "s", gt=0.0)
    depth: Optional[float] = spec(None, "still-water depth at the paddle (regular with "
                                  "wave_height, spectrum); default: the water level", "m", gt=0.0)
    # series
    file: Optional[str] = spec(None, "series: CSV of time, paddle displacement (relative to the "
                               "case file)")
    # spectrum (JONSWAP)
    hs: Optional[float] = spec(None, "spectrum: significant wave height", "m", gt=0.0)
    tp: Optional[float] = spec(None, "spectrum: peak period", "s", gt=0.0)
    gamma: float = spec(3.3, "spectrum: JONSWAP peak enhancement", "", ge=1.0, le=20.0)
    seed: int = spec(0, "spectrum: random-phase seed", "", ge=0)
    components: int = spec(256, "spectrum: number of wave components", "", ge=1, le=100000)
    forces: bool = spec(False, "write the fluid force and moment on the paddle and the power "
                        "it delivers (forces_paddle.csv)")


@dataclass(frozen=True)
class StandingWave:
    amplitude: float = spec(doc="surface amplitude a of the linear standing wave at the start "
                            "(the surface starts flat and the velocity at its maximum)", unit="m",
                            required=True, gt=0.0)
    mode: int = spec(1, "mode number n: n half wavelengths across the tank, k = n pi / width", "",
                     ge=1, le=1000)


@dataclass(frozen=True)
class Absorption:
    """Active wave absorption at the paddle (AWAS; Didier et al. 2014, as DualSPHysics does):
    the table's presence switches it on. See sphwave_cli/solver/absorption.py."""
    probe_x: Optional[float] = spec(None, "distance of the elevation probe ahead of the paddle's "
                                    "moving face; default the larger of d/5 (d the depth at "
                                    "the paddle) and 4 h", "m", gt=0.0)
    drift_time: Optional[float] = spec(None, "time scale of the drift correction that pulls the "
                                       "paddle back to its target displacement (and of the "
                                       "high-pass on the measured error); default 10 design "
                                       "periods (the regular period, the spectrum's tp, the "
                                       "longest segment period), required for a series signal",
                                       "s", gt=0.0)
    max_offset: Optional[float] = spec(None, "largest distance the correction may take the "
                                       "paddle from its target displacement; default twice "
                                       "the target's largest displacement (fully absorbing a "
                                       "fully reflected wave needs one)", "m", gt=0.0)
    gain: str = spec("design", "gain from the measured error to the paddle's velocity: "
                     "'design', the piston's transfer omega / T(kd) at the design period with the "
                     "filters' loss there made up (exact at that period); 'shallow', sqrt(g/d) "
                     "(long-wave theory, too high by 14 % at kd = 1.1)", "",
                     choices=("design", "shallow"))
    phase: str = spec("design", "how the error measured at the probe is timed to the wave's "
                      "arrival at the face: 'design', delayed so that with the filters it lags "
                      "by the probe's distance over the phase speed at the design period; "
                      "'lowpass', the low-pass's own lag alone (short of the travel time)", "",
                      choices=("design", "lowpass"))
    period: Optional[float] = spec(None, "the period that gain = 'design' and phase = 'design' "
                                   "are tuned to; default the design period (the regular "
                                   "period, the spectrum's tp, the longest segment period), "
                                   "required for a series signal with either", "s", gt=0.0)


@dataclass(frozen=True)
class Damping:
    """Passive damping zone at the far end: fluid velocity relaxed toward zero,
    u <- u / (1 + dt beta(x)), beta ramping in quadratically from 0 at x0 to strength at
    x0 + length (DualSPHysics's damping). See sphwave_cli/solver/damping.py."""
    length: Optional[float] = spec(None, "length of the zone; default one wavelength of the "
                                   "design wave (the regular period, the spectrum's tp, the "
                                   "longest segment period) at the paddle depth", "m", gt=0.0)
    x0: Optional[float] = spec(None, "where the zone starts; default: the far end of the flume "
                               "(the tank's right face, else the fluid's) minus length", "m")
    strength: float = spec(10.0, "relaxation rate beta at the zone's end and beyond "
                           "(DualSPHysics's redumax, default 10)", "1/s", gt=0.0, le=1.0e4)
    vertical: bool = spec(True, "damp the vertical velocity too, not only the horizontal one")


# The named model sets of ``Case.model``: the keys each sets where the case does not give them.
# "paper": Coelho et al. as printed (cubic spline, h = 1.3 dx, dynamic walls with the Eq. 14
# force, Verlet, no density filter or diffusion). "wave": the model chosen for wave flumes by
# the standing-wave study (bench/standing_wave.md: about 1 % amplitude decay per period at d/25
# against 17 % for the paper's set-up with delta-SPH): Wendland C2 at h = 2 dx, adami walls
# with no-slip, Fourtakas density diffusion 0.1, the PEC integrator (one force evaluation a
# step; Wendland with delta-SPH is unstable under Verlet), the Eq. 14 force as a backstop at
# the walls, range 0.75 dx (without it a dam-break impact took fluid past the walls' first
# layer: bench/walls.md), and no SPS, XSPH or laminar viscosity (switched off together they
# changed neither the standing wave's decay nor the irregular case's gauges, breaking or
# density: bench/irregular_ingredients.md; they were 45 % of the pair loop's time).
MODELS = {
    "paper": {"particles": {"kernel": "cubic", "h_factor": 1.3},
              "boundary": {"model": "dynamic"},
              "physics": {"density_filter": "none", "density_diffusion": 0.0,
                          "density_diffusion_form": "molteni"},
              "time": {"integrator": "verlet"}},
    "wave": {"particles": {"kernel": "wendland", "h_factor": 2.0, "fill_slopes": True},
             "boundary": {"model": "adami", "slip": "no_slip", "repulsive": True},
             "physics": {"density_filter": "none", "density_diffusion": 0.1,
                         "density_diffusion_form": "fourtakas", "sps": False, "xsph_eps": 0.0,
                         "laminar_viscosity": False},
             "time": {"integrator": "pec"}},
}


@dataclass(frozen=True)
class Body:
    """A solid placed in the flow (``[[bodies]]``): a caisson, a deck, a gate, a box moved by a
    table. Its particles are ``layers`` rows inside its outline (a body thinner than that is
    filled); it moves rigidly as its motion says (``sphwave_cli.motions``)."""
    name: str = spec(doc="name: the forces file forces_<name>.csv, the VTU's body field",
                     required=True)
    shape: str = spec("box", "outline: box (x0, y0, width, height), polygon (points) or circle "
                      "(center, radius)", choices=("box", "polygon", "circle"))
    x0: Optional[float] = spec(None, "box: left edge", "m")
    y0: Optional[float] = spec(None, "box: bottom edge", "m")
    width: Optional[float] = spec(None, "box: width", "m", gt=0.0)
    height: Optional[float] = spec(None, "box: height", "m", gt=0.0)
    points: list[list[float]] = spec(doc="polygon: vertices [[x, y], ...] (closed: the last "
                                     "joins the first)", unit="m", factory=list, length=2)
    center: Optional[list[float]] = spec(None, "circle: centre [x, y]", "m", length=2)
    radius: Optional[float] = spec(None, "circle: radius", "m", gt=0.0)
    layers: int = spec(4, "rows of particles inside the outline, spaced dx", "", ge=1, le=10)
    reference: Optional[list[float]] = spec(None, "reference point [x, y] at rest: moments are "
                                            "taken about it and the motion moves it; default "
                                            "the outline's centroid", "m", length=2)
    motion: object = spec(doc="how the body moves: fixed, or a table with its kind and "
                          "parameters (table: file; lift: speed, accel_time, start, travel)",
                          factory=MOTION_PARAMS["fixed"], tagged=MOTION_PARAMS)
    forces: bool = spec(False, "write the fluid force and moment on the body "
                        "(forces_<name>.csv)")
    displace: bool = spec(False, "the body is placed in the water: remove the initial fluid "
                          "inside it (without this a body overlapping a fluid block is an "
                          "error)")
    density: Optional[float] = spec(None, "the body's density, for its mass (mass = density x "
                                    "area per metre of breadth)", "kg/m^3", gt=0.0)


@dataclass(frozen=True)
class Case:
    name: str = spec(doc="short name of the case, used for output files", required=True)
    end_time: float = spec(doc="simulated time to stop at", unit="s", required=True, gt=0.0)
    description: str = spec("", "free text")
    model: Optional[str] = spec(None, "a named set of model keys (see MODELS): 'paper' the paper "
                                "as printed, 'wave' the low-dissipation wave model; keys given "
                                "explicitly win over the set's", choices=("paper", "wave"))
    fluid: Fluid = spec(doc="fluid properties", required=True)
    particles: Particles = spec(doc="particle spacing and smoothing length", required=True)
    geometry: Geometry = spec(doc="tank, fluid blocks and wall polylines", required=True)
    boundary: Boundary = spec(doc="wall and paddle model: dynamic walls with the repulsive "
                              "force (Eq. 14) or adami (extrapolated pressure), and its keys",
                              factory=Boundary)
    physics: Physics = spec(doc="physics switches", factory=Physics)
    time: TimeStepping = spec(doc="integrator and Eq. 12 time-step factors", factory=TimeStepping)
    output: Output = spec(doc="snapshots and gauge sampling", factory=Output)
    gauges: Gauges = spec(doc="measurements written as CSV", factory=Gauges)
    guard: Guard = spec(doc="numerical-failure guard", factory=Guard)
    wavemaker: Optional[Wavemaker] = spec(None, "piston or flap wavemaker on the left of the "
                                          "fluid")
    standing_wave: Optional[StandingWave] = spec(None, "start the fluid in a linear sloshing mode "
                                                 "of the tank (the propagation-damping check, "
                                                 "scripts/standing_wave.py)")
    absorption: Optional[Absorption] = spec(None, "active wave absorption at the paddle (on "
                                            "when the table is given; needs a wavemaker)")
    damping: Optional[Damping] = spec(None, "passive damping zone at the far end (on when the "
                                      "table is given)")
    bodies: list[Body] = spec(doc="solids placed in the flow, fixed or moving ([[bodies]])",
                              factory=list)
