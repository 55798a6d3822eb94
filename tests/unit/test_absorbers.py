"""The flume's two absorbers on their own: the damping zone's relaxation kernel, and the active
absorption controller's logic (no SPH run: the measured elevation is handed to it)."""
import math

import numpy as np
import pytest

from sphwave_cli.solver.absorption import Absorber
from sphwave_cli.solver.damping import relax_velocity
from sphwave_cli.wavemaker.prediction import LinearPrediction
from sphwave_cli.wavemaker.signals import RegularSignal

G = 9.81
D = 0.5


# ----------------------------------------------------------------------------- damping zone

def test_uniform_velocity_decays_analytically_inside_the_zone_only():
    """u_n = u_0 (1 + dt beta(x))^{-n}, beta = strength ((x - x0) / L)^2 capped at strength:
    exactly, particle by particle; nothing moves outside the zone, walls are left alone, and
    Verlet's second chain decays alike."""
    x = np.linspace(0.0, 10.0, 101)
    kind = np.zeros(len(x), dtype=np.int64)
    kind[::10] = 1  # wall particles, even inside the zone
    vx, vy = np.full(len(x), 0.3), np.full(len(x), -0.1)
    vx2, vy2 = vx.copy(), vy.copy()
    x0, length, strength, dt, n = 6.0, 2.5, 10.0, 4e-4, 1000
    for _ in range(n):
        relax_velocity(kind, x, vx, vy, vx2, vy2, x0, length, strength, dt, True)
    s = np.clip((x - x0) / length, 0.0, 1.0)
    factor = (1.0 + dt * strength * s ** 2) ** -n
    fluid = kind == 0
    np.testing.assert_allclose(vx[fluid], 0.3 * factor[fluid], rtol=1e-12)
    np.testing.assert_allclose(vy[fluid], -0.1 * factor[fluid], rtol=1e-12)
    np.testing.assert_array_equal(vx2, vx)
    np.testing.assert_array_equal(vx[x <= x0], 0.3)
    np.testing.assert_array_equal(vx[~fluid], 0.3)
    # beyond the ramp the full rate: e^{-strength t} to first order in dt (x = 9.9 m)
    assert vx[-2] == pytest.approx(0.3 * math.exp(-strength * n * dt), rel=1e-2)


def test_damping_zone_can_leave_the_vertical_velocity_and_skip_a_chain():
    x = np.array([7.0, 9.0])
    kind = np.zeros(2, dtype=np.int64)
    vx, vy = np.ones(2), np.ones(2)
    relax_velocity(kind, x, vx, vy, None, None, 6.0, 2.0, 4.0, 0.01, False)
    np.testing.assert_array_equal(vy, 1.0)
    np.testing.assert_allclose(vx, [1 / (1 + 0.01 * 4.0 * 0.25), 1 / (1 + 0.01 * 4.0)])


# ----------------------------------------------------------------------------- absorption

def make_absorber(**changes):
    target = RegularSignal(0.05, 1.5, 0.0)
    probe = 0.1
    values = dict(target=target, predictor=LinearPrediction(target, D, (0.05, 0.1, 0.15)),
                  probe_distances=(0.05, 0.1, 0.15), probe_x=probe, x_rest=0.0, depth=D, g=G,
                  still_level=D, filter_time=probe / math.sqrt(G * D), drift_time=15.0,
                  max_offset=0.05, scan_top=0.8, scan_bottom=0.2, ds=0.01)
    values.update(changes)
    return Absorber(**values)


def test_no_correction_when_the_measurement_is_the_target():
    ab = make_absorber()
    dt = 1e-3
    for i in range(3000):
        t = i * dt
        target = ab.target_elevation(t, 0.1)
        assert ab.correction(t, target, target, 0.0, dt if i else 0.0) == 0.0


def test_a_reflected_wave_gives_the_analytic_correction():
    """eta_M - eta_T = a cos(omega t) (a wave coming back): once the filters have settled the
    correction is -sqrt(g/d) times the steady response of a first-order low-pass (tau_f) and
    two first-order high-passes (tau_d) to it, amplitude a / sqrt(1 + (w tau_f)^2) * (w tau_d /
    sqrt(1 + (w tau_d)^2))^2, phase -atan(w tau_f) + 2 (pi/2 - atan(w tau_d)) (with the exact
    exponential update over steps of 0.2 ms, within 2e-3)."""
    tau_f, tau_d = 0.05, 5.0
    ab = make_absorber(filter_time=tau_f, drift_time=tau_d)
    a, w, dt = 0.01, 2 * math.pi / 1.5, 2e-4
    t = np.arange(0.0, 60.0, dt)
    du = np.empty(len(t))
    for i, ti in enumerate(t):
        du[i] = ab.correction(ti, a * math.cos(w * ti), 0.0, 0.0, dt if i else 0.0)
    late = t > 50.0
    hp = w * tau_d / math.sqrt(1 + (w * tau_d) ** 2)  # one first-order high-pass; two in cascade
    gain = math.sqrt(G / D) * a / math.sqrt(1 + (w * tau_f) ** 2) * hp ** 2
    phase = -math.atan(w * tau_f) + 2 * (math.pi / 2 - math.atan(w * tau_d))
    expected = -gain * np.cos(w * t[late] + phase)
    assert np.abs(du[late] - expected).max() < 2e-3 * gain


