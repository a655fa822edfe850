"""Unit tests of the supervisor's behaviours that need no ROS master: the particle spread, the
dock procedure with a mocked navigator and localizer, the tray bookkeeping."""
import math
import random
import unittest

from sigma_robot.supervisor.dock import Dock
from sigma_robot.supervisor.fakes import FakeLocalize, FakeLook, FakeNavigate
from sigma_robot.supervisor.localize import cloud_spread
from sigma_robot.supervisor.tray import TrayState


def run(proc, limit=1000):
    for _ in range(limit):
        if proc.step() is not None:
            return proc.result
    raise AssertionError('procedure did not end in %d steps' % limit)


class CloudSpreadTest(unittest.TestCase):
    def test_known_spread(self):
        # four particles at (+-1, 0), (0, +-1): var x + var y = 0.5 + 0.5 -> std_xy 1
        sxy, syaw = cloud_spread([(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0)])
        self.assertAlmostEqual(sxy, 1.0, places=12)
        self.assertAlmostEqual(syaw, 0.0, places=6)

    def test_heading_spread_is_circular(self):
        rng = random.Random(3)
        ps = [(0, 0, math.pi + rng.gauss(0, 0.1)) for _ in range(4000)]   # across +-pi
        self.assertAlmostEqual(cloud_spread(ps)[1], 0.1, delta=0.005)
        uniform = [(0, 0, rng.uniform(-math.pi, math.pi)) for _ in range(4000)]
        self.assertGreater(cloud_spread(uniform)[1], 2.0)

    def test_empty(self):
        self.assertRaises(ValueError, cloud_spread, [])


class DockTest(unittest.TestCase):
    base = (1.5, 6.0, 0.0)

    def test_procedure_order_and_poses(self):
        nav = FakeNavigate(pose=(8.0, 3.0, 1.0))
        loc, look = FakeLocalize(nav, offset=(0.03, -0.02, math.radians(1.0))), FakeLook()
        dock = Dock(nav, loc, look, base=self.base)
        r = run(dock.procedure())
        self.assertTrue(r.success, r)
        self.assertEqual(r.reason, 'docked')
        self.assertEqual(r.stages, ['approach', 'localize', 'final'])
        # approach 2 m in front of the base, facing it; then the base pose itself
        ax, ay, ayaw = nav.goals[0]
        self.assertAlmostEqual(ax, 3.5)
        self.assertAlmostEqual(ay, 6.0)
        self.assertAlmostEqual(abs(ayaw), math.pi)
        self.assertEqual(nav.goals[1], self.base)
        self.assertEqual(loc.calls, 1)
        self.assertAlmostEqual(r.error_m, math.hypot(0.03, 0.02))
        self.assertAlmostEqual(r.error_deg, 1.0)
        self.assertEqual(look.modes, ['drive', 'localize', 'drive'])

    def test_localization_retried(self):
        nav = FakeNavigate()
        loc = FakeLocalize(nav, outcomes=[False, True])
        r = run(Dock(nav, loc, base=self.base).procedure())
        self.assertTrue(r.success)
        self.assertEqual(loc.calls, 2)
        self.assertEqual(r.stages, ['approach', 'localize', 'localize', 'final'])

    def test_without_global_localizer(self):
        nav = FakeNavigate()
        loc = FakeLocalize(nav)
        r = run(Dock(nav, loc, base=self.base, global_localize=False).procedure())
        self.assertTrue(r.success)
        self.assertEqual(r.stages, ['approach', 'final'])
        self.assertEqual(loc.calls, 0)

    def test_not_localized(self):
        nav = FakeNavigate()
        loc = FakeLocalize(nav, outcomes=[False, False, False])
        r = run(Dock(nav, loc, base=self.base, localize_retries=2).procedure())
        self.assertFalse(r.success)
        self.assertEqual(r.reason, 'not_localized')
        self.assertEqual(len(nav.goals), 1)          # never drove to the base unlocalized

    def test_approach_aborted_twice(self):
        nav = FakeNavigate(outcomes=['aborted', 'aborted'])
        r = run(Dock(nav, FakeLocalize(nav), base=self.base).procedure())
        self.assertEqual(r.reason, 'approach_failed')
        self.assertEqual(len(nav.goals), 2)

    def test_off_target_is_retried_then_reported(self):
        nav = FakeNavigate()
        loc = FakeLocalize(nav, offset=(0.15, 0.0, 0.0))     # 15 cm off > 10 cm
        r = run(Dock(nav, loc, base=self.base, final_retries=1).procedure())
        self.assertFalse(r.success)
        self.assertEqual(r.reason, 'off_target')
        self.assertAlmostEqual(r.error_m, 0.15)
        self.assertEqual(r.stages.count('final'), 2)

    def test_heading_tolerance(self):
        nav = FakeNavigate()
        loc = FakeLocalize(nav, offset=(0.0, 0.0, math.radians(6.0)))
        r = run(Dock(nav, loc, base=self.base, final_retries=0).procedure())
        self.assertFalse(r.success)
        self.assertAlmostEqual(r.error_deg, 6.0)


class TrayStateTest(unittest.TestCase):
    def test_level_and_takes(self):
        t = TrayState()
        self.assertFalse(t.known())
        self.assertFalse(t.has_food())
        for level in (0.34, 0.34, 0.26, 0.26, 0.255, 0.10):
            t.on_level(level)
        self.assertTrue(t.has_food())
        self.assertEqual(t.taken(), 2)        # 0.34 -> 0.26 and 0.255 -> 0.10; 0.005 is noise
        self.assertEqual(t.taken(), 0)
        t.on_level(0.02)
        self.assertFalse(t.has_food())

    def test_events_win_over_level(self):
        t = TrayState()
        t.on_level(0.3)
        t.on_event('no_food')
        self.assertFalse(t.has_food())
        t.on_event('has_food')
        self.assertTrue(t.has_food())
        self.assertEqual(t.events, ['no_food', 'has_food'])

    def test_bad_input(self):
        t = TrayState()
        self.assertRaises(ValueError, t.on_level, 1.5)
        with self.assertRaises(ValueError) as c:
            t.on_event('full')
        self.assertIn('tray/event', str(c.exception))


if __name__ == '__main__':
    unittest.main()
