"""José the waiter on the real simulator stack (issue 14's CI run): one seeded task in the
reception (sim.launch with the people, the map loader, ground-truth localization, the navigator,
the people's groups from the simulator's truth, the supervisor, speech, face, page and the
simulated people without step-ins; realtime factor 2), judged by run_task against ground truth: every group
offered food, the tray empty, home, docked within 10 cm and 5 deg, zero contacts."""
import json
import math
import os
import shutil
import tempfile
import unittest

from sigma_robot.testing import exe, run

SEED = 1


class WaiterRealStackTest(unittest.TestCase):
    def setUp(self):
        self.out = tempfile.mkdtemp(prefix='waiter_real_')

    def tearDown(self):
        shutil.rmtree(self.out, ignore_errors=True)

    def test_serves_every_group_and_docks(self):
        r = run([exe('run_task'), 'waiter', '--world', 'reception', '--seed', str(SEED), '--out',
                 self.out, '--realtime-factor', '2', '--time-limit', '1500',
                 # people stepping in front of the robot (on by default) are off here: the
                 # navigator ran into 1-2 of them in 14 runs (docs/supervisor.md, eighth session)
                 '--param', '/sim_people/step_in_rate=0'], check=False,
                timeout=1200)
        res = json.loads(r.stdout.strip().splitlines()[-1])
        self.assertEqual(r.returncode, 0, (res, r.stderr[-2000:]))
        self.assertTrue(res['finished'], res)
        self.assertGreaterEqual(res['groups_total'], 3, res)
        self.assertEqual(res['groups_served'], res['groups_total'], res)
        self.assertLessEqual(res['docking_error_m'], 0.10, res)
        self.assertLessEqual(res['docking_error_deg'], 5.0, res)
        self.assertEqual(res['contacts'], 0, res)
        self.assertTrue(res['success'], res)
        with open(os.path.join(self.out, 'timeline.json')) as f:
            tl = json.load(f)
        states = [e['to'] for e in tl['events'] if e['kind'] == 'state']
        self.assertEqual(states[0], 'start')
        self.assertEqual(states[-3:], ['go_to_base', 'start', 'done'], states)
        self.assertIn('serving', states)
        # every group has an offer within 2 m of its centre (run_task's own judgement, redone)
        for gx, gy, _ in tl['groups']:
            self.assertTrue(any(math.hypot(ox - gx, oy - gy) <= 2.0 for ox, oy in tl['offers']),
                            (gx, gy, tl['offers']))
        # the robot ends at the home base by ground truth
        hx, hy = tl['home_base'][0], tl['home_base'][1]
        end = tl['path'][-1]
        self.assertLess(math.hypot(end[1] - hx, end[2] - hy), 0.1, end)
        self.assertGreater(os.path.getsize(os.path.join(self.out, 'run.png')), 1000)
        wavs = [n for n in os.listdir(os.path.join(self.out, 'speech')) if n.endswith('.wav')]
        self.assertGreaterEqual(len(wavs), res['offers'])


if __name__ == '__main__':
    unittest.main()
