"""walkways.via_point: the way around a line people walk (docs/supervisor.md, Walkways)."""
import math
import unittest

import numpy as np

from sigma_robot.supervisor.desirability import Desirability, Grid
from sigma_robot.supervisor.walkways import via_point, visible, walkway_clearance


def hall(wall_to_wall=False):
    """10 x 8 m at 0.1 m with border walls; a walkway x = 5, y 0.1-5 (or up to the far wall)."""
    occ = np.zeros((80, 100), bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    top = 7.9 if wall_to_wall else 5.0
    line = [(5.0, 0.1 + 0.1 * k) for k in range(int(round((top - 0.1) / 0.1)) + 1)]
    return Desirability(Grid(occ, 0.1)), line


class ViaPointTest(unittest.TestCase):
    def test_no_walkway_no_via(self):
        d, _ = hall()
        self.assertIsNone(via_point(d, (8.0, 2.0), (2.0, 2.0), []))

    def test_around_the_end_of_the_line(self):
        d, line = hall()
        via = via_point(d, (8.0, 2.0), (2.0, 2.0), line)
        self.assertIsNotNone(via)
        self.assertGreater(via[1], 5.0 + 0.8 - 0.1)          # past the line's end
        clear = walkway_clearance(d.grid, line)
        ok = d.feasible & (clear >= 0.8)
        self.assertTrue(visible(ok, d.grid, (8.0, 2.0), via))  # a clear straight leg
        # from the via point on, nothing more is needed or the next one is on the way
        nxt = via_point(d, via, (2.0, 2.0), line)
        if nxt is not None:
            self.assertLess(nxt[0], via[0])

    def test_same_side_no_via(self):
        d, line = hall()
        self.assertIsNone(via_point(d, (8.0, 2.0), (7.0, 6.0), line))

    def test_wall_to_wall_line_cannot_be_avoided(self):
        d, line = hall(wall_to_wall=True)
        self.assertIsNone(via_point(d, (8.0, 2.0), (2.0, 2.0), line))

    def test_a_long_detour_is_not_taken(self):
        d, line = hall()
        self.assertIsNone(via_point(d, (5.8, 0.6), (4.2, 0.6), line, max_detour=4.0))
        self.assertIsNotNone(via_point(d, (5.8, 0.6), (4.2, 0.6), line, max_detour=20.0))


if __name__ == '__main__':
    unittest.main()