def test_a_steadily_growing_bias_does_not_make_the_paddle_wander():
    """The probe's reading drifting at 1 mm/s (a disordering surface layer) with nothing
    coming back: the second-order high-pass passes no ramp, so the correction dies away and
    the offset it left is pulled back by the drift term (a first-order high-pass would hold a
    correction of sqrt(g/d) * slope * tau_d and the paddle would run to its limit)."""
    ab = make_absorber(drift_time=3.0, max_offset=1.0)
    e, dt = 0.0, 1e-3
    for i in range(60000):
        e += ab.correction(i * dt, 1e-3 * i * dt, 0.0, e, dt if i else 0.0) * dt
    assert abs(e) < 1e-4


def test_drift_correction_pulls_the_paddle_back_to_its_target():
    """With nothing measured the offset X - X_T obeys dE/dt = -E / tau_d: E = E0 e^{-t/tau_d}
    (integrated here with the held correction, steps of 1 ms)."""
    ab = make_absorber(drift_time=2.0, max_offset=1.0)
    e, dt = 0.03, 1e-3
    for i in range(4000):
        e += ab.correction(i * dt, 0.0, 0.0, e, dt if i else 0.0) * dt
    assert e == pytest.approx(0.03 * math.exp(-4.0 / 2.0), rel=2e-3)


def test_the_offset_limit_lets_the_correction_only_pull_back():
    ab = make_absorber(max_offset=0.02, drift_time=1e9)
    ab.correction(0.0, 0.0, 0.0, 0.0, 0.0)  # the first reading sets the zero
    ab.low = 0.01  # as if a wave came back: the raw correction is negative
    assert ab.correction(0.0, 0.01, 0.0, 0.0, 0.0) < 0.0
    assert ab.correction(0.0, 0.01, 0.0, -0.02, 0.0) == 0.0  # at -max: no further back
    assert ab.correction(0.0, -0.05, 0.0, 0.021, 1.0) == 0.0  # beyond +max: no further out
    assert ab.correction(0.0, 0.05, 0.0, 0.021, 1.0) < 0.0  # but back in, yes


def test_the_first_reading_is_the_zero_and_the_state_round_trips():
    ab = make_absorber()
    assert ab.correction(0.0, 0.004, 0.0, 0.0, 0.0) == 0.0  # a probe bias is not a wave
    for i in range(1, 50):
        ab.correction(i * 1e-3, 0.004 + 0.01 * math.sin(i / 7), 0.0, 0.001, 1e-3)
    state = ab.state()
    other = make_absorber()
    other.load_state(state)
    for k in Absorber.STATE:
        np.testing.assert_equal(getattr(other, k), getattr(ab, k))
    assert other.correction(0.05, 0.003, 0.0, 0.001, 1e-3) == ab.correction(0.05, 0.003, 0.0, 0.001, 1e-3)


def test_target_elevation_interpolates_in_distance_and_adds_the_bound_harmonic():
    ab = make_absorber()
    t = 7.3
    e = ab.predictor.elevation([t])[0]
    assert ab.target_elevation(t, 0.1) == pytest.approx(e[1], abs=1e-15)
    assert ab.target_elevation(t, 0.15) == pytest.approx(e[2], abs=1e-15)
    mid = ab.target_elevation(t, 0.125)
    assert min(e[1], e[2]) - 1e-4 <= mid <= max(e[1], e[2]) + 1e-4
    bound = make_absorber(bound=(0.007, 2.0, 0.3, 2.2, 0.0))
    assert bound.target_elevation(t, 0.1) - ab.target_elevation(t, 0.1) == pytest.approx(
        0.007 * math.cos(2 * (2.0 * t + 0.3 - 2.2 * 0.1)), abs=1e-15)


# ----------------------------------------------------------------------------- the loop's tuning

