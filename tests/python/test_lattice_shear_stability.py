"""Unit tests of tools/lattice_shear_stability.py: the square lattice's buckling against its
closed form, and the hexagonal lattice's stability; in 3D the cubic lattice's buckling and the
face-centred cubic lattice's stability at re = 2.1 l0; the 2D zone scan against the modes."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools"))
from lattice_shear_stability import growth, zone_scan  # noqa: E402

COLUMNS = "alternate columns sliding along y"


class LatticeShearStability(unittest.TestCase):
    def test_square_lattice_columns_slide_at_the_closed_form_rate(self):
        # Column i shifted by (-1)^i delta (in l0, re = 2.1): the pairs across (r = 1) push it on by
        # 2 W(1) delta each, the diagonal ones (r = sqrt 2) back by [2 |g'| / sqrt 2 - W] delta
        # each, g = W / r^2, so that sigma^2 = (16 / n0) [W(1) + W(sqrt 2) - 2 |g'(sqrt 2)| / sqrt 2].
        re = 2.1
        s = 0.85 * 2 ** 0.5 + 0.15 * re
        w1, w2, w3 = re / (0.85 + 0.15 * re) - 1.0, re / s - 1.0, re / (1.7 + 0.15 * re) - 1.0
        w2_prime = -0.85 * re / s ** 2
        g_prime = w2_prime / 2.0 - 2.0 * w2 / 2 ** 1.5
        n0 = 4 * (w1 + w2 + w3)
        expected = (16.0 / n0) * (w1 + w2 - 2 * abs(g_prime) / 2 ** 0.5)
        self.assertAlmostEqual(growth("square", re)[COLUMNS], expected, places=4)
        self.assertGreater(expected, 0.8)  # 0.827

    def test_square_lattice_buckles_at_every_radius_and_the_hexagonal_never(self):
        for re in (2.1, 3.1, 4.0):
            for mode, s2 in growth("square", re).items():
                self.assertGreater(s2, 0.0, f"square, re = {re}: {mode}")
            for mode, s2 in growth("hexagonal", re).items():
                self.assertLess(s2, 1e-9, f"hexagonal, re = {re}: {mode}")

    def test_2d_zone_scan_finds_the_square_lattices_columns_and_no_growth_on_the_hexagonal(self):
        # The square lattice's fastest mode over its whole zone is the alternate columns' slide
        # (q = (pi, 0) / l0); the hexagonal lattice has none that grows at any radius tried,
        # 1.6-4.2 l0 (docs/theory.md): just under a shell it is neutral (-0.0001 at 2.82 l0).
        s2, q, mode = zone_scan("square", 2.1)
        self.assertAlmostEqual(s2, growth("square", 2.1)[COLUMNS], places=4)
        for re in (1.8, 2.1, 2.5, 3.1, 4.0):
            self.assertLess(zone_scan("hexagonal", re)[0], 0.0, msg=f"re = {re}")

    def test_3d_cubic_lattice_buckles_and_the_fcc_does_not_at_the_density_radius(self):
        # The cubic lattice's two-plane checkerboard (q = (0, pi, pi) / l0) slides along x at
        # sigma^2 = +1.10; over the fcc lattice's zone the largest is negative (it tends to 0 at
        # long waves: -0.037 on this grid, -0.009 on 24^3). Not at every radius: 2.4 l0 +0.10.
        s2, q, mode = zone_scan("cubic", 2.1)
        self.assertAlmostEqual(s2, 1.1011, places=3)
        self.assertAlmostEqual(max(abs(mode)), 1.0, places=6)  # along a cube axis
        self.assertLess(zone_scan("fcc", 2.1)[0], 0.0)
        self.assertGreater(zone_scan("fcc", 2.4)[0], 0.05)
        # The band the solver accepts without a warning (Simulation's start-up warnings): 1.95-2.15.
        for re in (1.95, 2.0, 2.05, 2.15):
            self.assertLess(zone_scan("fcc", re)[0], 0.0, msg=f"re = {re}")
        self.assertGreater(zone_scan("fcc", 1.9)[0], 0.1)


if __name__ == "__main__":
    unittest.main()
