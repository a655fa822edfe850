"""The messenger run's world and simulated people (issue 15; messenger_sim): where the sender,
the receiver and the bystander stand in the office, the robot's start, and the scripted
answers on the page (who answers what, when, and only when faced)."""
import math
import os
import tempfile
import unittest

import yaml

from sigma_robot.messenger_people import PeopleDatabase
from sigma_robot.messenger_sim import REPO, Answerer, Grid, facing, run_world


class RunWorldTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.db = PeopleDatabase.load(os.path.join(REPO, 'worlds', 'office_people.yaml'))
        cls.grid = Grid(os.path.join(REPO, 'worlds', 'office_grid.yaml'))

    def test_people_placed_in_front_of_the_stop_poses(self):
        for receiver in self.db.names():
            for at in (1, 2):
                sender = [n for n in self.db.names() if n != receiver][0]
                w, roles = run_world(self.db, sender, receiver, at, arrival=3.0)
                self.assertEqual(roles[0], 'walker')          # the office's own walker first
                ours = w['people'][len(roles) - (3 if at == 2 else 2):]
                self.assertEqual(roles[-len(ours):], ['sender', 'receiver'] +
                                 (['someone'] if at == 2 else []))
                s, r = ours[0], ours[1]
                self.assertEqual(s['path'][-1], [6.6, 5.0])    # 1.4 m in front of home (180°)
                self.assertEqual((s['start_time'], s['once']), (3.0, True))
                self.assertGreater(math.hypot(s['path'][0][0] - 6.6, s['path'][0][1] - 5.0), 2.0)
                stop = self.db.person(receiver).locations[at - 1]
                d = math.hypot(r['at'][0] - stop[0], r['at'][1] - stop[1])
                self.assertTrue(1.0 - 1e-6 <= d <= 1.4 + 1e-6, (receiver, at, d))
                ahead = math.atan2(r['at'][1] - stop[1], r['at'][0] - stop[0])
                self.assertAlmostEqual(math.cos(ahead - stop[2]), 1.0, places=3)
                # facing the robot: the person's yaw is the stop pose's + 180°
                self.assertAlmostEqual(math.cos(math.radians(r['yaw']) - stop[2]), -1.0, places=3)
                for p in ours:
                    xy = p.get('at') or p['path'][-1]
                    self.assertTrue(self.grid.free(xy[0], xy[1], 0.3), (p, receiver, at))
                    self.assertTrue(os.path.isabs(p['body']) and os.path.exists(p['body']))
                self.assertEqual(w['start'], [8.0, 5.0, 180.0])

    def test_world_file_is_loadable_and_absolute(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, 'w.yaml')
            run_world(self.db, 'alice', 'bob', 2, out=path)
            with open(path) as f:
                w = yaml.safe_load(f)
        textures = [w['floor']['texture']] + [b['texture'] for b in w['boxes'] if 'texture' in b]
        self.assertTrue(all(os.path.isabs(t) and os.path.exists(t) for t in textures))
        self.assertEqual(len(w['people']), 4)

    def test_bad_place_named(self):
        db = PeopleDatabase.load(os.path.join(REPO, 'worlds', 'office_people.yaml'))
        db.person('bob').locations[0] = (0.3, 0.3, math.pi)    # facing the corner's walls
        with self.assertRaisesRegex(ValueError, 'no free place in front of'):
            run_world(db, 'alice', 'bob', 1)


