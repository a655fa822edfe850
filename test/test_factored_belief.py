#!/usr/bin/python3
"""sigma_robot.factored belief tracking with factored observations against hand-computed
beliefs: full and partial observations {var: value}, the Δχ multi-step update, set_state /
set_marginals, errors; and the MDP policy lookup by {var: value}."""
import os
import subprocess
import tempfile
import unittest

import numpy as np

from sigma_robot.factored import FactoredBelief, FactoredPolicy, step_beta, step_hazard
from sigma_robot.pomdp_testutil import REPO, find_executable

# Two state variables, two observation variables; a flips with 0.2 / 0.3, b stays;
# o1 sees a' (p: 0.9 if x, 0.2 if y), o2 sees b' (r: 0.6 if u, 0.1 if v).
MODEL = """
(variables (a x y) (b u v))
(observations (o1 p q) (o2 r s))
action act
  a (a (x (a' (x (0.8)) (y (0.2)))) (y (a' (x (0.3)) (y (0.7)))))
  b (SAMEb)
  observe
    o1 (a' (x (o1' (p (0.9)) (q (0.1)))) (y (o1' (p (0.2)) (q (0.8)))))
    o2 (b' (u (o2' (r (0.6)) (s (0.4)))) (v (o2' (r (0.1)) (s (0.9)))))
  endobserve
endaction
action other
  observe
    o1 (o1' (p (0.5)) (q (0.5)))
    o2 (o2' (r (0.5)) (s (0.5)))
  endobserve
  cost (a (x (1)) (y (0)))
endaction
action look
  observe
    o1 (a' (x (o1' (p (1)) (q (0)))) (y (o1' (p (0)) (q (1)))))
  endobserve
endaction
reward (0)
discount 0.9
"""


