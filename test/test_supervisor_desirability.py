"""José's goal planner against hand-computed values on tiny grids (1 m cells):
D = P_p - 9 C_o - 1 C_h - 0.04 C_c, C_h = sum_tau 0.75^c 0.9^tau."""
import math
import unittest

import numpy as np

from sigma_robot.supervisor.desirability import Desirability, Grid


def open_grid(rows=3, cols=5):
    return Grid(np.zeros((rows, cols), bool), 1.0)


class DesirabilityTest(unittest.TestCase):
    def test_hand_values(self):
        d = Desirability(open_grid())
        P = np.zeros((3, 5))
        P[1, 4], P[1, 2] = 1.0, 0.5
        robot = (0.5, 1.5)                     # cell (1, 0)
        e = d.evaluate(robot, P)
        self.assertAlmostEqual(e['C_c'][0, 3], 2 + math.sqrt(2))     # octile path length
        self.assertAlmostEqual(e['D'][1, 4], 1.0 - 0.04 * 4)          # 0.84
        self.assertAlmostEqual(e['D'][1, 2], 0.5 - 0.04 * 2)          # 0.42
        self.assertAlmostEqual(e['D'][0, 0], -0.04)
        self.assertTrue((e['C_o'] == 0).all())                         # no obstacles
        self.assertEqual(d.best(robot, P)[:2], (4.5, 1.5))

    def test_served_penalty_spreads_service(self):
        d = Desirability(open_grid())
        P = np.zeros((3, 5))
        P[1, 0] = P[1, 4] = 1.0                # two equal groups at both ends
        self.assertEqual(d.best((1.5, 1.5), P)[:2], (0.5, 1.5))       # the nearer one first
        # served there (tau = 1), robot still there
        hist = [(0.5, 1.5)]
        e = d.evaluate((0.5, 1.5), P, hist)
        self.assertAlmostEqual(e['C_h'][1, 0], 0.9)
        self.assertAlmostEqual(e['D'][1, 0], 1.0 - 0.9)
        self.assertAlmostEqual(e['D'][1, 4], 1.0 - 0.9 * 0.75 ** 4 - 0.04 * 4)   # 0.555
        self.assertEqual(d.best((0.5, 1.5), P, hist)[:2], (4.5, 1.5))  # then the other group
        # two services: the older one is discounted by h
        hist = [(0.5, 1.5), (4.5, 1.5)]
        e = d.evaluate((4.5, 1.5), P, hist)
        self.assertAlmostEqual(e['C_h'][1, 0], 0.9 ** 2 + 0.9 * 0.75 ** 4)
        self.assertAlmostEqual(e['C_h'][1, 4], 0.9 + 0.9 ** 2 * 0.75 ** 4)

    def test_tau_max(self):
        d = Desirability(open_grid(), tau_max=2)
        e = d.evaluate((0.5, 1.5), np.zeros((3, 5)), [(0.5, 1.5)] * 5)
        self.assertAlmostEqual(e['C_h'][1, 0], 0.9 + 0.81)

    def test_more_people_stay_longer(self):
        d = Desirability(open_grid())
        P = np.zeros((3, 5))
        P[1, 0], P[1, 4] = 1.0, 0.5            # sure of people here, less sure there
        # served here: 1 - 0.9 = 0.1 > 0.5 - 0.9 * 0.75^4 - 0.04 * 4 = 0.055: it stays
        self.assertEqual(d.best((0.5, 1.5), P, [(0.5, 1.5)])[:2], (0.5, 1.5))

    def test_no_people_wander(self):
        g = Grid(np.zeros((8, 12), bool), 1.0)
        d = Desirability(g)
        robot = (1.5, 1.5)
        visited = [robot]
        for _ in range(4):
            x, y, v = d.best(robot, [], visited)
            self.assertGreaterEqual(math.hypot(x - robot[0], y - robot[1]), 2.0)
            for px, py in visited:
                self.assertGreater(math.hypot(x - px, y - py), 1.0)
            self.assertLess(v, 0.0)            # costs only
            robot = (x, y)
            visited.append(robot)
        # and without any history the robot's own place is the maximum (D = 0 there)
        self.assertEqual(d.best((1.5, 1.5), [], [])[:2], (1.5, 1.5))

    def test_obstacles(self):
        occ = np.zeros((5, 7), bool)
        occ[0:4, 3] = True                     # a wall with a gap at the bottom row (row 4)
        d = Desirability(Grid(occ, 1.0), min_clearance=0.5)
        # C_o: linear proximity ramp to 1 m; next to the wall (1 m) it is 0
        self.assertAlmostEqual(d.obstacle_distance[1, 2], 1.0)
        self.assertAlmostEqual(d.C_o[1, 2], 0.0)
        self.assertFalse(d.feasible[1, 3])
        e = d.evaluate((0.5, 0.5), np.zeros((5, 7)))
        self.assertEqual(e['D'][1, 3], -np.inf)
        # around the wall through the gap, no corner cutting: (0,0) -> (4,2) octile 2 + 2 sqrt 2,
        # (4,2) -> (4,4) 2 m, (4,4) -> (0,4) 4 m
        self.assertAlmostEqual(e['C_c'][0, 4], 2 + 2 * math.sqrt(2) + 2 + 4)
        d2 = Desirability(Grid(occ, 0.5), clearance=1.0, min_clearance=0.3)
        self.assertAlmostEqual(d2.C_o[1, 2], 0.5)    # 0.5 m from the wall: 1 - 0.5/1

    def test_clusters(self):
        d = Desirability(open_grid(), people_sigma=1.0)
        P = d.people_term([(2.5, 1.5, 3.0)])                  # weight (mass) 3 -> peak 1
        self.assertAlmostEqual(P[1, 2], 1.0)
        self.assertAlmostEqual(P[1, 4], math.exp(-4.0 / 2.0))
        P = d.people_term([(2.5, 1.5, 0.5), (4.5, 1.5, 0.5)])  # probabilistic or
        g = 0.5 * math.exp(-4.0 / 2.0)
        self.assertAlmostEqual(P[1, 2], 1 - (1 - 0.5) * (1 - g))
        self.assertAlmostEqual(P[1, 3], 1 - (1 - 0.5 * math.exp(-0.5)) ** 2)
        self.assertRaises(ValueError, d.people_term, np.zeros((2, 2)))

    def test_serving_pose(self):
        d = Desirability(Grid(np.zeros((10, 10), bool), 0.25))
        pose = d.serving_pose((0.2, 1.25), (2.0, 1.25), [(2.0, 1.25)], distance=0.9)
        self.assertAlmostEqual(math.hypot(pose[0] - 2.0, pose[1] - 1.25), 0.9, places=6)
        self.assertLess(pose[0], 2.0)                          # the side facing the robot
        self.assertAlmostEqual(pose[2], math.atan2(1.25 - pose[1], 2.0 - pose[0]))


if __name__ == '__main__':
    unittest.main()
