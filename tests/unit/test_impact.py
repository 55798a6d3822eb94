"""The impact-pressure measures (sphwave_cli/impact.py) on synthetic signals with known answers,
and the shipped experiment's numbers in the units the comparison uses."""
import math

import numpy as np
import pytest

from sphwave_cli.analysis.impact import first_impact_peak, lobovsky_h300, moving_average, resample

DT = 1e-5


def impact_signal(n, arrival, peak, decay, later, later_peak):
    """n samples DT apart: NaN before sample ``arrival``; there a jump to ``peak`` decaying with
    time constant ``decay`` (in samples) to 0.3 peak (the run-up's pressure); a second, larger
    strike ``later_peak`` from sample ``later`` on, 200 samples long (the fall-back)."""
    k = np.arange(n)
    p = np.full(n, np.nan)
    wet = k >= arrival
    p[wet] = 0.3 * peak + 0.7 * peak * np.exp(-(k[wet] - arrival) / decay)
    p[later:later + 200] = later_peak
    return k * DT, p


def test_first_impact_peak_is_the_jump_not_the_later_strike():
    t, p = impact_signal(100_000, arrival=40_000, peak=9000.0, decay=200, later=95_000,
                         later_peak=2e4)
    pk = first_impact_peak(t, p, threshold=300.0, window=0.1)
    assert pk.value == 9000.0
    assert pk.arrival == t[40_000] and pk.time == t[40_000]
    # a window reaching the fall-back takes it: the window is what keeps it out
    assert first_impact_peak(t, p, 300.0, window=0.6).value == 2e4


def test_first_impact_peak_starts_at_the_threshold():
    """A droplet that wets the face at a pressure below the threshold does not start the window;
    the peak of a rise that lasts longer than one sample is its top, not its first sample."""
    k = np.arange(60_000)
    t = k * DT
    p = np.full(len(k), np.nan)
    p[10_000:10_100] = 150.0  # a droplet, below 300 Pa
    ramp = slice(40_000, 40_500)  # a 5 ms rise to 6 kPa, then a plateau of 2 kPa
    p[ramp] = 6000.0 * (k[ramp] - 40_000) / 500
    p[40_500:] = 2000.0
    pk = first_impact_peak(t, p, threshold=300.0, window=0.05)
    assert pk.arrival == t[40_000 + 25]  # 6000 * 25 / 500 = 300
    assert pk.value == pytest.approx(6000.0 * 499 / 500, rel=1e-12)
    assert pk.time == t[40_499]
    never = first_impact_peak(t, p, threshold=1e4, window=0.05)
    assert math.isnan(never.value) and math.isnan(never.arrival)


def test_moving_average_of_a_short_pulse():
    """Evenly spaced samples, a window of 10.5 samples (11 samples: no sample on its edges):
    a pulse of 3 samples of height A averages to 3 A / 11 at its centre."""
    t = np.arange(1000) * DT
    p = np.zeros_like(t)
    p[500:503] = 7.0
    avg = moving_average(t, p, 10.5 * DT)
    assert avg.max() == pytest.approx(3 * 7.0 / 11, rel=1e-12)
    assert avg[501] == pytest.approx(3 * 7.0 / 11, rel=1e-12)
    assert avg[0] == 0.0 and avg[495] == pytest.approx(7.0 / 11, rel=1e-12)


def test_moving_average_of_a_triangle_peak():
    r"""A triangle P (1 - |t - t0| / T) averaged over a centred box of width w < 2T: at the apex
    P (1 - w / (4 T)). Sampled at dt = w / 1000, the box holds 1001 samples whose mean |t - t0| is
    (w / 4)(1 + dt / w): 6e-5 of the answer here; to 2e-4."""
    peak, half, w = 5.0, 4e-3, 1e-3
    t = np.arange(0, 0.02, w / 1000)
    p = peak * np.maximum(1 - np.abs(t - 0.01) / half, 0.0)
    assert np.nanmax(moving_average(t, p, w)) == pytest.approx(peak * (1 - w / (4 * half)), rel=2e-4)


def test_moving_average_leaves_a_straight_line_and_needs_a_wet_window():
    t = np.arange(200) * DT
    p = 3.0 + 2e3 * t
    inner = slice(10, 190)
    np.testing.assert_allclose(moving_average(t, p, 10.5 * DT)[inner], p[inner], rtol=1e-12)
    q = p.copy()
    q[:50] = np.nan  # not wet yet
    q[120] = np.nan  # a moment dry
    avg = moving_average(t, q, 10.5 * DT)
    assert np.isnan(avg[:55]).all() and np.isnan(avg[115:126]).all()
    np.testing.assert_allclose(avg[55:115], p[55:115], rtol=1e-12)
    np.testing.assert_allclose(avg[126:190], p[126:190], rtol=1e-12)


def test_resample_reads_a_line_at_the_new_rate():
    """Uneven samples of a straight line, read at 20 kHz: the line at k / 20 000 s."""
    rng = np.random.default_rng(3)
    t = np.sort(np.concatenate([[0.0, 0.01], rng.uniform(0.0, 0.01, 300)]))
    times, p = resample(t, 1.0 - 50.0 * t, 20_000)
    assert len(times) == 201 and times[-1] == pytest.approx(0.01, abs=1e-15)
    np.testing.assert_allclose(times, np.arange(201) / 20_000, atol=1e-15)
    np.testing.assert_allclose(p, 1.0 - 50.0 * times, rtol=1e-12)


def test_resample_misses_a_spike_between_its_samples():
    """A spike one fine sample wide, half-way between two 20 kHz marks, is lost; the peak at
    the experiment's rate is the value at the marks."""
    t = np.arange(101) * 5e-6  # 200 kHz over 0.5 ms
    p = np.ones_like(t)
    p[5] = 100.0  # t = 25 us, between the marks at 0 and 50 us
    _, q = resample(t, p, 20_000)
    assert q.max() == 1.0


def test_lobovsky_table_in_pascal():
    """The shipped Table 2 (H = 300 mm): four sensors at 3, 15, 30, 80 mm, in Pa (1 mbar =
    100 Pa); the lowest sensor's median 91.44 mbar within its band 75.06-130.98 mbar."""
    rows = lobovsky_h300()
    assert [r.sensor for r in rows] == [1, 2, 3, 4]
    np.testing.assert_allclose([r.y for r in rows], [0.003, 0.015, 0.030, 0.080])
    s1 = rows[0]
    assert (s1.p2_5, s1.median, s1.p97_5) == pytest.approx((7506.0, 9144.0, 13098.0))
    for r in rows:
        assert r.p2_5 < r.median < r.p97_5
    # the medians in units of rho g H (H = 0.3 m, rho = 1000): 3.1 at the bed to 1.0 at 80 mm
    assert rows[0].median / (1000 * 9.81 * 0.3) == pytest.approx(3.107, abs=1e-3)
    assert math.isclose(rows[3].median / (1000 * 9.81 * 0.3), 1.0245, abs_tol=1e-3)
