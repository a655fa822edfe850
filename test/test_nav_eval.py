#!/usr/bin/python3
"""Closed-loop navigation on the simulator, the CI slice of `make eval-nav` (issue #11):
the POMDP follower, ground-truth localization, the office's true grid as the map;
  - one seeded random goal (seed 1: room A) reached within 0.3 m without contact;
  - the walker scenario (worlds/office_walker.yaml: a person steps onto the route (8, 5) ->
    (13, 5) from t = 4 s and stays): the goal is still reached, without contact.
Runtime: about 2 minutes on 2 cores."""
import os
import sys
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))
from sigma_robot import nav_eval  # noqa: E402


class TestNavEval(unittest.TestCase):
    def check(self, rows, n):
        self.assertEqual(len(rows), n, rows)
        for r in rows:
            print(r)
            self.assertTrue(r['success'], r)
            self.assertEqual(r['contacts'], 0, r)
            self.assertGreater(r['min_clearance_m'], 0.0, r)

    def test_random_goal(self):
        self.check(nav_eval.run_one('office', 'pomdp', 1, 1, 'ground_truth', 10.0), 1)

    def test_walker(self):
        self.check(nav_eval.run_one('office_walker', 'pomdp', 1, 1, 'ground_truth', 10.0,
                                    goals_json='[[13.0, 5.0, 0.0]]'), 1)


if __name__ == '__main__':
    unittest.main()
