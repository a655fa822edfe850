"""run_task (the headless task runner) against mocked servers: a whole seeded waiter task with
mock_stack in the reception's room and people (judged against the mock's ground truth), and
the clear failures when the stack is missing."""
import json
import os
import shutil
import tempfile
import unittest

from sigma_robot.supervisor.run_task import groups_of, served
from sigma_robot.testing import exe, last_json, run


class HelpersTest(unittest.TestCase):
    def test_groups_and_served(self):
        pts = [(0, 0), (1, 0), (0.5, 1), (10, 10), (20, 0), (21, 0)]
        g = groups_of(pts)
        self.assertEqual(len(g), 2)                       # the lone person is no group
        self.assertAlmostEqual(g[0][0], 0.5)
        self.assertAlmostEqual(g[0][1], 1.0 / 3)
        self.assertEqual(g[0][2], 3)
        self.assertEqual(served(g, [(1.0, 1.5)]), [0])
        self.assertEqual(served(g, [(5, 5)]), [])


class RunTaskTest(unittest.TestCase):
    def setUp(self):
        self.out = tempfile.mkdtemp(prefix='run_task_test_')

    def tearDown(self):
        shutil.rmtree(self.out)

    def task(self, *extra, **kw):
        return run([exe('run_task'), 'waiter', '--world', 'reception', '--out', self.out] +
                   list(extra), check=False, timeout=kw.get('timeout', 240))

    def test_mock_task(self):
        r = self.task('--seed', '3', '--mock', '--mock-speed', '4',
                      '--param', '/waiter/serve_pause=2', '--param', '/waiter/scan_time=1',
                      '--param', '/sim_people/initial_food=0.4',
                      '--param', '/sim_people/take_amount=0.1',
                      '--param', '/sim_people/p_yes=1.0', '--param', '/sim_people/p_missing=0',
                      '--param', '/sim_people/p_take=1.0', '--param', '/sim_people/steal_rate=0')
        res = last_json(r.stdout)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr[-2000:])
        self.assertTrue(res['success'], res)
        self.assertEqual(res['groups_total'], 4)             # the reception's four groups
        self.assertEqual(res['groups_served'], 4)            # one piece of food each
        self.assertGreaterEqual(res['offers'], 4)             # one may go unanswered
        self.assertLess(res['docking_error_m'], 0.01)        # the mock docks exactly
        self.assertEqual(res['contacts'], 0)
        self.assertGreater(res['sim_time_s'], 10)
        with open(os.path.join(self.out, 'timeline.json')) as f:
            tl = json.load(f)
        states = [e['to'] for e in tl['events'] if e['kind'] == 'state']
        # The waiter publishes its first 'start' event as it comes up, possibly before the
        # runner's subscriber has connected (a loaded machine); the task's own states follow.
        if states and states[0] == 'start':
            states = states[1:]
        self.assertEqual(states[:2], ['to_serve_location', 'serving'])
        self.assertEqual(states[-3:], ['go_to_base', 'start', 'done'])
        self.assertGreater(len(tl['path']), 10)
        self.assertGreater(os.path.getsize(os.path.join(self.out, 'run.png')), 10000)
        wavs = [f for f in os.listdir(os.path.join(self.out, 'speech')) if f.endswith('.wav')]
        self.assertGreaterEqual(len(wavs), 4 + 4 + 2)        # offers, help yourself, no food...

    def test_missing_navigator(self):
        r = self.task('--mock', '--wait-stack', '15', '--param', '/mock_stack/serve_move_base=false')
        self.assertEqual(r.returncode, 2)
        res = last_json(r.stdout)
        self.assertFalse(res['success'])
        self.assertIn('/move_base/status (the navigator', res['error'])
        self.assertNotIn('/amcl_pose', res['error'])          # the mock has sigma-MCL's topics

    def test_stack_that_does_not_launch(self):
        bad = os.path.join(self.out, 'bad_stack.launch')
        with open(bad, 'w') as f:
            f.write('<launch><include file="/no/such/navigation.launch"/></launch>\n')
        r = self.task('--stack', bad, '--wait-stack', '30', timeout=90)
        self.assertEqual(r.returncode, 2)
        err = last_json(r.stdout)['error']
        self.assertIn('roslaunch', err)
        self.assertIn('/no/such/navigation.launch', err)

    def test_missing_stack_file(self):
        r = self.task('--stack', '/no/such/stack.launch', timeout=30)
        self.assertEqual(r.returncode, 2)
        self.assertIn('/no/such/stack.launch does not exist', last_json(r.stdout)['error'])


if __name__ == '__main__':
    unittest.main()
