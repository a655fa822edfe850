#!/usr/bin/python3
"""The messenger POMDP (models/messenger/messenger.pomdp.spudd, thesis §4.2): sizes, the file is
the generator's output, and the Perseus SM policy (uniform b0, 3,500 random beliefs, 60
stages) reproduces the Fig 4.6/4.7 action sequence in the seeded scripted run."""
import os
import subprocess
import tempfile
import unittest

from sigma_robot import messenger_pomdp, pomdp
from sigma_robot.factored import FactoredBelief
from sigma_robot.messenger_scenario import EXPECTED, EXPECTED_FIRST, collapse, run, run_1hz
from sigma_robot.pomdp_testutil import REPO, find_executable

MODEL = os.path.join(REPO, 'models', 'messenger', 'messenger.pomdp.spudd')


class TestMessengerPomdp(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='messenger_pomdp_')
        cls.flat = os.path.join(cls.tmp, 'messenger.pomdp')
        subprocess.check_call([find_executable('mdp'), 'flatten', MODEL, '--out', cls.flat],
                              stdout=subprocess.DEVNULL)
        cls.belief = FactoredBelief.load(cls.flat)
        cls.policy, cls.stats = pomdp.solve_perseus(
            cls.belief.model, beliefs=3500, time_limit=60, selection='sm', seed=1,
            max_iterations=60, strict=False, collection='random')

    def test_file_is_generated(self):
        with open(MODEL) as f:
            self.assertEqual(f.read(), messenger_pomdp.text(),
                             'regenerate: python3 -m sigma_robot.messenger_pomdp %s' % MODEL)

    def test_sizes(self):
        m = self.belief.model
        self.assertEqual((m.num_states, m.num_observations, m.num_actions), (1728, 768, 9))
        self.assertEqual(len(self.belief.state_vars), 9)
        self.assertEqual(len(self.belief.obs_vars), 8)
        self.assertEqual(m.action_names, messenger_pomdp.ACTIONS)
        self.assertAlmostEqual(m.b0.sum(), 1.0)
        self.assertAlmostEqual(m.b0.max(), 1.0 / 1728)          # uniform b0
        self.assertEqual(messenger_pomdp.MAX_DURATIONS['N'], 120)
        self.assertEqual(sum(messenger_pomdp.MAX_DURATIONS.values()), 182)
        self.assertAlmostEqual(m.R.max(), messenger_pomdp.DELIVERY_REWARD - messenger_pomdp.STEP_COST)
        self.assertAlmostEqual(m.R.min(), -messenger_pomdp.STEP_COST)

    def test_fig_4_6_trace_receiver_at_second_location(self):
        self.assertEqual(self.stats['iterations'], 60)
        for seed in range(1, 6):
            world, trace = run(self.policy, self.belief, seed=seed)
            actions = [a for a, _ in trace]
            self.assertEqual(collapse(actions), EXPECTED, 'seed %d: %s' % (seed, actions))
            self.assertTrue(world.delivered)
            self.assertEqual(actions.count('W'), world.arrival)   # waits until the sender came

    def test_fig_4_6_trace_at_1hz(self):
        # The executive at Δχ = 1 s (belief updated each second with the multi-step model,
        # the ΔX policy asked each second) gives the same sequence, with the first route 60 s.
        for seed in (1, 2, 3):
            world, trace = run_1hz(self.policy, self.belief, seed=seed)
            self.assertTrue(world.delivered, seed)
            self.assertEqual(collapse([a for _, a, _, _ in trace]), EXPECTED, seed)
            starts = [(t, a) for t, a, k, _ in trace if k == 1]
            n1 = [t for t, a in starts if a == 'N'][0]
            self.assertEqual([a for t, a in starts if t > n1][0], 'C')
            self.assertEqual([t for t, a in starts if a == 'C'][0] - n1, 60)
        # beta_k = k / K_a applied every second makes the 120-s navigation look finished
        # after ~30 s, so the robot localizes mid-route and never arrives.
        world, trace = run_1hz(self.policy, self.belief, seed=1, hazard=False,
                               max_seconds=300)
        self.assertFalse(world.delivered)
        acts = collapse([a for _, a, _, _ in trace])
        self.assertEqual(acts[5:8], ['N', 'L', 'N'])

    def test_receiver_at_first_location(self):
        world, trace = run(self.policy, self.belief, seed=1, receiver_at=1)
        self.assertEqual(collapse([a for a, _ in trace]), EXPECTED_FIRST)
        self.assertTrue(world.delivered)

    def test_belief_after_confirm_no(self):
        # After the first "no" the belief is certain the person is not the receiver.
        world, trace = run(self.policy, self.belief, seed=2, max_steps=9)
        acts = [a for a, _ in trace]
        self.assertEqual(collapse(acts)[-2:], ['C', 'GNG'])
        marg = self.belief.marginals()
        self.assertGreater(marg['msg']['has'], 0.99)
        self.assertGreater(marg['tloc']['loc'], 0.9)
        self.assertGreater(marg['conf']['never'], 0.99)   # new location, not yet asked


if __name__ == '__main__':
    unittest.main()
