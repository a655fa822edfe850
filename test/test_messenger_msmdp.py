#!/usr/bin/python3
"""The messenger MS-MDP (thesis Ch. 3): the three SPUDD files over Table 3.1's 13 variables are
the generator's output, `mdp solve` reproduces the committed policies, the Fig 3.3 key frames
give the thesis' actions under the navigator-priority arbiter, the value-based arbiter
resolves a conflict by Q_N + Q_D, and on the reduced domain the simulated joint optimum
matches its SPUDD value."""
import json
import os
import shutil
import subprocess
import tempfile
import unittest

from sigma_robot import messenger_msmdp as mm
from sigma_robot.factored import FactoredPolicy
from sigma_robot.msmdp import MODULES, MessengerMsmdp, simulate
from sigma_robot.pomdp_testutil import REPO, find_executable

MODELS = os.path.join(REPO, 'models', 'messenger')


def solve(spudd, out):
    r = subprocess.run([find_executable('mdp'), 'solve', spudd, '--out', out],
                       stdout=subprocess.PIPE, universal_newlines=True, check=True)
    return json.loads(r.stdout.strip().splitlines()[-1])


def fig_3_3_frames(dom):
    """The key frames of Fig 3.3 as global states (each changes the variables it lists)."""
    s0 = dom.idle_state()
    s1 = dict(s0, person_close='true', voice_heard='true')
    s2 = dict(s1, has_message='yes', has_location='true', voice_heard='false',
              sender_name='p4', receiver_name='p1')
    s3 = dict(s2, person_close='false', uncertain_location='true')
    s4 = dict(s3, uncertain_location='false', at_location='true', voice_heard='true',
              yes_no='yes', person_close='true')
    s5 = dict(s0, battery_low='true')   # message given, away from the location
    return [(s1, ('wait', 'ask', 'happy')),        # N: -  D: ask  G: smile
            (s2, ('navigate', 'mute', 'neutral')),
            (s3, ('localize', 'mute', 'neutral')),  # N: localize  D: -  G: -
            (s4, ('wait', 'give_message', 'happy')),
            (s5, ('go_home', 'mute', 'neutral'))]


class TestMessengerMsmdp(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='messenger_msmdp_')
        cls.stats = {}
        for m in MODULES:
            shutil.copy(os.path.join(MODELS, m + '.spudd'), cls.tmp)
            cls.stats[m] = solve(os.path.join(cls.tmp, m + '.spudd'),
                                 os.path.join(cls.tmp, m + '.policy'))

    def test_files_are_generated(self):
        dom = mm.Domain()
        self.assertEqual(len(dom.vars), 13)
        for m in MODULES:
            with open(os.path.join(MODELS, m + '.spudd')) as f:
                self.assertEqual(f.read(), dom.submdp_text(m), 'regenerate: cd src && python3 '
                                 '-m sigma_robot.messenger_msmdp ../models/messenger')

    def test_sizes_and_committed_policies(self):
        self.assertEqual(self.stats['navigator']['states'], 3 * 5 * 5 * 2 ** 6)
        self.assertEqual(self.stats['dialogue']['states'], 3 * 5 * 5 * 2 ** 4 * 3)
        for m in MODULES:
            self.assertTrue(self.stats[m]['converged'], m)
            with open(os.path.join(self.tmp, m + '.policy')) as f:
                fresh = [l for l in f if not l.startswith('source ')]
            with open(os.path.join(MODELS, m + '.policy')) as f:
                committed = [l for l in f if not l.startswith('source ')]
            self.assertEqual(fresh, committed, '%s.policy is stale: re-solve with mdp solve' % m)
        nav = FactoredPolicy.load(os.path.join(MODELS, 'navigator.policy'))
        self.assertEqual(nav.actions, mm.NAV_ACTIONS)

    def test_fig_3_3_trace_priority_arbiter(self):
        agent = MessengerMsmdp.load(self.tmp, arbiter='priority')
        for i, (state, expected) in enumerate(fig_3_3_frames(agent.domain)):
            self.assertEqual(agent.act(state), expected, 'Fig 3.3 key frame %d' % (i + 1))

    def test_value_arbiter_resolves_by_q(self):
        pri = MessengerMsmdp.load(self.tmp, arbiter='priority')
        val = MessengerMsmdp.load(self.tmp, arbiter='value')
        dom = pri.domain
        # A sender walks up while the battery is low: N says go home, D says ask.
        s = dict(dom.idle_state(), person_close='true', battery_low='true')
        nav, dlg, _ = pri.proposals(s)
        self.assertTrue(mm.conflict(nav, dlg), (nav, dlg))
        self.assertEqual(pri.act(s)[:2], (nav, 'mute'))
        n, d, _ = val.act(s)
        self.assertFalse(mm.conflict(n, d))
        options = [(nav, 'mute')] + [(x, dlg) for x in mm.NAV_ACTIONS if not mm.conflict(x, dlg)]
        scores = dict((o, val.q('navigator', s, o[0]) + val.q('dialogue', s, o[1]))
                      for o in options)
        self.assertAlmostEqual(scores[(n, d)], max(scores.values()))
        # No conflict: both arbiters pass the proposals through.
        frame = fig_3_3_frames(dom)[0][0]
        self.assertEqual(val.act(frame), pri.act(frame))

    def test_reduced_joint_value_matches_simulation(self):
        d = tempfile.mkdtemp(prefix='messenger_joint_')
        mm.write_all(d, reduced=True)
        st = solve(os.path.join(d, 'joint_reduced.spudd'), os.path.join(d, 'joint.policy'))
        self.assertEqual(st['states'], 4608)
        joint = FactoredPolicy.load(os.path.join(d, 'joint.policy'))
        self.assertEqual(len(joint.actions), len(mm.JOINT_ACTIONS))
        dom = mm.Domain(reduced=True)
        v = joint.value(dom.idle_state())
        mean, se = simulate(dom, lambda s: tuple(joint.action(s).split('__')), 300, 100, 7)
        # 100 steps truncate 0.95^100 < 0.6 % of the value.
        self.assertLess(abs(mean - v), 3 * se + 0.05, (mean, se, v))


if __name__ == '__main__':
    unittest.main()
