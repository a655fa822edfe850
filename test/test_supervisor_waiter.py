"""José's supervisor with every behaviour mocked: each FSA transition, the utterances, tray
events, answers from the page, re-planning when the navigator fails or the target moves, and
resuming after a restart."""
import math
import unittest

import numpy as np

from sigma_robot.supervisor import waiter_fsa
from sigma_robot.supervisor.desirability import Desirability, Grid
from sigma_robot.supervisor.fakes import (FakeDock, FakeFace, FakeLook, FakeNavigate,
                                          FakePeople, FakeScreen, FakeSpeech)
from sigma_robot.supervisor.tray import TrayState
from sigma_robot.supervisor.waiter import Waiter

BASE = (1.5, 6.0, 0.0)
GROUP_A = (5.0, 3.0)
GROUP_B = (9.0, 8.0)
U = waiter_fsa.UTTERANCES


def room():
    occ = np.zeros((48, 56), bool)     # 14 x 12 m at 0.25 m, walls on the border
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    return Grid(occ, 0.25)


PLANNER = Desirability(room())


class Rig(object):
    def __init__(self, clusters=(GROUP_A + (3.0,), GROUP_B + (3.0,)), level=0.5, nav=(),
                 dock=(), params=None, resume=None):
        self.nav = FakeNavigate(nav, steps=3, pose=BASE)
        self.tray = TrayState()
        if level is not None:
            self.tray.on_level(level)
        self.people = FakePeople(clusters)
        self.speech, self.face, self.look, self.screen = (FakeSpeech(), FakeFace(), FakeLook(),
                                                          FakeScreen())
        self.dock = FakeDock(dock, nav=self.nav, base=BASE)
        p = dict(serve_pause=2.0, take_time=3.0, replan_period=1.0, scan_time=0.0)
        p.update(params or {})
        self.w = Waiter(self.nav, self.dock, self.tray, self.people, self.speech, self.face,
                        PLANNER, lambda: self.nav.pose, look=self.look, screen=self.screen,
                        params=p, resume=resume)
        self.t = 0.0

    def tick(self, n=1, dt=0.5):
        for _ in range(n):
            self.t += dt
            self.w.tick(self.t)
        return self.w.state

    def until(self, state, limit=200):
        for _ in range(limit):
            if self.tick() == state:
                return True
        return False

    def said(self):
        return [t for t, _ in self.speech.said]


class TableTest(unittest.TestCase):
    def test_graph(self):
        g = waiter_fsa.fsa_graph()
        self.assertEqual(g['states'], ['start', 'to_serve_location', 'serving', 'go_to_base', 'done'])
        self.assertIn(['start', 'to_serve_location', 'Has-food-in-tray & Has-target-location'],
                      g['edges'])
        self.assertEqual(len(g['edges']), 9)
        self.assertIn('go_to_base -> start [label="Reached-base"]', waiter_fsa.to_dot())


