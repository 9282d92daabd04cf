"""tools/head_joints.py against hand values."""
import math
import unittest

import numpy as np

import head_joints


def row(first_joint, strengths):
    return dict(first=(first_joint, 1e-5, 0.0, 0.0) if first_joint is not None else None,
                strength=np.array(strengths, dtype=float), share=np.array([0.0, 0.01, 0.07, 0.0]))


class HeadJoints(unittest.TestCase):
    def test_neighbours_are_the_other_joints_of_the_two_triangles(self):
        # Triangles A (0, 1, 2), B (3, 4, 5), C (6, 7, 8), D (9, 10, 11), E (12, 13, 14); joint 0
        # joins A's edge 0-1 to B's 3-4, joint 1 A's 1-2 to C's 6-7, joint 2 B's 4-5 to C's 7-8,
        # joint 3 D to E (no triangle of joint 0).
        triangles = np.arange(15).reshape(5, 3)
        joints = np.array([[0, 1, 3, 4], [1, 2, 6, 7], [4, 5, 7, 8], [9, 10, 12, 13]])
        self.assertEqual(head_joints.neighbours(joints, triangles, 0), [1, 2])
        self.assertEqual(head_joints.neighbours(joints, triangles, 3), [])

    def test_the_rule_counts_members_at_the_joint_as_strong_as_the_weakest_elsewhere(self):
        # Joint 0 first in members 1-3; elsewhere in 4 and 5. Drawing joints 1 and 2: the lowest
        # elsewhere are 90 (member 5) and 70 (member 4). Member 3 draws 95 and 75, both at least
        # those: 1 of 3. Member 1 (80, 80) and member 2 (100, 60) each have one below.
        rows = {1: row(0, [45, 80, 80, 0]), 2: row(0, [45, 100, 60, 0]), 3: row(0, [45, 95, 75, 0]),
                4: row(7, [45, 99, 70, 0]), 5: row(8, [45, 90, 88, 0])}
        low, both = head_joints.rule(rows, 0, [1, 2])
        self.assertEqual(low, {1: 90.0, 2: 70.0})
        self.assertEqual(both, 1)
        self.assertEqual(head_joints.split(rows, 0, [1])[1], ((80.0, 100.0), (90.0, 99.0)))
        # No member elsewhere: no rule.
        self.assertEqual(head_joints.rule({1: rows[1]}, 0, [1, 2]), (None, None))

    def test_members_on_meshes_of_their_own_are_refused(self):
        rows = {1: dict(row(0, [45, 1, 1, 0]), mesh="a"), 2: dict(row(0, [45, 1, 1, 0]), mesh="a")}
        self.assertEqual(head_joints.one_mesh(rows), 0)
        rows[3] = dict(row(0, [45, 1, 1, 0]), mesh="b")
        self.assertEqual(head_joints.one_mesh(rows), 2)

    def test_survival_is_the_weakest_link_law_the_draw_follows(self):
        law = {"reference": 0.1, "scale": 5e7, "modulus": 7.0}
        # A joint of the reference share draws at least the scale with probability exp(-1).
        self.assertAlmostEqual(head_joints.survival(0.1, 5e7, law), math.exp(-1.0), places=15)
        # Half the share, twice the strength: exp(-0.5 2^7).
        self.assertAlmostEqual(head_joints.survival(0.05, 1e8, law), math.exp(-64.0), places=30)
        # The draw f = scale (ref / share)^(1/m) (-ln u)^(1/m) inverted at u = 0.3: P(f >= that) = 0.3.
        f = 5e7 * (0.1 / 0.02) ** (1 / 7) * (-math.log(0.3)) ** (1 / 7)
        self.assertAlmostEqual(head_joints.survival(0.02, f, law), 0.3, places=12)


if __name__ == "__main__":
    unittest.main()
