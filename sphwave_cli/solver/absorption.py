r"""Active wave absorption at the paddle (AWAS): the paddle absorbs the waves coming back to it.

A wave reflected from the far end reaches the paddle; a paddle that follows its target motion
regardless reflects it again, so the flume fills with re-reflected waves. With absorption the
paddle is driven by velocity: its target velocity plus a correction from the elevation
measured just in front of it (Schaeffer & Klopman 2000; Didier, Neves et al. 2014, as
DualSPHysics does),

.. math::

    U(t) = u_T(t) + \Delta U, \qquad
    \Delta U = -G\;\mathrm{D}_\delta\,\mathrm{HP}_2\big[\mathrm{LP}(\eta_M - \eta_T)\big]
               - \frac{X - X_T}{\tau_d},

* ``eta_M`` the surface on a vertical line ``probe_x`` ahead of the paddle's moving face
  (``sph.surface``, the elevation gauges' definition), measured once per step;
* ``eta_T`` the target elevation there: the linear prediction of the target signal
  (``wavemaker.prediction``, evanescent modes included) at the probe's current distance from
  the rest face (interpolated between three distances the probe can take), so that the wave the
  paddle is meant to make is not mistaken for a reflected one. For a second-order regular
  paddle (Madsen) the target adds the bound (Stokes) second harmonic ``a_2 r(t)^2 cos 2(omega
  t + phi - k x)`` (``theory.stokes_second_harmonic``, the ramp squared; 13 % of the amplitude
  in the shipped regular case), which is then the whole second harmonic (DualSPHysics's AWAS
  has the same second-order option). A first-order paddle also makes a free second harmonic
  that near the paddle largely cancels the bound one (in the long-wave limit they cancel at
  the face), so there the target is the linear wave alone: with the bound harmonic in it the
  coarse flume's paddle (dx = d/10) put a 4 mm second harmonic into its own motion;
* ``G``, the gain: a wave ``eta_R`` travelling toward the paddle is let through by a face
  that moves at ``omega / T(kd)`` times it (``T`` the piston's stroke-to-height transfer).
  ``absorption.gain = 'design'`` (the default) takes it at the design period, divided by the
  filters' amplitude there; ``'shallow'`` is long-wave theory, ``sqrt(g/d)``, which is
  ``omega / T`` only as kd -> 0 (1.14 times it at kd = 1.11). ``controller_tuning``;
* ``LP``: a first-order low-pass of time constant ``probe_x / sqrt(g d)``, the time a long
  wave takes from the probe to the face: it takes the particle noise off the measurement and
  lags it (at low frequency a first-order filter is a delay of its time constant);
* ``D_delta``: a delay, so that the wave seen at the probe acts when it reaches the face,
  ``k probe_x`` later in phase. The low-pass alone lags less (``atan(omega tau_f)`` against
  ``k probe_x``: 37 against 51 degrees in the coarse flume, dx = d/10, T = 1.5 s), and its
  amplitude there is 0.8. ``absorption.phase = 'design'`` (the default) makes up the
  difference at the design period; ``'lowpass'`` has no delay. Linear theory of the loop
  (``predicted_reflection``) gives the paddle's reflection coefficient at any frequency: 18 %
  in that coarse flume with 'shallow' and 'lowpass', measured 30 % (bench/flume_paddle.md has
  the measurements of each ingredient); 0 at the design period with both 'design';
* ``HP``: a second-order high-pass (two first-order ones in cascade) of time constant
  ``tau_d``: neither the probe's steady bias nor a bias that grows steadily makes the paddle
  wander (a first-order high-pass passes a ramp as the constant ``slope * tau_d``, and the
  surface the phi = 0.5 probe sees drifts as the surface layer of a long coarse run disorders:
  in the 60 s check at dx = d/10 about 0.6 mm/s, which pushed a first-order-filtered paddle 5 cm
  forward against its limit); the wave set-down does not either;
* ``-(X - X_T) / tau_d``: the drift correction, a slow restoring velocity toward the target
  displacement (``tau_d`` = ``absorption.drift_time``, 10 design periods by default, so that
  at the wave frequency it is 1 / (2 pi 10) of the correction);
* ``|X - X_T|`` is kept below ``absorption.max_offset``: beyond it the correction may only pull
  back.

The correction is computed once per step from the state at its start and held over the step;
the paddle's position is its target plus the accumulated correction ``X - X_T``, which is the
simulation's ``paddle_x`` minus the target, so the only state of its own is the filters, the
held correction and the delay's history: ``state()`` / ``load_state()`` put them in the
checkpoint, and a resumed run takes the same steps bit for bit (the target is made in fixed
blocks, independent of the run's end time).

What no tuning of this loop avoids: the probe also sees the wave the correction itself makes,
``k probe_x`` after it left the face. Where that is a quarter period the loop feeds itself in
antiphase; for waves that short it sends back more than it receives (``predicted_reflection``
up to 2-3 around 2.4 omega in the shipped regular flume, with either tuning). With phase =
'design' a probe more than ``k probe_x = pi/3`` out for the design wave is refused
(``case.checks``): there the loop rings at the design frequency itself.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from sphwave_cli.motions.wavemaker import ACCELERATION_DT
from sphwave_cli.setup.wavemaker import max_offset
from sphwave_cli.sph.surface import surface_height
from sphwave_cli.wavemaker.signals import ramp as _ramp

DRIFT_PERIODS = 10.0  # default drift_time = 10 design periods
SCAN_DEPTH_FRACTION = 0.6  # the probe line spans the still level +- 0.6 d


@dataclass
class Absorber:
    """Everything the controller needs, fixed at construction (it never reads the case).

    Parameters
    ----------
    target : PaddleSignal
        The paddle's target motion (position, velocity).
    predictor : LinearPrediction
        The target's linear elevation at the distances ``probe_distances`` from the rest face.
    probe_distances : (float, float, float)
        ``probe_x / 2, probe_x, 3 probe_x / 2``: where ``predictor`` predicts.
    probe_x, x_rest : float
        Probe distance ahead of the moving face, and the face's rest position (m).
    depth, g : float
        Still-water depth at the paddle (m), gravity (m/s^2).
    still_level : float
        The still-water level y (m) that eta is measured from.
    filter_time, drift_time, max_offset : float
        ``LP`` time constant, ``tau_d`` (s) and the largest ``|X - X_T|`` (m).
    scan_top, scan_bottom, ds : float
        The probe line (m).
    """

    target: object
    predictor: object
    probe_distances: tuple
    probe_x: float
    x_rest: float
    depth: float
    g: float
    still_level: float
    filter_time: float
    drift_time: float
    max_offset: float
    scan_top: float
    scan_bottom: float
    ds: float
    bound: tuple | None = None  # regular wave: (a_2, omega, phase, k, ramp_time)
    gain: float | None = None  # error -> velocity (1/s); None: sqrt(g/d)
    delay: float = 0.0  # the error's delay after the filters (s)

    def __post_init__(self):
        if self.gain is None:
            self.gain = math.sqrt(self.g / self.depth)
        self.history = deque()  # (t, high-passed error) over the last ``delay``
        self.low = 0.0  # LP(eta_M - eta_T)
        self.mean = 0.0  # the first high-pass's running mean of LP
        self.mean2 = 0.0  # the second's running mean of the first's output
        self.du = 0.0  # the correction held over the current step
        self.t_measured = -math.inf  # time of the last measurement
        self.started = False
        self.eta_measured = math.nan  # the last measurement and target, for the records
        self.eta_target = 0.0
        self.missed = 0  # steps where the probe line found no surface

    # -------------------------------------------------------------- the controller
    def target_elevation(self, t, distance):
        """eta_T at ``distance`` from the rest face: quadratic interpolation between the three
        predicted distances (exact for the linear variation the paddle's excursion makes)."""
        e = self.predictor.elevation_at(t)
        d0, d1, d2 = self.probe_distances
        s = (distance - d1) / (d2 - d1)
        eta = float(e[1] + 0.5 * s * (e[2] - e[0]) + 0.5 * s * s * (e[2] - 2.0 * e[1] + e[0]))
        if self.bound is not None:
            a2, omega, phase, k, ramp_time = self.bound
            r, _ = _ramp(t, ramp_time)
            eta += a2 * r * r * math.cos(2.0 * (omega * t + phase - k * distance))
        return eta

    def correction(self, t, eta_measured, eta_target, offset, dt_since):
        """The held correction ``Delta U`` (m/s) from one measurement at time t: updates the
        filters (first-order, exact exponential steps of ``dt_since``) and returns it.
        ``offset`` is ``X - X_T``. A NaN measurement (no surface on the probe line) keeps the
        filters as they are."""
        error = eta_measured - eta_target
        if math.isfinite(error):
            if not self.started:  # the first reading defines zero: the probe's bias is not a wave
                self.low = self.mean = error
                self.mean2 = 0.0
                self.started = True
            else:
                slow = 1.0 - math.exp(-dt_since / self.drift_time)
                self.low += (1.0 - math.exp(-dt_since / self.filter_time)) * (error - self.low)
                self.mean += slow * (self.low - self.mean)
                self.mean2 += slow * (self.low - self.mean - self.mean2)
        du = -self.gain * self.delayed(t, self.low - self.mean - self.mean2) \
            - offset / self.drift_time
        if abs(offset) >= self.max_offset and du * offset > 0.0:
            du = 0.0  # at the limit the correction may only pull back
        return du

    def delayed(self, t, value):
        """``value`` (the filtered error at t) as it was ``delay`` ago: linear interpolation in
        the history of the measurements (once per step), 0 before the first. Without a delay,
        ``value`` itself."""
        if self.delay <= 0.0:
            return value
        history = self.history
        history.append((t, value))
        s = t - self.delay
        while len(history) > 1 and history[1][0] <= s:
            history.popleft()
        (t0, v0) = history[0]
        if s < t0:
            return 0.0
        (t1, v1) = history[1]
        return v0 + (v1 - v0) * (s - t0) / (t1 - t0)

    def motion(self, sim, t_new):
        """(displacement step from ``sim.paddle_x``, velocity at ``t_new``) for the step from
        ``sim.t`` to ``t_new``. The first call of a step measures (the cell list is current
        for the positions at ``sim.t`` there); later calls of the same step (the symplectic
        half and full steps) reuse the correction."""
        t = sim.t
        x_target, _ = self.target.state(t)
        offset = sim.paddle_x - x_target
        if t != self.t_measured:
            distance = self.probe_x + sim.paddle_x
            px = self.x_rest + distance
            eta_m = surface_height(sim.kernel, sim.x, sim.y, sim.mass, sim.rho, sim.h, sim.kind,
                                   sim.current_grid(), px, self.scan_top, self.scan_bottom,
                                   self.ds, sim.pressure) - self.still_level
            if not math.isfinite(eta_m):
                self.missed += 1
            eta_t = self.target_elevation(t, distance)
            dt_since = t - self.t_measured if self.started else 0.0
            self.du = self.correction(t, eta_m, eta_t, offset, dt_since)
            self.t_measured = t
            self.eta_measured, self.eta_target = eta_m, eta_t
        x_new, u_new = self.target.state(t_new)
        position = x_new + offset + self.du * (t_new - t)
        return position - sim.paddle_x, u_new + self.du

    def velocity(self, t):
        """The paddle's velocity now (for Eq. 12's moving-wall limit): target plus correction."""
        return float(self.target.velocity(t)) + self.du

    def acceleration(self, t):
        """The paddle's acceleration at t (adami walls): a central difference of ``velocity``,
        the correction held (its steps from one step to the next are left out)."""
        d = ACCELERATION_DT
        lo = max(t - d, 0.0)
        return (self.velocity(t + d) - self.velocity(lo)) / (t + d - lo)

    # -------------------------------------------------------------- checkpoints
    STATE = ("low", "mean", "mean2", "du", "t_measured", "started", "eta_measured", "eta_target",
             "missed")

    def state(self) -> dict:
        """The controller's own state, for the checkpoint (``absorber_`` keys)."""
        state = {f"absorber_{k}": np.array(float(getattr(self, k))) for k in self.STATE}
        state["absorber_history"] = np.array(self.history, dtype=float).reshape(-1, 2)
        return state

    def load_state(self, state) -> None:
        for k in self.STATE:
            value = float(state[f"absorber_{k}"])
            setattr(self, k, bool(value) if k == "started" else int(value) if k == "missed"
                    else value)
        history = state["absorber_history"] if "absorber_history" in state else ()
        self.history = deque((float(t), float(v)) for t, v in history)


def absorber_for(case, scene, target):
    """The case's ``Absorber`` (defaults of ``schema.Absorption`` filled in), or None."""
    ab = case.absorption
    if ab is None or target is None:
        return None
    from sphwave_cli.case.derived import absorption_period, absorption_probe_x, design_period
    from sphwave_cli.wavemaker.prediction import LinearPrediction
    from sphwave_cli.wavemaker.signals import RegularSignal
    from sphwave_cli.wavemaker.theory import piston_transfer, stokes_second_harmonic, wavenumber

    depth, g = scene.derived.paddle_depth, scene.derived.g
    probe_x = absorption_probe_x(case, scene.derived)
    drift = ab.drift_time if ab.drift_time is not None else DRIFT_PERIODS * design_period(case)
    # eta_T is interpolated between three fixed distances (independent of the run's end time,
    # so that a resumed run sees the same target); beyond them it is extrapolated
    distances = (0.5 * probe_x, probe_x, 1.5 * probe_x)
    predictor = LinearPrediction(target, depth, distances, g=g)
    level = scene.derived.still_water_level
    filter_time = probe_x / math.sqrt(g * depth)
    period = absorption_period(case)
    gain, delay = controller_tuning(ab.gain, ab.phase, period, depth, g, probe_x, filter_time,
                                    drift)
    bound = None
    if isinstance(target, RegularSignal) and target.order == 2:
        first = target.linear_part()
        k = wavenumber(first.omega, depth, g)
        height = 2.0 * first.amplitude * piston_transfer(k * depth)
        bound = (stokes_second_harmonic(height, k * depth, k), first.omega, first.phase, k,
                 first.ramp_time)
    return Absorber(target=target, predictor=predictor, probe_distances=distances,
                    probe_x=probe_x, x_rest=case.wavemaker.x0, depth=depth, g=g,
                    still_level=level, filter_time=filter_time,
                    drift_time=drift, max_offset=max_offset(case, target),
                    scan_top=level + SCAN_DEPTH_FRACTION * depth,
                    scan_bottom=max(level - SCAN_DEPTH_FRACTION * depth, scene.bed_y),
                    ds=0.25 * scene.derived.dx, bound=bound, gain=gain, delay=delay)


def filters_response(omega, filter_time, drift_time) -> complex:
    """The filters' steady response at omega: one first-order low-pass (``filter_time``) and
    two first-order high-passes (``drift_time``) in cascade."""
    high = 1j * omega * drift_time / (1.0 + 1j * omega * drift_time)
    return high * high / (1.0 + 1j * omega * filter_time)


def controller_tuning(gain_mode, phase_mode, period, depth, g, probe_x, filter_time,
                      drift_time):
    """(gain in 1/s, delay in s) of the correction, from ``absorption.gain`` and ``.phase``.

    A wave coming back, ``a e^{i omega t}`` at the face, is seen at the probe ``probe_x`` ahead
    of it ``k probe_x`` earlier in phase; to let it through, the face must move at
    ``omega / T(kd)`` times it (``theory.piston_transfer``: the stroke-to-height ratio of a
    piston's progressive wave). 'design' makes both exact at ``period``: the gain divides by
    the filters' amplitude there, and the delay makes up the phase the filters' own lag leaves
    short of ``k probe_x`` (never negative: the low-pass lags by less than the travel time,
    ``filter_time`` being the travel time of the long wave, which is faster). 'shallow' and
    'lowpass' are long-wave theory: the gain sqrt(g/d), no delay."""
    from sphwave_cli.wavemaker.theory import piston_transfer, wavenumber

    if gain_mode == "shallow" and phase_mode == "lowpass":
        return math.sqrt(g / depth), 0.0
    omega = 2.0 * math.pi / period
    k = wavenumber(omega, depth, g)
    response = filters_response(omega, filter_time, drift_time)
    gain = (omega / piston_transfer(k * depth) / abs(response) if gain_mode == "design"
            else math.sqrt(g / depth))
    delay = (max(k * probe_x + math.atan2(response.imag, response.real), 0.0) / omega
             if phase_mode == "design" else 0.0)
    return gain, delay


def predicted_reflection(omega, gain, delay, depth, g, probe_x, filter_time, drift_time):
    """The fraction of a wave coming back that the controlled paddle sends back, by linear
    theory (the far field: no evanescent modes, the probe's distance fixed). With the correction
    ``Delta U = -G F(omega) e^{-i omega delay} eta_M`` and ``eta_M = a (e^{ikp} + R e^{-ikp})``
    at the probe, and the face sending back the whole wave plus what its velocity radiates,
    ``R a = a + Delta U T(kd) / omega``:

    ``R = (1 - z e^{ikp}) / (1 + z e^{-ikp})``, ``z = G F e^{-i omega delay} T(kd) / omega``."""
    from sphwave_cli.wavemaker.theory import piston_transfer, wavenumber

    k = wavenumber(omega, depth, g)
    z = (gain * filters_response(omega, filter_time, drift_time)
         * complex(math.cos(omega * delay), -math.sin(omega * delay))
         * piston_transfer(k * depth) / omega)
    phase = complex(math.cos(k * probe_x), math.sin(k * probe_x))
    return abs((1.0 - z * phase) / (1.0 + z * phase.conjugate()))