class TransitionTest(unittest.TestCase):
    def test_start_waits_for_the_tray(self):
        r = Rig(level=None)
        self.assertEqual(r.tick(5), 'start')
        r.tray.on_level(0.0)                   # known, empty, no trip yet: wait for food
        self.assertEqual(r.tick(30), 'start')
        r.tray.on_level(0.4)
        self.assertEqual(r.tick(), 'to_serve_location')

    def test_start_to_serve_location_goes_to_the_nearest_group(self):
        r = Rig()
        r.tick(2)
        self.assertEqual(r.w.state, 'to_serve_location')
        gx, gy, gyaw = r.nav.goals[0]
        # serving pose 1.5 m from the target, facing it; the target is group A (nearer)
        tx, ty = r.w.target
        self.assertLess(math.hypot(tx - GROUP_A[0], ty - GROUP_A[1]), 0.3)
        self.assertAlmostEqual(math.hypot(gx - tx, gy - ty), r.w.p['serve_distance'], places=6)
        self.assertEqual(r.w.p['serve_distance'], 1.5)
        self.assertAlmostEqual(gyaw, math.atan2(ty - gy, tx - gx))

    def test_at_target_serving_offers_food_then_next_group(self):
        r = Rig()
        self.assertTrue(r.until('serving'))
        self.assertEqual(r.said()[-1], U['offer'])
        self.assertEqual(r.speech.said[-1][1], 'happy')
        self.assertEqual(r.screen.questions[-1][1:], (U['offer'], 'yes_no'))
        self.assertEqual(r.look.modes[-1], 'people')
        self.assertTrue(r.until('to_serve_location'))          # food left: re-plan
        tx, ty = r.w.target
        self.assertLess(math.hypot(tx - GROUP_B[0], ty - GROUP_B[1]), 0.3)   # the other group
        self.assertTrue(r.until('serving'))
        self.assertEqual(len(r.w.served), 2)

    def test_serving_no_food_goes_to_base_and_docks(self):
        r = Rig(params=dict(max_trips=1))
        self.assertTrue(r.until('serving'))
        r.tray.on_level(0.0)
        self.assertTrue(r.until('go_to_base'))
        self.assertEqual(r.said()[-1], U['no_food'])
        self.assertEqual(r.dock.runs, 1)
        self.assertTrue(r.until('start'))
        self.assertEqual(r.w.trips, 1)
        self.assertTrue(r.until('done'))                       # No-more-food
        self.assertEqual(r.said()[-1], U['done'])

    def test_no_food_while_driving(self):
        r = Rig()
        r.tick(2)
        self.assertEqual(r.w.state, 'to_serve_location')
        r.tray.on_event('no_food')
        self.assertEqual(r.tick(), 'go_to_base')
        self.assertEqual(r.nav.cancelled, 1)

    def test_refill_timeout_ends_the_task(self):
        r = Rig(params=dict(refill_timeout=5.0))
        r.tick(2)
        r.tray.on_event('no_food')
        self.assertTrue(r.until('start'))
        self.assertEqual(r.tick(8), 'start')                 # 4 s < 5 s
        self.assertTrue(r.until('done', limit=4))
        r2 = Rig(params=dict(refill_timeout=5.0))            # refilled in time: serve again
        r2.tick(2)
        r2.tray.on_event('no_food')
        self.assertTrue(r2.until('start'))
        r2.tray.on_event('has_food')
        self.assertEqual(r2.tick(), 'to_serve_location')

    def test_navigator_abort_replans_elsewhere(self):
        r = Rig(nav=['aborted'])
        r.tick(2)
        first = r.w.target
        r.tick(3)                                           # the goal aborts on the 3rd poll
        self.assertEqual(r.w.state, 'to_serve_location')
        self.assertEqual(len(r.nav.goals), 2)
        self.assertIn(U['sorry'], r.said())
        self.assertEqual(r.w.failed[0][3], 'aborted')
        self.assertEqual(r.nav.cleared, 1)                  # the navigator forgets the obstacles
        self.assertGreater(math.hypot(r.w.target[0] - first[0], r.w.target[1] - first[1]), 2.0)
        self.assertTrue(r.until('serving'))                 # never stops silently

    def test_failed_group_is_retried_from_another_pose(self):
        r = Rig(nav=['aborted'], params=dict(retry_after=5.0))
        r.tick(2)
        first_target, first_goal = r.w.target, r.w.goal
        self.assertTrue(r.until('serving'))                 # the other group first
        self.assertGreater(math.hypot(r.w.target[0] - first_target[0],
                                      r.w.target[1] - first_target[1]), 2.0)
        for _ in range(400):                                # then the failed one again
            r.tick()
            if r.w.state == 'serving' and math.hypot(r.w.target[0] - first_target[0],
                                                     r.w.target[1] - first_target[1]) < 0.5:
                break
        else:
            self.fail('the group whose trip failed was never served: %s' % r.w.timeline[-5:])
        self.assertGreater(math.hypot(r.w.goal[0] - first_goal[0], r.w.goal[1] - first_goal[1]), 0.5)
        self.assertGreaterEqual(len(r.w.served), 2)

    def test_a_place_that_keeps_failing_is_given_up(self):
        r = Rig(clusters=[GROUP_A + (3.0,)], nav=['aborted'] * 3, params=dict(retry_after=0.0))
        for _ in range(200):
            r.tick()
            if len(r.w.failed) == 3:
                break
        self.assertEqual(len(r.w.failed), 3)
        self.assertTrue(any(math.hypot(h[0] - GROUP_A[0], h[1] - GROUP_A[1]) < 0.5
                            for h in r.w.history), r.w.history)   # C_h for good
        poses = [(f[1], f[2]) for f in r.w.failed]           # three different serving poses
        self.assertTrue(all(math.hypot(a[0] - b[0], a[1] - b[1]) >= 0.5
                            for i, a in enumerate(poses) for b in poses[i + 1:]), poses)

    def test_every_failure_keeps_trying(self):
        r = Rig(nav=['aborted', 'timeout', 'rejected', 'aborted'])
        self.assertTrue(r.until('serving'))
        self.assertEqual([f[3] for f in r.w.failed], ['aborted', 'timeout', 'rejected', 'aborted'])

    def test_target_moved_replans(self):
        r = Rig(clusters=[GROUP_A + (3.0,)])
        r.nav.steps = 1000                                  # a long drive
        r.tick(2)
        self.assertEqual(r.w.state, 'to_serve_location')
        r.people.c = [(10.0, 9.0, 3.0)]                     # the group walked away
        r.tick(3)
        self.assertEqual(r.nav.cancelled, 1)
        self.assertEqual(len(r.nav.goals), 2)
        self.assertLess(math.hypot(r.w.target[0] - 10.0, r.w.target[1] - 9.0), 0.3)
        self.assertTrue(any(e['kind'] == 'target_moved' for e in r.w.timeline))
        r.tick(6)                                           # stays put while nothing moves
        self.assertEqual(len(r.nav.goals), 2)

    def test_target_without_serving_pose_is_skipped(self):
        class Blocked(Desirability):          # nowhere to stand around group A
            def serving_pose(self, robot, target, *a, **kw):
                if math.hypot(target[0] - GROUP_A[0], target[1] - GROUP_A[1]) < 1.0:
                    return None
                return Desirability.serving_pose(self, robot, target, *a, **kw)
        r = Rig()
        r.w.planner = Blocked(room())
        r.tick(2)
        self.assertEqual(r.w.state, 'to_serve_location')
        self.assertLess(math.hypot(r.w.target[0] - GROUP_B[0], r.w.target[1] - GROUP_B[1]), 0.3)

    def test_dock_failure_retries(self):
        r = Rig(dock=[False, True])
        r.tick(2)
        r.tray.on_event('no_food')
        self.assertTrue(r.until('start'))
        self.assertEqual(r.dock.runs, 2)
        self.assertIn(U['lost'], r.said())
        self.assertEqual([d.success for d in r.w.dock_results], [False, True])