class AnswererTest(unittest.TestCase):
    ROLES = ['walker', 'sender', 'receiver', 'someone']
    PEOPLE = [(17.85, 3.0), (6.6, 5.0), (13.4, 3.0), (3.5, 8.9)]

    def ask(self, a, robot, kind, qid, t0=0.0):
        q = {'id': qid, 'kind': kind, 'text': '?'}
        self.assertEqual(a.step(t0, robot, self.PEOPLE, q), [])      # the reaction time first
        got = a.step(t0 + 0.99, robot, self.PEOPLE, q)
        later = a.step(t0 + 3.0, robot, self.PEOPLE, q) + a.step(t0 + 4.0, robot, self.PEOPLE, q)
        return got + later

    def test_sender_receiver_someone(self):
        a = Answerer('alice', 'bob', self.ROLES, seed=1)
        home, at_bob, at_other = (8.0, 5.0, math.pi), (12.0, 3.0, 0.0), (3.5, 7.5, math.pi / 2)
        self.assertEqual(self.ask(a, home, 'name', 'q1_sender_name'),
                         [{'id': 'q1_sender_name', 'kind': 'name', 'value': 'alice'}])
        self.assertEqual(self.ask(a, home, 'name', 'q2_receiver_name')[0]['value'], 'bob')
        self.assertIn('alice', self.ask(a, home, 'message', 'q3_message')[0]['value'])
        self.assertEqual(self.ask(a, at_bob, 'yes_no', 'q4_yes_no')[0]['value'], 'yes')
        self.assertEqual(self.ask(a, at_other, 'yes_no', 'q5_yes_no')[0]['value'], 'no')
        self.assertEqual(self.ask(a, at_bob, 'name', 'q6_sender_name')[0]['value'], '')
        # once per question; the reactions lie in 1-3 s
        self.assertEqual(self.ask(a, home, 'name', 'q1_sender_name'), [])

    def test_missing_answer_then_the_name(self):
        a = Answerer('alice', 'bob', self.ROLES, missing_answer=True, seed=2)
        home = (8.0, 5.0, math.pi)
        self.assertEqual(self.ask(a, home, 'name', 'q2_receiver_name')[0]['value'], '')
        self.assertEqual(self.ask(a, home, 'name', 'q3_receiver_name')[0]['value'], 'bob')

    def test_only_the_person_faced_answers(self):
        a = Answerer('alice', 'bob', self.ROLES, seed=3)
        away = (8.0, 5.0, 0.0)                     # at home but facing away from the sender
        self.assertEqual(self.ask(a, away, 'name', 'q1_sender_name'), [])
        self.assertIsNone(facing((8.0, 5.0, 0.0), self.PEOPLE))
        self.assertEqual(facing((8.0, 5.0, math.pi), self.PEOPLE), 1)
        self.assertIsNone(facing((10.0, 5.0, math.pi), self.PEOPLE))   # 3.4 m: too far
        self.assertEqual(facing((12.0, 3.0, 0.5), self.PEOPLE), 2)     # 29° off: still faced
        self.assertIsNone(facing((12.0, 3.0, 0.7), self.PEOPLE))       # 40°: not

    def test_reaction_time_seeded(self):
        times = []
        for seed in range(20):
            a = Answerer('alice', 'bob', self.ROLES, seed=seed)
            q = {'id': 'q1_sender_name', 'kind': 'name'}
            a.step(0.0, (8.0, 5.0, math.pi), self.PEOPLE, q)
            times.append(a.pending[0][0])
        self.assertTrue(all(1.0 <= t <= 3.0 for t in times), times)
        self.assertGreater(max(times) - min(times), 1.0)
        b = Answerer('alice', 'bob', self.ROLES, seed=5)
        b.step(0.0, (8.0, 5.0, math.pi), self.PEOPLE, {'id': 'q1_sender_name', 'kind': 'name'})
        self.assertEqual(b.pending[0][0], times[5])


if __name__ == '__main__':
    unittest.main()


class DegradedLocalizationLaunchTest(unittest.TestCase):
    """The real stack's "localization degraded" runs: nodes/localization_degrader only when
    sigma-MCL localizes (ground truth cannot be degraded), on the route to the receiver."""

    def args(self, localization):
        import types
        return types.SimpleNamespace(world='office', seed=4, realtime_factor=2.0,
                                     localization=localization, map_dir='', policy='pomdp',
                                     arbiter='priority', time_limit=480, faces='detector',
                                     bag=False)

    def test_degrader_only_with_mcl(self):
        from sigma_robot.messenger_real import launch_xml
        from sigma_robot.messenger_task import scenario
        db = PeopleDatabase.load(os.path.join(REPO, 'worlds', 'office_people.yaml'))
        sc = scenario(4, db.names())
        self.assertEqual(sc['lost_after_s'], 10)          # seed % 5 == 4
        xml = launch_xml(self.args('mcl'), sc, '/tmp/w.yaml', ['walker'], '/tmp/o', None)
        self.assertIn('type="localization_degrader"', xml)
        self.assertIn('<param name="route" value="%d"/>' % sc['receiver_at'], xml)
        self.assertIn('<param name="after" value="10"/>', xml)
        xml = launch_xml(self.args('ground_truth'), sc, '/tmp/w.yaml', ['walker'], '/tmp/o', None)
        self.assertNotIn('localization_degrader', xml)
        sc = scenario(3, db.names())
        xml = launch_xml(self.args('mcl'), sc, '/tmp/w.yaml', ['walker'], '/tmp/o', None)
        self.assertNotIn('localization_degrader', xml)

    def test_lost_after_on_ground_truth_is_refused(self):
        import contextlib
        import io
        from sigma_robot.messenger_task import main
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            rc = main(['--policy', 'msmdp', '--seed', '1', '--out', tempfile.mkdtemp(),
                       '--lost-after', '10'])
        self.assertEqual(rc, 2)
        self.assertIn('--localization mcl', buf.getvalue())
