#!/usr/bin/python3
"""The Python binding sigma_robot.pomdp (what the supervisor calls): load a model and a policy,
track a belief, pick an action, V(b); errors are Python exceptions naming line and token."""
import os
import tempfile
import unittest

import numpy as np

from sigma_robot.pomdp_testutil import BENCH

from sigma_robot import pomdp


class TestPomdpBinding(unittest.TestCase):
    def setUp(self):
        self.model = pomdp.Model.load(os.path.join(BENCH, 'tiger.95.POMDP'))

    def test_msg_package_still_imports(self):
        import sigma_robot.msg  # noqa: F401  catkin's generated messages beside _pomdp

    def test_model_and_belief_update(self):
        m = self.model
        self.assertEqual((m.num_states, m.num_actions, m.num_observations), (2, 3, 2))
        self.assertEqual(m.action_names, ['listen', 'open-left', 'open-right'])
        np.testing.assert_allclose(m.b0, [0.5, 0.5])
        b = m.update_belief(m.b0, 'listen', 'tiger-left')
        np.testing.assert_allclose(b, [0.85, 0.15], atol=1e-12)
        b = m.update_belief(b, 0, 0)
        np.testing.assert_allclose(b[0], 0.7225 / 0.745, atol=1e-12)
        self.assertAlmostEqual(m.observation_probability(m.b0, 'listen', 'tiger-right'), 0.5)
        with self.assertRaises(ValueError):
            m.update_belief(m.b0, 'jump', 0)
        with self.assertRaises(ValueError):
            m.update_belief(np.ones(3) / 3, 0, 0)

    def test_solve_save_load_act(self):
        m = self.model
        policy, stats = pomdp.solve_perseus(m, beliefs=300, time_limit=30, selection='sm',
                                            seed=5)
        self.assertAlmostEqual(stats['value_b0'], 19.37, delta=0.05)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, 'tiger.alpha')
            policy.save(path)
            loaded = pomdp.Policy.load(path, m)
        self.assertEqual(len(loaded), len(policy))
        self.assertAlmostEqual(loaded.value(m.b0), stats['value_b0'], places=9)
        self.assertEqual(loaded.action_name(m, m.b0), 'listen')
        # After hearing the tiger on the left three times, open the right door.
        b = m.b0
        for _ in range(3):
            b = m.update_belief(b, 'listen', 'tiger-left')
        self.assertEqual(m.action_names[loaded.action(b)], 'open-right')
        self.assertGreater(loaded.value(b), loaded.value(m.b0))
        mean, err = pomdp.evaluate(m, loaded, runs=5000, horizon=150, seed=2)
        self.assertAlmostEqual(mean, stats['value_b0'], delta=4 * err + 0.05)

    def test_bounds_hsvi_and_reward_share(self):
        m = self.model
        policy, stats = pomdp.solve_hsvi(m, time_limit=1e9, target_gap=1e-3, max_trials=400)
        self.assertAlmostEqual(stats['value_b0'], 19.371, delta=0.01)
        self.assertGreaterEqual(stats['upper_b0'], stats['value_b0'] - 1e-9)
        self.assertLessEqual(stats['gap'], 1e-3 + 1e-9)
        # Tiger's policy opens the safe door (+10) in most runs within 100 steps.
        self.assertGreater(pomdp.positive_reward_share(m, policy, runs=500, seed=1), 0.95)
        _, ps = pomdp.solve_perseus(m, beliefs=100, time_limit=1e9, max_iterations=300,
                                    collection='random', seed=2)
        self.assertGreaterEqual(ps['upper_b0'], ps['value_b0'] - 1e-9)
        self.assertIn('stalled', ps)

    def test_parse_error_names_line_and_token(self):
        with self.assertRaises(pomdp.ParseError) as ctx:
            pomdp.Model.parse('discount: 0.9\nstates: 2\nactions: 1\nobservations: 1\n'
                              'T: 0 : 0 : 5 1.0\n')
        self.assertIn(':5: at token \'5\'', str(ctx.exception))


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('sigma_robot', 'test_pomdp_binding', TestPomdpBinding)