class InteractionTest(unittest.TestCase):
    def test_yes_extends_the_stop(self):
        r = Rig()
        self.assertTrue(r.until('serving'))
        qid = r.screen.questions[-1][0]
        r.screen.press({'id': qid, 'kind': 'yes_no', 'value': 'yes'})
        r.tick()
        self.assertEqual(r.said()[-1], U['help_yourself'])
        self.assertIsNone(r.screen.state['question'])
        self.assertEqual(r.tick(5), 'serving')               # 2 s pause, 3 s take time
        r.tray.on_level(0.3)                                # food taken
        r.tick()
        self.assertEqual(r.said()[-1], U['enjoy'])
        self.assertTrue(r.until('to_serve_location', limit=4))

    def test_no_leaves_early_and_stale_answers_are_ignored(self):
        r = Rig(params=dict(serve_pause=10.0))
        self.assertTrue(r.until('serving'))
        r.screen.press({'id': 'offer-99', 'kind': 'yes_no', 'value': 'no'})
        r.tick()
        self.assertEqual(r.said()[-1], U['offer'])           # not our question
        r.screen.press({'id': r.screen.questions[-1][0], 'kind': 'yes_no', 'value': 'no'})
        r.tick()
        self.assertEqual(r.said()[-1], U['declined'])
        self.assertTrue(r.until('to_serve_location', limit=4))   # 1 s, not 10 s

    def test_stealing_while_driving(self):
        r = Rig()
        r.nav.steps = 1000
        r.tick(2)
        r.tray.on_level(0.4)
        r.tick()
        self.assertEqual(r.speech.said[-1], (U['stealing'], 'angry'))
        r.tray.on_level(0.3)
        r.tick()
        self.assertEqual(r.said().count(U['stealing']), 1)   # cooldown

    def test_no_people_wanders(self):
        r = Rig(clusters=[])
        r.tick(2)
        goals = []
        for _ in range(3):
            self.assertTrue(r.until('to_serve_location'))
            goals.append(r.nav.goals[-1][:2])
            self.assertTrue(r.until('serving'))
        self.assertEqual(r.w.served, [])                     # nobody offered food
        self.assertNotIn(U['offer'], r.said())
        pts = [BASE[:2]] + goals
        for a, b in zip(pts, pts[1:]):
            self.assertGreater(math.hypot(a[0] - b[0], a[1] - b[1]), 1.5)


