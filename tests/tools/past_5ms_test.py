"""tools/past_5ms.py's reading of a force history against hand values."""
import unittest

import numpy as np

import past_5ms


class ContactPast5ms(unittest.TestCase):
    def test_episodes_and_the_last_force_against_hand_values(self):
        # Force on at 1-3 ms and 6-8 ms of a 15 ms run (samples 1 ms apart): two episodes, the last
        # force at 8 ms, 7 ms before the end, so not cut by it.
        t = np.arange(16) / 1000.0
        f = np.zeros_like(t)
        f[1:4] = 5.0
        f[6:9] = -2.0  # the sign does not matter, its size does
        self.assertEqual(past_5ms.episodes(t, f), [(1e-3, 3e-3), (6e-3, 8e-3)])
        self.assertEqual(past_5ms.contact_end(t, f, 15e-3), (8e-3, False))
        # Force on at the run's end: the episode closes there and the contact is a lower bound.
        f[14:] = 1.0
        self.assertEqual(past_5ms.episodes(t, f)[-1], (14e-3, 15e-3))
        self.assertEqual(past_5ms.contact_end(t, f, 15e-3), (15e-3, True))
        # Force on from the first sample: the first episode starts at t[0].
        f[0] = 1.0
        self.assertEqual(past_5ms.episodes(t, f)[0], (0.0, 3e-3))
        # Never any force: no episode, and the last force is at 0, not a lower bound.
        self.assertEqual(past_5ms.episodes(t, 0 * f), [])
        self.assertEqual(past_5ms.contact_end(t, 0 * f, 15e-3), (0.0, False))


if __name__ == "__main__":
    unittest.main()
