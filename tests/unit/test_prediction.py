"""The wave theory behind the flume laboratory and the linear prediction of every gauge.

Every expected number is computed here independently of the code under test: closed forms,
limits, scipy's root finder, direct sums of the components, or a quadrature of the mode
expansion.
"""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from sphwave_cli.wavemaker.prediction import LinearPrediction
from sphwave_cli.wavemaker.signals import RegularSignal, SeriesSignal, SpectrumSignal
from sphwave_cli.wavemaker.theory import (
    MADSEN_LIMIT,
    evanescent_wavenumbers,
    group_speed,
    madsen_second_order_amplitude,
    madsen_validity,
    piston_evanescent_transfer,
    piston_transfer,
    stokes_second_harmonic,
    wavenumber,
)

G = 9.81
D = 0.5  # the regular case: d = 0.5 m, T = 1.5 s
T = 1.5
OMEGA = 2 * math.pi / T


def k_of(omega, d=D):
    """Dispersion relation by scipy's brentq (independent of the Newton solver)."""
    return brentq(lambda k: G * k * math.tanh(k * d) - omega ** 2, 1e-9, 1e4, xtol=1e-15)


# ----------------------------------------------------------------------------- theory

def test_evanescent_roots_solve_the_imaginary_dispersion_relation():
    kn = evanescent_wavenumbers(np.array([OMEGA, 2.0]), D, 12)
    assert kn.shape == (2, 12)
    for row, om in zip(kn, (OMEGA, 2.0)):
        for n, k in enumerate(row, start=1):
            ref = brentq(lambda x: x * math.tan(x) + om ** 2 * D / G,
                         (n - 0.5) * math.pi + 1e-12, n * math.pi, xtol=1e-15) / D
            assert k == pytest.approx(ref, rel=1e-12)
    # omega = 0: the roots are n pi / d
    np.testing.assert_allclose(evanescent_wavenumbers(0.0, D, 3), [math.pi / D * n for n in (1, 2, 3)])


def test_piston_modes_reproduce_the_uniform_paddle_velocity():
    """The progressive wave and the evanescent modes, whose surface amplitudes per unit paddle
    displacement are i T and T_n, must add up at the paddle face to the piston's velocity,
    the same at every depth (the boundary condition they are derived from). Velocities from
    the surface amplitudes by linear theory's potential, summed over 400 modes; checked below
    the surface corner, where the mode sum converges."""
    a = 1.0  # paddle displacement amplitude: U = i omega a
    k = k_of(OMEGA)
    eta0 = 1j * piston_transfer(k * D) * a
    kn = evanescent_wavenumbers(OMEGA, D, 400)
    etan = piston_evanescent_transfer(kn * D) * a
    z = np.linspace(-0.9 * D, -0.3 * D, 7)
    # phi = B cosh k (d + z) e^{-ikx}: eta = -(i omega / g) B cosh kd; u = -ik B cosh k (d + z)
    b0 = 1j * G * eta0 / (OMEGA * math.cosh(k * D))
    u = -1j * k * b0 * np.cosh(k * (D + z))
    # phi_n = B_n cos k_n (d + z) e^{-k_n x}: eta = -(i omega / g) B_n cos k_n d
    bn = 1j * G * etan / (OMEGA * np.cos(kn * D))
    u = u + np.sum(-kn[None, :] * bn[None, :] * np.cos(kn[None, :] * (D + z[:, None])), axis=1)
    np.testing.assert_allclose(u, 1j * OMEGA * a, rtol=2e-3)


def test_group_speed_limits_and_derivative():
    om = np.array([0.05, OMEGA, 30.0])
    cg = group_speed(om, D)
    assert cg[0] == pytest.approx(math.sqrt(G * D), rel=1e-3)  # shallow
    assert cg[2] == pytest.approx(G / (2 * 30.0), rel=1e-6)  # deep
    h = 1e-6
    assert cg[1] == pytest.approx(2 * h / (k_of(OMEGA + h) - k_of(OMEGA - h)), rel=1e-7)
    assert group_speed(0.0, D) == pytest.approx(math.sqrt(G * D))


