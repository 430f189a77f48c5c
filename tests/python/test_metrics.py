"""Unit tests of tools/mpsdem_metrics.py on synthetic curves with known answers."""
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools"))
from mpsdem_metrics import (best_time_shift, curve_errors, first_crossing, fit_damped_cosine, fit_slide_model, harmonic_heights, local_maxima, mean_period, peak, richardson, slide_model,  # noqa: E402
                            surface_rms)


class CurveErrors(unittest.TestCase):
    def test_identical_curves_have_zero_error(self):
        t = np.linspace(0, 1, 101)
        e = curve_errors(t, 1 + t ** 2, t[::10], 1 + t[::10] ** 2)
        self.assertAlmostEqual(e["rms"], 0.0, places=12)
        self.assertAlmostEqual(e["max"], 0.0, places=12)

    def test_constant_relative_offset(self):
        t = np.linspace(0, 2, 201)
        ref_t = np.array([0.5, 1.0, 1.5])
        e = curve_errors(t, 1.1 * (1 + t), ref_t, 1 + ref_t, instants=(1.0,))
        self.assertAlmostEqual(e["rms"], 0.1, places=9)
        self.assertAlmostEqual(e["max"], 0.1, places=9)
        self.assertAlmostEqual(e["at"][1.0], 0.1, places=9)

    def test_best_time_shift_recovers_a_delay(self):
        t = np.linspace(0, 3, 301)
        ref_t = np.linspace(0.5, 3, 11)
        ref_y = 1 + (ref_t - 0.2) ** 2  # the reference lags the simulation by 0.2
        d, e = best_time_shift(t, 1 + t ** 2, ref_t, ref_y, window=(0, 3), shifts=np.arange(0, 0.41, 0.01))
        self.assertAlmostEqual(d, 0.2, places=6)
        self.assertLess(e["max"], 1e-3)
        unshifted = curve_errors(t, 1 + t ** 2, ref_t, ref_y, window=(0, 3))
        self.assertGreater(unshifted["max"], 0.1)

    def test_window_and_absolute(self):
        t = np.linspace(0, 3, 301)
        y = np.where(t < 2, t, t + 1)  # off by one only after t = 2
        e = curve_errors(t, y, np.array([0.5, 1.0, 2.5]), np.array([0.5, 1.0, 2.5]), window=(0, 1.5), relative=False)
        self.assertEqual(e["n"], 2)
        self.assertAlmostEqual(e["max"], 0.0, places=12)
        e = curve_errors(t, y, np.array([0.5, 1.0, 2.5]), np.array([0.5, 1.0, 2.5]), relative=False)
        self.assertAlmostEqual(e["max"], 1.0, places=9)
        self.assertAlmostEqual(e["t_max"], 2.5)
        self.assertAlmostEqual(e["rms"], np.sqrt(1 / 3), places=9)


class DampedCosine(unittest.TestCase):
    def test_recovers_an_exact_curve(self):
        t = np.arange(0, 4.0 + 1e-9, 0.02)
        period, kept = 1.0031, 0.97
        y = np.exp(np.log(kept) * t / period) * 0.0105 * np.cos(2 * np.pi * t / period + 0.2) + 2e-4
        f = fit_damped_cosine(t, y, 0.95)  # a guess 5 % off, as from noisy crossings
        self.assertAlmostEqual(f["period"], period, places=9)
        self.assertAlmostEqual(f["kept"], kept, places=9)
        self.assertAlmostEqual(f["amplitude"], 0.0105, places=10)
        self.assertAlmostEqual(f["offset"], 2e-4, places=10)

    def test_decay_is_unbiased_by_noise(self):
        # noise a third of the amplitude at every sample: the decay within 0.5 % of the true one
        t = np.arange(0, 4.0 + 1e-9, 1e-3)
        y = 0.98 ** t * 0.01 * np.cos(2 * np.pi * t) + np.random.default_rng(7).normal(0, 0.003, len(t))
        f = fit_damped_cosine(t, y, 1.05)
        self.assertAlmostEqual(f["period"], 1.0, delta=2e-3)
        self.assertAlmostEqual(f["kept"], 0.98, delta=5e-3)
        self.assertAlmostEqual(f["rms_residual"], 0.003, delta=1e-4)

    def test_rejects_too_few_samples(self):
        with self.assertRaises(ValueError):
            fit_damped_cosine([0, 0.1, 0.2], [1, 0, -1], 0.4)


class HarmonicHeights(unittest.TestCase):
    def test_recovers_each_harmonic(self):
        t = np.arange(3.0, 5.0, 1e-3)
        y = 0.3 + 0.025 * np.cos(2 * np.pi * t + 0.4) + 0.004 * np.sin(4 * np.pi * t) + 0.001 * np.cos(6 * np.pi * t)
        f = harmonic_heights(t, y, 1.0)
        for got, want in zip(f["heights"], [0.05, 0.008, 0.002]):
            self.assertAlmostEqual(got, want, places=12)
        self.assertAlmostEqual(f["mean"], 0.3, places=12)

    def test_noise_raises_the_range_not_the_fit(self):
        # noise a sixth of the amplitude: the crest-to-trough range is 20 % high, the fit within 1 %
        t = np.arange(3.0, 5.0, 1e-3)
        y = 0.025 * np.sin(2 * np.pi * t) + np.random.default_rng(3).normal(0, 0.004, len(t))
        f = harmonic_heights(t, y, 1.0)
        self.assertAlmostEqual(f["heights"][0], 0.05, delta=5e-4)
        self.assertGreater(y.max() - y.min(), 1.2 * 0.05)
        self.assertAlmostEqual(f["rms_residual"], 0.004, delta=2e-4)

    def test_rejects_too_few_samples(self):
        with self.assertRaises(ValueError):
            harmonic_heights([0, 0.1, 0.2], [1, 0, -1], 1.0)