class TestFactoredBelief(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='factored_belief_')
        spudd = os.path.join(cls.tmp, 'tiny.spudd')
        with open(spudd, 'w') as f:
            f.write(MODEL)
        cls.flat = os.path.join(cls.tmp, 'tiny.pomdp')
        subprocess.check_call([find_executable('mdp'), 'flatten', spudd, '--out', cls.flat],
                              stdout=subprocess.DEVNULL)
        cls.policy = os.path.join(cls.tmp, 'tiny.policy')
        subprocess.check_call([find_executable('mdp'), 'solve', spudd, '--out', cls.policy],
                              stdout=subprocess.DEVNULL)

    def setUp(self):
        self.bel = FactoredBelief.load(self.flat)

    def test_full_observation(self):
        # Prediction: P(a'=x) = .5*.8 + .5*.3 = .55; b' stays uniform. Joint, unnormalised:
        # (x,u) .55*.5*.9*.6 = .1485, (x,v) .02475, (y,u) .45*.5*.2*.6 = .027, (y,v) .0045.
        p = self.bel.update('act', {'o1': 'p', 'o2': 'r'})
        self.assertAlmostEqual(p, 0.20475, places=9)
        m = self.bel.marginals()
        self.assertAlmostEqual(m['a']['x'], (0.1485 + 0.02475) / 0.20475, places=9)
        self.assertAlmostEqual(m['b']['u'], (0.1485 + 0.027) / 0.20475, places=9)
        self.assertAlmostEqual(self.bel.belief[self.bel.state_index({'a': 'x', 'b': 'u'})],
                               0.1485 / 0.20475, places=9)
        self.assertEqual(self.bel.most_likely(), {'a': 'x', 'b': 'u'})

    def test_partial_observation_sums_over_missing_variables(self):
        p = self.bel.update('act', {'o1': 'p'})        # o2 not reported
        self.assertAlmostEqual(p, 0.55 * 0.9 + 0.45 * 0.2, places=9)
        m = self.bel.marginals()
        self.assertAlmostEqual(m['a']['x'], 0.495 / 0.585, places=9)
        self.assertAlmostEqual(m['b']['u'], 0.5, places=9)
        self.bel.reset()
        self.assertAlmostEqual(self.bel.update('act', {}), 1.0, places=9)
        self.assertAlmostEqual(self.bel.marginals()['a']['x'], 0.55, places=9)
        self.assertEqual(len(self.bel.observation_indices({'o2': 's'})), 2)

    def test_multistep_step_update(self):
        # beta = 0.5: P(a'=x) = .5*.5 + .5*.55 = .525; then o1 = p.
        self.assertAlmostEqual(step_beta(4, 8), 0.5)
        self.assertEqual(step_beta(12, 8), 1.0)
        p = self.bel.update('act', {'o1': 'p'}, beta=step_beta(4, 8))
        self.assertAlmostEqual(p, 0.525 * 0.9 + 0.475 * 0.2, places=9)
        self.assertAlmostEqual(self.bel.marginals()['a']['x'], 0.4725 / 0.5675, places=9)
        # beta = 0: nothing moves, only the observation weighs in.
        self.bel.reset()
        self.bel.update('act', {'o1': 'q'}, beta=0.0)
        self.assertAlmostEqual(self.bel.marginals()['a']['x'], 0.1 / (0.1 + 0.8), places=9)
        # beta = 1 is the whole-action update.
        b1 = FactoredBelief.load(self.flat)
        b1.update('act', {'o1': 'p', 'o2': 's'})
        self.bel.reset()
        self.bel.update('act', {'o1': 'p', 'o2': 's'}, beta=1.0)
        np.testing.assert_allclose(self.bel.belief, b1.belief, atol=1e-12)

    def test_step_hazard_completes_linearly(self):
        K = 120
        running = 1.0
        for k in range(1, K + 1):
            running *= 1 - step_hazard(k, K)
            self.assertAlmostEqual(1 - running, float(k) / K, places=12)
        self.assertEqual(step_hazard(200, K), 1.0)
        # beta_k = k / K applied every step: almost surely complete by k = 30.
        run_beta = 1.0
        for k in range(1, 31):
            run_beta *= 1 - step_beta(k, K)
        self.assertLess(run_beta, 0.03)

    def test_set_state_and_marginals(self):
        self.bel.set_state({'a': 'y', 'b': 'v'})
        self.assertEqual(self.bel.belief[self.bel.state_index({'a': 'y', 'b': 'v'})], 1.0)
        self.bel.update('act', {'o1': 'p'})
        # a' from y: x .3, y .7; o1 = p: .3*.9 = .27 vs .7*.2 = .14.
        self.assertAlmostEqual(self.bel.marginals()['a']['x'], 0.27 / 0.41, places=9)
        self.assertEqual(self.bel.marginals()['b']['v'], 1.0)
        self.bel.set_marginals({'a': {'x': 0.7, 'y': 0.3}})
        self.assertAlmostEqual(self.bel.belief[self.bel.state_index({'a': 'x', 'b': 'v'})],
                               0.35, places=12)

    def test_errors_name_the_problem(self):
        with self.assertRaisesRegex(ValueError, "'z' is not a value of o1"):
            self.bel.update('act', {'o1': 'z'})
        with self.assertRaisesRegex(KeyError, 'not observation variables'):
            self.bel.update('act', {'nope': 'p'})
        with self.assertRaisesRegex(KeyError, 'no value for'):
            self.bel.observation_index({'o1': 'p'})
        self.bel.set_state({'a': 'y', 'b': 'u'})
        with self.assertRaisesRegex(ValueError, 'probability 0'):
            self.bel.update('look', {'o1': 'p'})      # look sees a exactly
        self.assertEqual(self.bel.update('look', {'o1': 'q'}), 1.0)
        with self.assertRaises(ValueError):
            self.bel.update('act', {}, beta=1.5)

    def test_policy_lookup(self):
        # 'other' costs 1 in a = x, 'act' and 'look' nothing: V = 0, ties go to the first (act).
        pol = FactoredPolicy.load(self.policy)
        self.assertEqual(pol.actions, ['act', 'other', 'look'])
        for a in ('x', 'y'):
            for b in ('u', 'v'):
                self.assertEqual(pol.action({'a': a, 'b': b}), 'act')
                self.assertAlmostEqual(pol.value({'a': a, 'b': b}), 0.0)
        self.assertEqual(pol.action({'a': 1, 'b': 0}), 'act')
        with self.assertRaisesRegex(KeyError, "no value for variable 'b'"):
            pol.action({'a': 'x'})
        with self.assertRaisesRegex(ValueError, 'is not a value of a'):
            pol.action({'a': 'w', 'b': 'u'})

    def test_messenger_policy_lookup(self):
        nav = FactoredPolicy.load(os.path.join(REPO, 'models', 'messenger', 'navigator.policy'))
        s = dict(has_message='yes', receiver_name='p1', sender_name='p4', at_location='false',
                 has_location='true', location_unreachable='false',
                 receiver_unreachable='false', battery_low='false', uncertain_location='false')
        self.assertEqual(nav.action(s), 'navigate')
        self.assertEqual(nav.action(dict(s, uncertain_location='true')), 'localize')
        self.assertEqual(nav.action(dict(s, battery_low='true')), 'go_home')
        self.assertGreater(nav.value(s), nav.value(dict(s, battery_low='true')))


if __name__ == '__main__':
    unittest.main()
