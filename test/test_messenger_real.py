"""HOMER the messenger on the real simulator stack (issue 15): one seeded delivery under the
POMDP and one under the MS-MDP (seed 6: alice sends to bob, who stands at his first location;
sim.launch with the people, the map loader, ground-truth localization, the navigator, the face
detector on the colour view, the 1-Hz observation node, the page with the simulated answers,
speech, the executive node; realtime factor 2). Asserts the delivery to the right person by
ground truth, zero contacts, the questions, the policy's action sequence, the outputs."""
import json
import os
import shutil
import tempfile
import unittest

from sigma_robot.testing import exe, run

POMDP_ACTIONS = ['W', 'ASN', 'ARN', 'AM', 'GNG', 'N', 'W', 'C', 'GM']
MSMDP_ACTIONS = ['wait/mute', 'wait/ask', 'get_new_goal/mute', 'navigate/mute', 'wait/mute',
                 'wait/confirm', 'wait/give_message']


class MessengerRealStackTest(unittest.TestCase):
    def setUp(self):
        self.out = tempfile.mkdtemp(prefix='messenger_real_')

    def tearDown(self):
        shutil.rmtree(self.out, ignore_errors=True)

    def deliver(self, *policy):
        r = run([exe('run_task'), 'messenger', '--world', 'office', '--seed', '6', '--out',
                 self.out, '--realtime-factor', '2', '--time-limit', '300',
                 '--wall-limit', '400'] + list(policy), check=False, timeout=600)
        res = json.loads(r.stdout.strip().splitlines()[-1])
        self.assertEqual(r.returncode, 0, (res, r.stderr[-2000:]))
        for k in ('delivered', 'right_person', 'contacts', 'sim_time_s', 'questions',
                  'locations_tried'):
            self.assertIn(k, res)
        self.assertTrue(res['delivered'] and res['right_person'], res)
        self.assertEqual((res['sender'], res['receiver'], res['receiver_at']), ('alice', 'bob', 1))
        self.assertEqual(res['contacts'], 0, res)
        self.assertEqual(res['locations_tried'], 1, res)
        self.assertEqual(res['missed_observations'], 0, res)
        self.assertLess(res['sim_time_s'], 150, res)
        with open(os.path.join(self.out, 'timeline.json')) as f:
            tl = json.load(f)
        self.assertEqual(tl['result']['seed'], 6)
        end = tl['path'][-1]                      # at bob's first location (12, 3) by truth
        self.assertLess(abs(end[1] - 12.0) + abs(end[2] - 3.0), 0.6, end)
        gm = [e for e in tl['events'] if e['kind'] == 'give_message']
        self.assertEqual([e['to'] for e in gm], ['receiver'])
        for f in ('run.png', 'trace.txt', 'world.yaml', 'run.launch'):
            self.assertTrue(os.path.getsize(os.path.join(self.out, f)) > 100, f)
        self.assertTrue(any(n.endswith('.wav') for n in os.listdir(os.path.join(self.out,
                                                                                'speech'))))
        return res, tl

    def test_pomdp_delivery(self):
        res, tl = self.deliver('--policy', 'pomdp')
        self.assertEqual(res['actions'], POMDP_ACTIONS)
        self.assertEqual(res['questions'], 4)              # 3 from the sender + the yes/no
        # the face detector saw the sender walk up before the first question
        ask = next(e['t'] for e in tl['timeline'] if e['action'] == 'ASN')
        self.assertTrue(any(e['obs'].get('fv') == 'true' for e in tl['timeline']
                            if e['t'] < ask))

    def test_msmdp_delivery(self):
        res, _ = self.deliver('--policy', 'msmdp', '--arbiter', 'priority')
        self.assertEqual(res['actions'], MSMDP_ACTIONS)
        self.assertEqual(res['questions'], 4)


if __name__ == '__main__':
    unittest.main()