def test_madsen_amplitude_against_the_formula_and_its_limit():
    """A_2 = H^2 / (32 d) (3 cosh kd / sinh^3 kd - 2 / m1), m1 = 4 sinh^2 kd / (sinh 2kd +
    2kd) (Madsen 1971; DualSPHysics), evaluated here with math's hyperbolic functions; in
    shallow water it tends to 3 H^2 / (32 k^3 d^4)."""
    for kd, h in ((0.3, 0.05), (1.1115, 0.1082), (2.5, 0.2)):
        m1 = 4 * math.sinh(kd) ** 2 / (math.sinh(2 * kd) + 2 * kd)
        ref = h ** 2 / (32 * D) * (3 * math.cosh(kd) / math.sinh(kd) ** 3 - 2 / m1)
        assert madsen_second_order_amplitude(h, kd, D) == pytest.approx(ref, rel=1e-12)
    kd, h = 1e-3, 1e-3
    assert madsen_second_order_amplitude(h, kd, D) == pytest.approx(
        3 * h ** 2 / (32 * (kd / D) ** 3 * D ** 4), rel=1e-5)


def test_madsen_validity_of_the_shipped_regular_wave():
    """H L^2 / d^3 = 6.9 against the limit 8 pi^2 / 3 = 26.3 (docs: wave-fidelity notes)."""
    k = k_of(OMEGA)
    h = 0.1 * piston_transfer(k * D)
    assert madsen_validity(h, 2 * math.pi / k, D) == pytest.approx(6.92, abs=0.01)
    assert MADSEN_LIMIT == pytest.approx(26.32, abs=0.01)


def test_stokes_second_harmonic_limits():
    k = 3.0
    # deep water: a_2 = k a^2 / 2 with a = H / 2
    assert stokes_second_harmonic(0.1, 40.0, k) == pytest.approx(k * 0.05 ** 2 / 2, rel=1e-9)
    # 13.6 % of the first harmonic in the shipped regular case
    kk = k_of(OMEGA)
    h = 0.1 * piston_transfer(kk * D)
    assert stokes_second_harmonic(h, kk * D, kk) / (h / 2) == pytest.approx(0.136, abs=0.002)


def test_madsen_signal_adds_the_second_harmonic_in_phase():
    sig = RegularSignal.from_stroke(0.1, T, D, ramp_time=0.0, order=2)
    a2 = madsen_second_order_amplitude(0.1 * piston_transfer(k_of(OMEGA) * D), k_of(OMEGA) * D, D)
    t = np.linspace(0.0, 3.0, 301)
    np.testing.assert_allclose(sig.position(t), 0.05 * np.sin(OMEGA * t) + a2 * np.sin(2 * OMEGA * t),
                               atol=1e-15)
    np.testing.assert_allclose(sig.velocity(t), 0.05 * OMEGA * np.cos(OMEGA * t)
                               + 2 * OMEGA * a2 * np.cos(2 * OMEGA * t), atol=1e-14)
    assert sig.max_omega == 2 * OMEGA and sig.order == 2
    first = sig.linear_part()
    assert first.second_harmonic == 0.0 and first.amplitude == sig.amplitude


# ----------------------------------------------------------------------------- prediction

@pytest.mark.parametrize("phase", [0.0, 1.0])
def test_regular_signal_gives_the_closed_form(phase):
    """Far from the paddle (3 and 8 depths) and after the ramp's transient, a paddle
    A sin(omega t + phi) makes eta = T(kd) A cos(omega t + phi - k x)."""
    amp, ramp_time = 0.05, 3.0
    sig = RegularSignal(amp, T, ramp_time, phase=phase)
    x = np.array([1.5, 4.0])
    pred = LinearPrediction(sig, D, x)
    t = np.linspace(0.0, 40.0, 4001)
    eta = pred.elevation(t)
    k = k_of(OMEGA)
    a = piston_transfer(k * D) * amp
    for j, xj in enumerate(x):
        late = t > ramp_time + xj / group_speed(OMEGA, D) + 8.0
        exact = a * np.cos(OMEGA * t[late] + phase - k * xj)
        assert np.abs(eta[late, j] - exact).max() < 5e-4 * a


