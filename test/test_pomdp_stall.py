#!/usr/bin/python3
"""Issue 17 through the `pomdp` tool: on a generated 40-cell corridor whose only reward is at
the far end, random-walk Perseus stays at V(b0) = 0, says so (a warning line on stderr,
"stalled": true) and its policy never obtains a reward (`positive_reward_share` 0), while the
default (expanding) collection and HSVI reach the goal in >= 99 % of seeded runs, with
value_b0 <= upper_b0 in every JSON. Bounded by stage / trial counts, not by wall-clock time."""
import json
import os
import shutil
import subprocess
import tempfile
import unittest

from sigma_robot.pomdp_testutil import find_executable, run_json


class TestPomdpStall(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix='pomdp_stall_')
        self.model = os.path.join(self.tmp, 'corridor.pomdp')
        info = run_json(['generate', 'corridor', '--cells', 40, '--out', self.model])
        self.assertEqual(info['states'], 41)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def solve(self, *flags):
        policy = os.path.join(self.tmp, 'p.alpha')
        out = subprocess.run([find_executable('pomdp'), 'solve', self.model, '--time-limit',
                              '1e9', '--out', policy] + [str(f) for f in flags],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             universal_newlines=True, timeout=300)
        self.assertEqual(out.returncode, 0, out.stderr)
        r = json.loads(out.stdout.strip().splitlines()[-1])
        self.assertGreaterEqual(r['upper_b0'], r['value_b0'] - 1e-9, r)
        self.assertAlmostEqual(r['gap'], r['upper_b0'] - r['value_b0'], places=5)
        ev = run_json(['evaluate', self.model, policy, '--runs', 500, '--horizon', 200,
                       '--seed', 3])
        return r, out.stderr, ev

    def test_random_walk_stalls_and_says_so(self):
        r, err, ev = self.solve('--collection', 'random', '--beliefs', 300, '--iterations', 40)
        self.assertAlmostEqual(r['value_b0'], 0.0, places=9)
        self.assertTrue(r['stalled'])
        self.assertGreater(r['stalled_stages'], 0)
        self.assertIn('warning: V(b0) = 0 has not improved for a stage', err)
        self.assertEqual(ev['positive_reward_share'], 0.0)

    def test_expanding_collection_and_hsvi_reach_the_goal(self):
        for flags in (['--beliefs', 200, '--max-beliefs', 800, '--iterations', 120],
                      ['--algorithm', 'hsvi', '--trials', 300]):
            r, err, ev = self.solve(*flags)
            self.assertGreater(r['value_b0'], 0.09, (flags, r))
            self.assertFalse(r['stalled'], (flags, r))
            self.assertGreaterEqual(ev['positive_reward_share'], 0.99, (flags, ev))
            self.assertGreaterEqual(ev['mean_discounted_reward'],
                                    r['value_b0'] - 4 * ev['stderr'], (flags, ev))


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('sigma_robot', 'test_pomdp_stall', TestPomdpStall)
