"""The damping estimators recover damping and frequency of synthetic signals."""
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from flutter import damping  # noqa: E402


def decaying(t, zeta, omega, amplitude=1.0, phase=0.0):
    wd = omega * np.sqrt(1 - zeta ** 2)
    return amplitude * np.exp(-zeta * omega * t) * np.cos(wd * t + phase)


class DampingEstimators(unittest.TestCase):
    t = np.arange(0.0, 20.0, 0.02)

    def test_matrix_pencil_one_mode_with_noise(self):
        rng = np.random.default_rng(3)
        for zeta, omega in ((0.03, 12.0), (-0.01, 7.0), (0.1, 20.0)):
            x = decaying(self.t, zeta, omega) + 0.01 * rng.standard_normal(self.t.size)
            p = damping.matrix_pencil(self.t, x, 1)[0]
            self.assertAlmostEqual(p["damping"] / zeta, 1.0, delta=0.01)
            self.assertAlmostEqual(p["frequency"] / (omega * np.sqrt(1 - zeta ** 2)), 1.0, delta=0.01)

    def test_matrix_pencil_two_modes_with_noise(self):
        rng = np.random.default_rng(4)
        x = decaying(self.t, 0.02, 10.0) + decaying(self.t, 0.05, 31.0, 0.5, 0.7) + 0.01 * rng.standard_normal(self.t.size)
        poles = sorted(damping.matrix_pencil(self.t, x, 2), key=lambda p: p["frequency"])
        for p, (zeta, omega) in zip(poles, ((0.02, 10.0), (0.05, 31.0))):
            self.assertAlmostEqual(p["damping"] / zeta, 1.0, delta=0.01)
            self.assertAlmostEqual(p["frequency"] / (omega * np.sqrt(1 - zeta ** 2)), 1.0, delta=0.01)

    def test_log_decrement_of_one_mode(self):
        rng = np.random.default_rng(5)
        zeta, omega = 0.03, 12.0
        x = decaying(self.t, zeta, omega) + 0.001 * rng.standard_normal(self.t.size)
        d = damping.log_decrement(self.t, x)
        self.assertAlmostEqual(d["damping"] / zeta, 1.0, delta=0.01)
        self.assertAlmostEqual(d["frequency"] / (omega * np.sqrt(1 - zeta ** 2)), 1.0, delta=0.01)
        self.assertAlmostEqual(d["amplification"], np.exp(-zeta * omega * 2 * np.pi / (omega * np.sqrt(1 - zeta ** 2))),
                               delta=0.002)
        growing = damping.log_decrement(self.t, decaying(self.t, -0.01, omega))
        self.assertGreater(growing["amplification"], 1.0)

    def test_too_short_a_signal_is_an_error(self):
        with self.assertRaises(ValueError):
            damping.log_decrement(self.t[:50], decaying(self.t[:50], 0.01, 1.0))


if __name__ == "__main__":
    unittest.main(verbosity=2)