def test_spectrum_variance_is_the_sum_of_the_component_energies():
    """Over a long record (40 repeat periods), after the ramp's transient and the slowest
    component have passed, the variance of the predicted gauge is sum_n a_n^2 / 2, a_n the
    elevation amplitudes of the JONSWAP components (the spectrum's m0): each paddle component
    X_n went through the transfer function and came out at a_n."""
    sig = SpectrumSignal(hs=0.1, tp=1.5, depth=D, n_components=32, seed=3)
    x = 3.0
    pred = LinearPrediction(sig, D, [x])
    t0 = sig.ramp_time + x / group_speed(sig.omegas[-1], D) + 10.0
    t = t0 + np.arange(0.0, 40 * sig.repeat_period, 0.03)
    eta = pred.elevation(t)[:, 0]
    m0 = 0.5 * np.sum(sig.amplitudes ** 2)
    assert np.var(eta) == pytest.approx(m0, rel=2e-3)
    assert m0 == pytest.approx(0.1 ** 2 / 16, rel=1e-3)
    # and the record is the sum of the components, each with its own wavenumber
    k = np.array([k_of(w) for w in sig.omegas])
    direct = np.cos(np.outer(t[:2000], sig.omegas) + sig.phases - k * x) @ sig.amplitudes
    assert np.abs(eta[:2000] - direct).max() < 1e-3 * math.sqrt(m0)


def test_the_front_arrives_causally():
    """The ramped wave's front, against one zero-padded FFT of 2^21 samples of the whole
    motion (the transform done the plain way, here): the blocks wrap nothing around and ring
    nowhere. Potential theory is not strictly causal (the water is incompressible), but well
    before the long-wave front x / sqrt(g d) nothing has arrived, and the full wave comes with
    the group speed."""
    sig = RegularSignal(0.05, T, 1.5)
    x = 6.0
    pred = LinearPrediction(sig, D, [x], evanescent_modes=0)
    t = np.linspace(0.0, 20.0, 2001)
    eta = pred.elevation(t)[:, 0]
    a = piston_transfer(k_of(OMEGA) * D) * 0.05
    # the reference: one long FFT, the same transfer i T(kd) e^{-ikx} and the same taper
    dt, n = pred.dt, 1 << 21
    disp = sig.position(np.arange(n) * dt)
    disp[np.arange(n) * dt > 40.0] = 0.0  # the motion after 40 s cannot reach t <= 20 s at x
    om = 2 * math.pi * np.fft.rfftfreq(n, dt)
    wa, wb = 0.5 * pred.omega_cut, pred.omega_cut
    weight = np.clip(0.5 * (1 + np.cos(math.pi * (om - wa) / (wb - wa))), 0, 1)
    weight[om <= wa], weight[om >= wb], weight[0] = 1.0, 0.0, 0.0
    keep = weight > 0
    k = np.zeros_like(om)
    k[keep] = [k_of(w) for w in om[keep]] if keep.sum() < 3000 else wavenumber(om[keep], D)
    f = np.where(keep, 1j * piston_transfer(k * D) * np.exp(-1j * k * x) * weight, 0.0)
    ref = np.fft.irfft(f * np.fft.rfft(disp), n=n)
    ref_t = np.interp(t, np.arange(n) * dt, ref)
    assert np.abs(eta - ref_t).max() < 5e-4 * a
    assert np.abs(eta[t < 0.5 * x / math.sqrt(G * D)]).max() < 1e-3 * a
    assert np.abs(eta[t < x / math.sqrt(G * D)]).max() < 1e-2 * a
    assert np.abs(eta[t < 0.6 * x / group_speed(OMEGA, D)]).max() < 0.05 * a
    late = t > 1.5 + x / group_speed(OMEGA, D) + 5.0  # the short ramp's dispersed tail: 5 %
    assert np.abs(eta[late]).max() == pytest.approx(a, rel=0.05)


def test_blocks_make_the_same_numbers_whatever_is_asked():
    """The overlap-save blocks depend on the signal alone: the values at given times are
    bit for bit the same whether a short or a long record is asked for, in any order."""
    sig = RegularSignal(0.05, T, 2.0)
    a = LinearPrediction(sig, D, [1.5, 2.5])
    b = LinearPrediction(sig, D, [1.5, 2.5])
    t = np.linspace(0.1, 9.0, 500)
    long = b.elevation(np.linspace(0.0, 300.0, 30001))
    assert long.shape == (30001, 2)
    np.testing.assert_array_equal(a.elevation(t), b.elevation(t))
    assert a.n_block < 30000  # several blocks were used
    # the one-time path (the absorbing paddle's) gives the same numbers, across a block edge
    edge = a.n_block * a.dt
    for ti in (t[7], edge - 0.3 * a.dt, edge + 0.2 * a.dt, 0.0):
        np.testing.assert_array_equal(a.elevation_at(ti), a.elevation([ti])[0])