class Walker(object):
    """A group standing still (the only cluster) and a person walking back and forth between a
    and b at `speed` (position = function of the rig's clock), both among persons()."""

    def __init__(self, rig_time, group, a, b, speed=0.4):
        self.t, self.group, self.a, self.b, self.speed = rig_time, group, a, b, speed

    def position(self):
        L = math.hypot(self.b[0] - self.a[0], self.b[1] - self.a[1])
        s = (self.speed * self.t()) % (2 * L)
        f = (s if s <= L else 2 * L - s) / L
        return (self.a[0] + f * (self.b[0] - self.a[0]), self.a[1] + f * (self.b[1] - self.a[1]))

    def clusters(self):         # the groups to serve (run_task's people:=world)
        return [self.group + (3.0,)]

    def persons(self):          # everyone, one by one (/sim/people)
        g = self.group
        return [(g[0] + 0.5, g[1], 1.0), (g[0] - 0.3, g[1] + 0.4, 1.0),
                (g[0] - 0.3, g[1] - 0.4, 1.0), self.position() + (1.0,)]

    def people_map(self):
        return None


def segment_distance(p, a, b):
    ax, ay, bx, by = a[0], a[1], b[0], b[1]
    L2 = (bx - ax) ** 2 + (by - ay) ** 2
    f = max(0.0, min(1.0, ((p[0] - ax) * (bx - ax) + (p[1] - ay) * (by - ay)) / L2))
    return math.hypot(p[0] - ax - f * (bx - ax), p[1] - ay - f * (by - ay))


def legs_clearance(pts, a, b):
    """Smallest distance from the polyline pts to the segment a-b (21 samples a leg)."""
    return min(segment_distance((p[0] + k / 20.0 * (q[0] - p[0]), p[1] + k / 20.0 * (q[1] - p[1])),
                                a, b) for p, q in zip(pts, pts[1:]) for k in range(21))


def random_layout(rng, lo, hi, off, half, clip):
    """A group in [lo, hi], a walker's line of half-length `half` at `off` [m] from it, and the
    robot 4 m from the group beyond the line (clipped into the room)."""
    group = (rng.uniform(lo[0], hi[0]), rng.uniform(lo[1], hi[1]))
    ang = rng.uniform(0, math.pi)
    n = (math.cos(ang + math.pi / 2), math.sin(ang + math.pi / 2))
    mid = (group[0] + off * n[0], group[1] + off * n[1])
    d = (math.cos(ang), math.sin(ang))
    a = (mid[0] - half * d[0], mid[1] - half * d[1])
    b = (mid[0] + half * d[0], mid[1] + half * d[1])
    robot = (group[0] + 4 * n[0], group[1] + 4 * n[1], 0.0)
    if clip:
        robot = (min(max(robot[0], 1.0), 13.0), min(max(robot[1], 1.0), 11.0), 0.0)
    return group, a, b, robot