class Events(unittest.TestCase):
    def test_first_crossing_interpolates(self):
        self.assertAlmostEqual(first_crossing([0, 1, 2], [0, 0, 2], 1.0), 1.5)
        self.assertTrue(np.isnan(first_crossing([0, 1], [0, 0.5], 1.0)))
        self.assertEqual(first_crossing([0, 1, 2, 3], [0, 0, 1.0, 2], 1.0, interpolate=False), 3)

    def test_peak(self):
        t = np.linspace(0, 1, 1001)
        y = np.exp(-((t - 0.3) / 0.05) ** 2) + 0.5 * np.exp(-((t - 0.8) / 0.05) ** 2)
        v, tp = peak(t, y)
        self.assertAlmostEqual(v, 1.0, places=6)
        self.assertAlmostEqual(tp, 0.3, places=6)
        v, tp = peak(t, y, window=(0.6, 1.0))
        self.assertAlmostEqual(tp, 0.8, places=6)

    def test_local_maxima_of_a_noisy_damped_oscillation(self):
        t = np.linspace(0, 2, 4001)
        rng = np.random.default_rng(1)
        y = 0.04 + 0.005 * np.exp(-t) * np.cos(2 * np.pi * t / 0.4) + 1e-5 * rng.standard_normal(len(t))
        m = local_maxima(t, y, 0.05)
        self.assertEqual(len(m), 4)  # crests at 0.4, 0.8, 1.2, 1.6 (0 and 2.0 are within a window of the ends)
        for (tc, _), expect in zip(m, (0.4, 0.8, 1.2, 1.6)):
            self.assertAlmostEqual(tc, expect, delta=0.02)  # the damping and the noise move a crest by < 0.015 s
        self.assertAlmostEqual(mean_period(m), 0.4, delta=0.005)
        self.assertTrue(np.isnan(mean_period(m[:1])))

    def test_surface_rms(self):
        x = np.linspace(0, 4, 81)
        self.assertAlmostEqual(surface_rms(x, 1 + 0.02 + 0 * x, x, 1 + 0 * x), 0.02, places=12)


class Richardson(unittest.TestCase):
    def test_second_order_scalar(self):
        # f(h) = 1 + 3 h^2 at h = 0.4, 0.2, 0.1: order 2, limit 1
        r = richardson(*(1 + 3 * h ** 2 for h in (0.4, 0.2, 0.1)))
        self.assertAlmostEqual(r["order"], 2.0, places=12)
        self.assertAlmostEqual(r["extrapolated"], 1.0, places=12)
        self.assertAlmostEqual(r["gci"], 1.25 * 3 * (0.04 - 0.01) / 3, places=12)

    def test_first_order_curve(self):
        x = np.linspace(0, 1, 50)
        exact = np.sin(3 * x)
        sols = [exact + h * np.cos(x) for h in (0.08, 0.04, 0.02)]
        r = richardson(*sols)
        self.assertAlmostEqual(r["order"], 1.0, places=12)
        np.testing.assert_allclose(r["extrapolated"], exact, atol=1e-12)

    def test_no_order_when_not_converging(self):
        self.assertTrue(np.isnan(richardson(1.0, 1.2, 1.1)["order"]))  # oscillating
        self.assertTrue(np.isnan(richardson(1.0, 1.1, 1.3)["order"]))  # growing differences
        r = richardson(np.zeros(3), np.ones(3), 3 * np.ones(3))
        self.assertTrue(np.isnan(r["order"]))
        self.assertTrue(np.all(np.isnan(r["extrapolated"])))


class SlideModel(unittest.TestCase):
    def test_no_drag_is_constant_acceleration(self):
        t = np.linspace(0, 0.5, 11)
        s = slide_model(t, cm=1.0, cd=0.0, rho_s=2000, rho_w=1000, theta=np.pi / 4, mu=0.27, volume=0.125, frontal=0.35)
        a = 9.81 * 1000 / 3000 * (np.sin(np.pi / 4) - 0.27 * np.cos(np.pi / 4))
        np.testing.assert_allclose(s, 0.5 * a * t ** 2, rtol=2e-3, atol=1e-6)

    def test_fit_recovers_the_coefficients(self):
        t = np.linspace(0, 1.0, 41)
        s = slide_model(t, 0.8, 1.5, 2000, 1000, np.pi / 4, 0.27, 0.125, 0.35)
        cm, cd, r = fit_slide_model(t, s, 2000, 1000, np.pi / 4, 0.27, 0.125, 0.35)
        self.assertAlmostEqual(cm, 0.8, delta=0.05)
        self.assertAlmostEqual(cd, 1.5, delta=0.1)
        self.assertLess(r, 1e-3)


if __name__ == "__main__":
    unittest.main()