def test_evanescent_modes_near_the_paddle():
    """A quarter depth from the paddle the standing modes add sum_n T_n a e^{-k_n x} (in
    phase with the displacement) to the progressive wave: the prediction with and without
    them differs by that sum, computed here from scipy's roots."""
    amp = 0.05
    sig = RegularSignal(amp, T, 2.0)
    x = 0.25 * D
    with_modes = LinearPrediction(sig, D, [x])
    without = LinearPrediction(sig, D, [x], evanescent_modes=0)
    t = np.linspace(10.0, 13.0, 301)
    diff = with_modes.elevation(t)[:, 0] - without.elevation(t)[:, 0]
    total = 0.0
    for n in range(1, 41):
        kn = brentq(lambda q: q * math.tan(q) + OMEGA ** 2 * D / G,
                    (n - 0.5) * math.pi + 1e-12, n * math.pi, xtol=1e-15) / D
        total += 4 * math.sin(kn * D) ** 2 / (2 * kn * D + math.sin(2 * kn * D)) * math.exp(-kn * x)
    np.testing.assert_allclose(diff, total * amp * np.sin(OMEGA * t), atol=2e-4 * total * amp + 1e-9)
    assert total > 0.02  # not negligible there


def test_a_held_offset_makes_no_steady_wave():
    """A series paddle that moves 5 cm forward and stays: the long wave of the move passes
    and the surface returns to rest (the zero-frequency bin carries no wave)."""
    t = np.linspace(0.0, 4.0, 81)
    x = 0.05 * np.clip((t - 1.0) / 2.0, 0.0, 1.0) ** 2 * (3 - 2 * np.clip((t - 1.0) / 2.0, 0.0, 1.0))
    sig = SeriesSignal(t, x)
    pred = LinearPrediction(sig, D, [2.0], omega_cut=20.0)
    tt = np.linspace(0.0, 200.0, 4001)
    eta = pred.elevation(tt)[:, 0]
    assert np.abs(eta).max() > 5e-3  # the move made a wave
    assert np.abs(eta[tt > 120.0]).max() < 1e-3 * np.abs(eta).max()


def test_second_order_paddle_is_predicted_by_its_first_order_part():
    sig = RegularSignal.from_stroke(0.1, T, D, ramp_time=2.0, order=2)
    first = RegularSignal(0.05, T, 2.0)
    t = np.linspace(0.0, 12.0, 601)
    np.testing.assert_array_equal(LinearPrediction(sig, D, [2.0]).elevation(t),
                                  LinearPrediction(first, D, [2.0]).elevation(t))


def test_points_behind_the_paddle_are_refused():
    with pytest.raises(ValueError, match="in front of the paddle"):
        LinearPrediction(RegularSignal(0.05, T, 1.0), D, [1.0, -0.5])


def test_a_gauge_over_the_beach_gets_no_prediction_but_keeps_its_column():
    """The run's prediction file keeps the layout of the gauges: a gauge over the 1:10 beach
    (x = 8 m, 0.2 m above the bed) is NaN, the others are the prediction at their x."""
    from pathlib import Path

    from sphwave_cli.case import load_case
    from sphwave_cli.setup.wavemaker import case_prediction, predict_case_gauges

    cases = Path(__file__).resolve().parents[2] / "cases"
    case = load_case(cases / "regular_wave.toml", ["gauges.elevation_x=[1.5, 8.0, 2.0]"])
    t = np.linspace(0.0, 13.0, 131)
    xs, eta = predict_case_gauges(case, cases, t)
    assert xs == [1.5, 8.0, 2.0] and np.isnan(eta[:, 1]).all()
    pred, _ = case_prediction(case, cases, [1.5, 2.0])
    np.testing.assert_array_equal(eta[:, [0, 2]], pred.elevation(t))
    with pytest.raises(ValueError, match="over a wall polyline"):
        case_prediction(case, cases)