class WalkwayTest(unittest.TestCase):
    """Serving poses stay walk_clearance off the line a person keeps walking (reception's walker
    beside a group ran into the robot serving there, docs/supervisor.md)."""

    @staticmethod
    def watching(group, a, b, robot, params, watch):
        """A rig at `robot` that watched the walker for `watch` s (the tray not known yet: in
        start), then got food."""
        r = Rig(level=None, params=params)
        r.nav.pose = robot
        r.people = r.w.people = Walker(lambda: r.t, group, a, b)
        r.tick(int(watch / 0.5))
        r.tray.on_level(0.5)
        return r

    def serve_goal(self, group, a, b, robot, params=None, watch=40.0):
        r = self.watching(group, a, b, robot, params, watch)
        r.tick(2)
        if r.w.state != 'to_serve_location' or not r.w.serving_people:
            return None
        return r.w.goal

    def drive(self, group, a, b, robot, params=None, watch=40.0):
        """The rig watching the walker, then driving until serving: the points it was sent to
        (robot start first)."""
        r = self.watching(group, a, b, robot, params, watch)
        self.assertTrue(r.until('serving'))
        return [robot[:2]] + [g[:2] for g in r.nav.goals], r

    def test_the_way_to_a_group_across_a_walkway_goes_around_its_end(self):
        # reception: from the east group's serving pose to the group west of the walker's line
        line = ((7.0, 1.2), (7.0, 6.0))
        pts, r = self.drive((5.04, 3.06), line[0], line[1], (10.35, 4.81, math.pi))
        self.assertGreaterEqual(len(pts), 3)                 # at least one via point
        self.assertEqual([e['kind'] for e in r.w.timeline].count('via'), len(pts) - 2)
        self.assertGreater(legs_clearance(pts, *line), 0.8 - 0.2, pts)   # every leg clears it
        direct, _ = self.drive((5.04, 3.06), line[0], line[1], (10.35, 4.81, math.pi),
                               params=dict(max_vias=0))
        self.assertEqual(len(direct), 2)                     # straight across his line

    def test_seeded_random_ways_around_walkways(self):
        rng = np.random.RandomState(8)
        routed = 0
        for _ in range(10):
            group, a, b, robot = random_layout(rng, (4.0, 4.0), (10.0, 8.0), 1.5, 2.0, True)
            pts, r = self.drive(group, a, b, robot)
            routed += len(pts) > 2
            if segment_distance(robot, a, b) < 1.0 or segment_distance(pts[-1], a, b) < 1.0:
                continue                                     # starts or ends beside the line
            self.assertGreater(legs_clearance(pts, a, b), 0.8 - 0.2, (group, a, b, robot, pts))
        self.assertGreaterEqual(routed, 9)

    def test_reception_walker_beside_a_group(self):
        # reception: the group at (5.04, 3.06), the walker on x = 7 from y 1.2 to 6; the robot
        # comes from the east, where the nearest serving pose lies 0.46 m from his line
        args = ((5.04, 3.06), (7.0, 1.2), (7.0, 6.0), (10.0, 3.4, math.pi))
        g = self.serve_goal(*args)
        self.assertGreaterEqual(segment_distance(g, args[1], args[2]), 0.9 - 1e-9)
        old = self.serve_goal(*args, params=dict(walk_clearance=0.0))   # without the memory
        self.assertLess(segment_distance(old, args[1], args[2]), 0.6)

    def test_seeded_random_walkers(self):
        rng = np.random.RandomState(14)
        kept = 0
        for _ in range(12):          # the line passes 1-2 m from the group
            group, a, b, robot = random_layout(rng, (3.5, 3.5), (10.5, 8.5),
                                               rng.uniform(1.0, 2.0), 2.5, False)
            g = self.serve_goal(group, a, b, robot)
            if g is None:
                continue
            kept += 1
            self.assertGreaterEqual(segment_distance(g, a, b), 0.9 - 0.15,
                                    (group, a, b, robot, g))   # 0.15: the walk's sampling
        self.assertGreaterEqual(kept, 11)


class ResumeTest(unittest.TestCase):
    def test_resume_go_to_base(self):
        r = Rig()
        self.assertTrue(r.until('serving'))
        r.tray.on_event('no_food')
        self.assertTrue(r.until('go_to_base'))
        snap = r.w.snapshot()
        # the supervisor restarts (respawn) from the saved snapshot
        r2 = Rig(level=0.0, resume=snap)
        self.assertEqual(r2.w.state, 'go_to_base')
        self.assertEqual(r2.w.served, r.w.served)
        r2.tick()
        self.assertEqual(r2.dock.runs, 1)                    # the docking starts again
        self.assertTrue(r2.until('start'))

    def test_resume_to_serve_location_replans(self):
        r = Rig()
        r.tick(2)
        r2 = Rig(resume=r.w.snapshot())
        r2.tick()
        self.assertEqual(r2.w.state, 'to_serve_location')
        self.assertEqual(len(r2.nav.goals), 1)


if __name__ == '__main__':
    unittest.main()
