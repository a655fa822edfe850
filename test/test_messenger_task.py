"""HOMER the messenger on the in-process mock (issue 15 items 3-4): the POMDP executive's
Fig 4.6/4.7 action sequence when the first location fails, the MS-MDP executive with both
arbiters, and `run_task messenger` printing its JSON line for each policy."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from sigma_robot import messenger_task
from sigma_robot.messenger_executive import MsmdpExecutive, PomdpExecutive
from sigma_robot.messenger_mock import MockMessengerWorld
from sigma_robot.messenger_people import PeopleDatabase
from sigma_robot.messenger_scenario import EXPECTED, EXPECTED_FIRST, collapse
from sigma_robot.msmdp import MessengerMsmdp

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUN_TASK = 'import sys; from sigma_robot.supervisor.run_task import main; sys.exit(main())'


class MessengerTaskTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='messenger_task_')
        cls.policy, cls.belief = messenger_task.pomdp_policy(cls.tmp)   # one Perseus solve
        cls.alpha = [os.path.join(cls.tmp, f) for f in os.listdir(cls.tmp)
                     if f.endswith('.alpha')][0]
        cls.db = PeopleDatabase.load(os.path.join(REPO, 'worlds', 'office_people.yaml'))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def pomdp(self, **kw):
        w = MockMessengerWorld(self.db, 'dave', 'alice', seed=1, **kw)
        ex = PomdpExecutive(self.policy, self.belief, w, self.db)
        return ex, ex.run(600)

    def test_fig_4_6_first_location_fails(self):
        # alice is not at her first location (someone there says "no"); the localization is
        # degraded 10 s into the second route: W ASN ARN AM GNG N C GNG N L N C GM
        ex, r = self.pomdp(receiver_at=2, lost_after_s=10, lost_route=2)
        self.assertEqual(collapse([e['action'] for e in ex.timeline]), EXPECTED)
        self.assertTrue(r['right_person'])
        self.assertEqual((r['locations_tried'], r['questions']), (2, 5))
        self.assertEqual(ex.impossible, 0)
        ls = [e for e in ex.timeline if e['action'] == 'L']
        self.assertEqual(len(ls), 20)                        # L runs its K_L = 20 s
        # the second route: ~8.6 s lost-free driving needed after the localization
        self.assertGreater(r['sim_time_s'], 100)

    def test_receiver_at_first_location(self):
        ex, r = self.pomdp(receiver_at=1)
        self.assertEqual(collapse([e['action'] for e in ex.timeline]), EXPECTED_FIRST)
        self.assertEqual((r['locations_tried'], r['questions'], r['sim_time_s']), (1, 4, 40))

    def test_missing_answer_is_asked_again(self):
        ex, r = self.pomdp(receiver_at=1, missing_answer=True)
        acts = collapse([e['action'] for e in ex.timeline])
        self.assertTrue(r['right_person'])
        self.assertEqual(acts.count('ARN'), 2, acts)          # the thesis' repeated question
        self.assertGreater(r['questions'], 4)

    def test_navigation_preempted_when_receiver_met(self):
        # carol (receiver at her 2nd location) steps in front of the robot 10 s into the
        # first route: 2 s of faces later the POMDP pre-empts N with C, she says yes: GM
        w = MockMessengerWorld(self.db, 'dave', 'carol', seed=1, receiver_at=2, met_after_s=10)
        ex = PomdpExecutive(self.policy, self.belief, w, self.db)
        r = ex.run(400)
        starts = [(e['t'], e['action']) for i, e in enumerate(ex.timeline)
                  if i == 0 or ex.timeline[i - 1]['action'] != e['action']]
        self.assertEqual([a for _, a in starts][-3:], ['N', 'C', 'GM'])
        n, c = starts[-3][0], starts[-2][0]
        self.assertLess(c - n, 20)                           # long before the route's end
        self.assertEqual(w.cancelled, 1)                     # the navigation was cancelled
        self.assertTrue(r['right_person'])
        self.assertEqual(r['locations_tried'], 1)

    def test_aborted_route_to_the_last_location_is_retried(self):
        # alice is at her 2nd location; the navigator aborts the route there at once (someone
        # on the stop pose, real-stack seeds 3 and 9): both policies try it again, deliver
        ex, r = self.pomdp(receiver_at=2, abort_routes=(2,))
        self.assertTrue(r['right_person'], collapse([e['action'] for e in ex.timeline]))
        self.assertEqual((ex.gen.sent, r['locations_tried']), ({0: 1, 1: 2}, 2))
        agent = MessengerMsmdp.load(os.path.join(REPO, 'models', 'messenger'))
        w = MockMessengerWorld(self.db, 'dave', 'alice', seed=1, receiver_at=2, abort_routes=(2,))
        ex = MsmdpExecutive(agent, w, self.db)
        r = ex.run(600)
        self.assertTrue(r['right_person'])
        self.assertEqual((ex.gen.sent, w.routes, r['locations_tried']), ({0: 1, 1: 2}, 3, 2))

    def test_msmdp_both_arbiters(self):
        for arb in ('priority', 'value'):
            agent = MessengerMsmdp.load(os.path.join(REPO, 'models', 'messenger'), arbiter=arb)
            w = MockMessengerWorld(self.db, 'dave', 'alice', seed=1, receiver_at=2,
                                   lost_after_s=10, lost_route=2)
            ex = MsmdpExecutive(agent, w, self.db)
            r = ex.run(600)
            self.assertTrue(r['right_person'], arb)
            navs = collapse([e['action'][0] for e in ex.timeline])
            self.assertEqual(navs, ['wait', 'get_new_goal', 'navigate', 'wait', 'get_new_goal',
                                    'navigate', 'localize', 'navigate', 'wait'], arb)
            self.assertEqual(r['locations_tried'], 2)

    def cli(self, *args):
        out = os.path.join(self.tmp, 'out')
        shutil.rmtree(out, ignore_errors=True)
        r = subprocess.run([sys.executable, '-c', RUN_TASK, 'messenger', '--world', 'office',
                            '--out', out] + list(args) + ([] if '--sim' in args else ['--mock']), stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, universal_newlines=True, timeout=120)
        res = json.loads(r.stdout.strip().splitlines()[-1])
        if 'error' in res:
            return r.returncode, res
        with open(os.path.join(out, 'timeline.json')) as f:
            self.assertEqual(json.load(f)['result']['seed'], res['seed'])
        return r.returncode, res

    def test_run_task_messenger_each_policy(self):
        code, res = self.cli('--policy', 'pomdp', '--seed', '3', '--policy-file', self.alpha)
        self.assertEqual(code, 0, res)
        for k in ('delivered', 'right_person', 'contacts', 'sim_time_s', 'questions',
                  'locations_tried'):
            self.assertIn(k, res)
        self.assertTrue(res['right_person'])
        self.assertEqual((res['receiver_at'], res['missing_answer']), (2, True))   # seed 3
        self.assertEqual(res['locations_tried'], 2)
        for arb in ('priority', 'value'):
            code, res = self.cli('--policy', 'msmdp', '--arbiter', arb, '--seed', '4')
            self.assertEqual(code, 0, res)
            self.assertTrue(res['right_person'])
            self.assertEqual(res['lost_after_s'], 10)                               # seed 4
            self.assertIn('localize/mute', res['actions'])
        code, res = self.cli('--policy', 'msmdp', '--sim', '--met-after', '5')
        self.assertEqual(code, 2)
        self.assertIn('mock-only', res['error'])


if __name__ == '__main__':
    unittest.main()
