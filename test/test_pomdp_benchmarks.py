#!/usr/bin/python3
"""Acceptance: `pomdp solve` (Perseus, SM, random-walk set) reaches >= 95 % of SARSOP's 60-s
V(b0) lower bound on hallway, hallway2, tiger-grid and Tag within a bounded number of stages,
and Tiger's optimum; each written policy's simulated mean discounted reward is consistent with
its guaranteed V(b0).

Each solve stops as soon as V(b0) reaches the threshold (--target) or after the stage budget
(--iterations, about twice the stages seed 1 needs); no wall-clock limit (--time-limit 1e9),
so a loaded machine makes the test slower, never red. (The 60-s speed is in bench/.)
"""
import os
import shutil
import tempfile
import unittest

from sigma_robot.pomdp_testutil import BENCH, REPO, run_json

CASES = [  # file, threshold (0.95 x SARSOP 60 s), beliefs, stage budget (seed 1 needs)
    (os.path.join(BENCH, 'hallway.POMDP'), 0.944, 1000, 180),  # 89
    (os.path.join(BENCH, 'hallway2.POMDP'), 0.338, 1000, 100),  # 48
    (os.path.join(BENCH, 'tiger-grid.POMDP'), 2.142, 1000, 270),  # 135
    (os.path.join(REPO, 'models', 'tag.pomdp'), -6.5, 5000, 400),  # 184
]


class TestPomdpBenchmarks(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix='pomdp_bench_')

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def check_policy(self, model, policy, value_b0, runs, horizon):
        ev = run_json(['evaluate', model, policy, '--runs', runs, '--horizon', horizon,
                       '--seed', 3])
        self.assertAlmostEqual(ev['value_b0'], value_b0, places=5)
        # V(b0) is a lower bound on the policy's value: the simulation may not fall below it.
        self.assertGreaterEqual(ev['mean_discounted_reward'],
                                value_b0 - 4 * ev['stderr'] - 0.01, ev)
        return ev

    def test_tiger_optimum(self):
        model = os.path.join(BENCH, 'tiger.95.POMDP')
        policy = os.path.join(self.tmp, 'tiger.alpha')
        r = run_json(['solve', model, '--beliefs', 300, '--epsilon', 1e-9, '--time-limit', 1e9,
                      '--iterations', 2000, '--seed', 2, '--out', policy])
        self.assertAlmostEqual(r['value_b0'], 19.37, delta=0.05)
        ev = self.check_policy(model, policy, r['value_b0'], 20000, 200)
        self.assertAlmostEqual(ev['mean_discounted_reward'], r['value_b0'],
                               delta=4 * ev['stderr'] + 0.05)

    def test_perseus_reaches_95_percent_of_sarsop_in_60s(self):
        for model, threshold, beliefs, stages in CASES:
            policy = os.path.join(self.tmp, os.path.basename(model) + '.alpha')
            r = run_json(['solve', model, '--algorithm', 'perseus', '--collection', 'random',
                          '--selection', 'sm', '--beliefs', beliefs, '--time-limit', 1e9,
                          '--iterations', stages, '--target', threshold, '--seed', 1,
                          '--out', policy], timeout=900)
            print(os.path.basename(model), r)
            self.assertGreaterEqual(r['value_b0'], threshold, (model, r))
            for key in ('backups', 'iterations', 'alpha_vectors'):
                self.assertGreater(r[key], 0)
            self.assertGreaterEqual(r['upper_b0'], r['value_b0'] - 1e-9, r)
            self.check_policy(model, policy, r['value_b0'], 2000, 150)

    def test_qmdp_is_an_upper_bound(self):
        model = os.path.join(BENCH, 'hallway.POMDP')
        q = run_json(['solve', model, '--algorithm', 'qmdp'])
        p = run_json(['solve', model, '--beliefs', 300, '--iterations', 30, '--seed', 4,
                      '--time-limit', 1e9])
        self.assertGreater(q['value_b0'], p['value_b0'])
        self.assertEqual(q['alpha_vectors'], 5)


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('sigma_robot', 'test_pomdp_benchmarks', TestPomdpBenchmarks)
