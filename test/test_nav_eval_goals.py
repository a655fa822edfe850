#!/usr/bin/python3
"""nav_eval's seeded goal sequence (ROS-free, < 1 s): drawn from the previous goal, not from where
the robot ended, so it is the same whatever the robot does and `--only K` can replay goal K
from goal K-1 (docs/navigation.md, closed loop)."""
import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))
from sigma_robot import nav_eval  # noqa: E402

GRID = os.path.join(HERE, '..', 'worlds', 'office_grid.yaml')


class TestNavEvalGoals(unittest.TestCase):
    def test_sequence(self):
        goals = nav_eval.office_goals(GRID, 'office', 20, 1, (8.0, 5.0, 0.0))
        self.assertEqual(len(goals), 20)
        # The documented table's goals (seed 1): 0, 6 and 19.
        for k, (x, y) in [(0, (3.58, 2.22)), (6, (1.17, 7.78)), (19, (11.08, 14.38))]:
            self.assertAlmostEqual(goals[k][0], x, delta=0.006)
            self.assertAlmostEqual(goals[k][1], y, delta=0.006)
        prev = (8.0, 5.0)
        for k, (x, y, yaw) in enumerate(goals):
            reg = nav_eval.REGIONS[list(nav_eval.REGIONS)[k % 3]]
            self.assertTrue(reg[0] <= x < reg[2] and reg[1] <= y < reg[3], (k, x, y))
            self.assertGreaterEqual(math.hypot(x - prev[0], y - prev[1]), 3.0)
            self.assertLessEqual(abs(yaw), math.pi)
            prev = (x, y)
        # A prefix of a longer sequence is the shorter sequence (what --only relies on).
        self.assertEqual(nav_eval.office_goals(GRID, 'office', 7, 1, (8.0, 5.0, 0.0)), goals[:7])
        self.assertNotEqual(nav_eval.office_goals(GRID, 'office', 3, 2, (8.0, 5.0, 0.0)), goals[:3])


if __name__ == '__main__':
    unittest.main()