def _loop_reflection(ab, period, probe, cycles=40):
    """The controller in a linear flume of its own, no SPH: a wave ``cos(omega t)`` comes back
    to the face; the face sends back the whole of it plus what its correction radiates,
    ``eta_out(0, t) = eta_in(0, t) + (T(kd) / omega) Delta U(t)`` (a piston's progressive wave,
    in phase with its velocity); the probe sees ``eta_in`` ``probe / c`` early and
    ``eta_out`` ``probe / c`` late. Returns |eta_out| over the last 10 periods (least
    squares), the paddle's reflection coefficient."""
    from sphwave_cli.wavemaker.theory import piston_transfer, wavenumber

    w = 2 * math.pi / period
    k = wavenumber(w, D, G)
    transfer, travel, dt = piston_transfer(k * D), probe / (w / k), 2e-4
    t = np.arange(0.0, cycles * period, dt)
    out = np.zeros(len(t))
    lag = travel / dt
    for i, ti in enumerate(t):
        j = i - lag  # eta_out at the face, probe / c ago (0 before the start)
        j0 = math.floor(j)
        late = 0.0 if j0 < 0 else out[j0] + (j - j0) * (out[j0 + 1] - out[j0]) if j0 + 1 < i \
            else out[j0]
        du = ab.correction(ti, math.cos(w * (ti + travel)) + late, 0.0, 0.0, dt if i else 0.0)
        out[i] = math.cos(w * ti) + transfer / w * du
    last = t > (cycles - 10) * period
    basis = np.column_stack([np.cos(w * t[last]), np.sin(w * t[last])])
    coef, *_ = np.linalg.lstsq(basis, out[last], rcond=None)
    return float(np.hypot(*coef))


@pytest.mark.parametrize("probe", [0.2, 0.4])
def test_design_tuning_lets_a_returning_wave_through_and_the_linear_theory_holds(probe):
    """At the design period the 'design' gain and delay absorb a returning wave in the loop
    (< 1 %), where long-wave theory sends back 7 % with the probe at 0.4 d and 20 % at 0.8 d
    (kd = 1.11, T = 1.5 s): the low-pass lags 37 degrees where the travel takes 51 (0.8 d).
    ``predicted_reflection`` (frequency domain) matches the loop run in time for every
    combination of the two switches, within 0.005."""
    from sphwave_cli.solver.absorption import controller_tuning, predicted_reflection

    period = 1.5
    tau_f, tau_d = probe / math.sqrt(G * D), 10 * period
    found = {}
    for gain, phase in (("shallow", "lowpass"), ("design", "lowpass"), ("shallow", "design"),
                        ("design", "design")):
        g_, delay = controller_tuning(gain, phase, period, D, G, probe, tau_f, tau_d)
        ab = make_absorber(probe_x=probe, filter_time=tau_f, drift_time=tau_d, gain=g_,
                           delay=delay, max_offset=1.0)
        found[gain, phase] = r = _loop_reflection(ab, period, probe)
        assert r == pytest.approx(predicted_reflection(2 * math.pi / period, g_, delay, D, G,
                                                       probe, tau_f, tau_d), abs=5e-3)
    assert found["design", "design"] < 0.01
    assert found["shallow", "lowpass"] == pytest.approx(0.072 if probe == 0.2 else 0.197,
                                                        abs=0.01)


def test_the_shallow_lowpass_tuning_is_long_wave_theory_and_the_delay_never_negative():
    """'shallow' + 'lowpass' is sqrt(g/d) with no delay (the controller before the tuning);
    in shallow water the design gain tends to sqrt(g/d) and the delay to the travel time
    probe / sqrt(g d) less the low-pass's own lag, which is positive at every period."""
    from sphwave_cli.solver.absorption import controller_tuning

    assert controller_tuning("shallow", "lowpass", None, D, G, 0.2, 0.09, 15.0) == \
        (math.sqrt(G / D), 0.0)
    gain, delay = controller_tuning("design", "design", 200.0, D, G, 0.2, 1e-6, 1e9)
    assert gain == pytest.approx(math.sqrt(G / D), rel=1e-4)
    assert delay == pytest.approx(0.2 / math.sqrt(G * D), rel=1e-3)
    for period in (0.6, 1.0, 1.5, 3.0, 10.0):
        assert controller_tuning("shallow", "design", period, D, G, 0.2,
                                 0.2 / math.sqrt(G * D), 10 * period)[1] > 0.0


def test_the_delay_history_round_trips_through_the_checkpoint():
    """A resumed controller with a delay gives the same corrections as one that ran on."""
    ab = make_absorber(delay=0.03)
    for i in range(200):
        ab.correction(i * 1e-3, 0.01 * math.sin(i / 9), 0.0, 0.0, 1e-3 if i else 0.0)
    other = make_absorber(delay=0.03)
    other.load_state(ab.state())
    for i in range(200, 260):
        args = (i * 1e-3, 0.01 * math.sin(i / 9), 0.0, 0.0, 1e-3)
        assert other.correction(*args) == ab.correction(*args)
