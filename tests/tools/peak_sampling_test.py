"""tools/peak_sampling.py against hand values."""
import unittest

import numpy as np

import peak_sampling


class PeakSampling(unittest.TestCase):
    def test_a_pulse_sampled_every_k_steps(self):
        # A triangle pulse of height 10 over steps 10-20 (peak at step 15), sampled every 4 steps:
        # the phase that hits step 15 keeps 10; the others keep 9 (steps 14 or 16) or 8 (13, 17).
        force = np.zeros(40)
        force[10:21] = 10 - np.abs(np.arange(10, 21) - 15)
        phases = peak_sampling.phase_maxima(force, 4)
        self.assertEqual(sorted(phases.tolist()), [8.0, 9.0, 9.0, 10.0])
        self.assertEqual(phases[15 % 4], 10.0)
        self.assertEqual(force[0::4].max(), phases[0])  # a result keeps phase 0: steps 0, 4, ... 12, 16
        self.assertEqual(phases[0], 9.0)

    def test_steps_per_sample(self):
        t = np.arange(10) * 8.4556e-9  # v10 FTG-ANG member 1's step
        self.assertEqual(peak_sampling.steps_per_sample(t, 2.5e-7), 30)
        self.assertEqual(peak_sampling.steps_per_sample(t, 1e-9), 1)

    def test_member_matches_only_the_same_values_at_the_same_times(self):
        t = np.arange(12) * 1e-9
        force = np.arange(12) * 1.5
        tm, fm = t[0::3].copy(), force[0::3].copy()
        self.assertTrue(peak_sampling.member_matches(t, force, tm, fm))
        fm[2] += 1e-12
        self.assertFalse(peak_sampling.member_matches(t, force, tm, fm))
        self.assertFalse(peak_sampling.member_matches(t, force, tm + 0.5e-9, force[0::3]))


if __name__ == "__main__":
    unittest.main()
