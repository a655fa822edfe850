#!/usr/bin/python3
"""Factored models through the `mdp` tool and sigma_robot.factored: every staged SPUDD file
parses and solves (the three >= 2^31 / 2^20-state ones for a short horizon here; their full
runs are in bench/factored_bench.py), SPUDD VI = flat VI on the enumerable ones, the Python
policy lookup and factored-observation belief tracking."""
import json
import os
import subprocess
import tempfile
import unittest

from sigma_robot.pomdp_testutil import REPO, find_executable

SPUDD = os.path.join(REPO, 'models', 'spudd')
SMALL = ['bi_ring_6.net', 'tiger.95.SPUDD', 'coffee.90.SPUDD', 'game_of_life_inst_mdp__1.spudd',
         'sysadmin_inst_mdp__1.spudd', 'RockSample_7_8.SPUDD']
LARGE = {'traffic_dual3.spudd': 1, 'traffic_inst_mdp__1.spudd': 2, 'recon_inst_mdp__1.spudd': 3}


def mdp(*args, check=True):
    out = subprocess.run([find_executable('mdp')] + [str(a) for a in args],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True, timeout=600)
    if check:
        assert out.returncode == 0, 'mdp %s: %s' % (' '.join(map(str, args)), out.stderr)
        return json.loads(out.stdout.strip().splitlines()[-1])
    return out


class TestFactored(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix='factored_')

    def test_every_file_parses(self):
        files = sorted(f for f in os.listdir(SPUDD) if not f.endswith('.md'))
        self.assertEqual(len(files), 11)
        for f in files:
            info = mdp('info', os.path.join(SPUDD, f))
            self.assertGreater(info['actions'], 0, f)

    def test_spudd_equals_flat_on_enumerable_files(self):
        for f in SMALL:
            path = os.path.join(SPUDD, f)
            s = mdp('solve', path, '--method', 'spudd')
            fl = mdp('solve', path, '--method', 'flat')
            for key in ('value_init', 'iterations', 'seconds', 'peak_rss_mb', 'add_nodes'):
                self.assertIn(key, s)
            self.assertAlmostEqual(s['value_init'], fl['value_init'], delta=1e-6, msg=f)
            self.assertEqual(s['iterations'], fl['iterations'], f)
            self.assertTrue(s['converged'], f)
        # Reference values (models/spudd/SOURCES.md, SPUDD 3.6.2).
        s = mdp('solve', os.path.join(SPUDD, 'sysadmin_inst_mdp__1.spudd'))
        self.assertAlmostEqual(s['value_init'], 342.680464, delta=1e-6)

    def test_large_files_solve_short_horizons(self):
        for f, h in sorted(LARGE.items()):
            s = mdp('solve', os.path.join(SPUDD, f), '--horizon', h)
            self.assertEqual(s['iterations'], h, f)
            self.assertGreaterEqual(s['states'], 2 ** 20)
            self.assertGreater(s['add_nodes'], 1)

    def test_policy_lookup_in_python(self):
        from sigma_robot.factored import FactoredPolicy
        out = os.path.join(self.tmp, 'sysadmin.policy')
        s = mdp('solve', os.path.join(SPUDD, 'sysadmin_inst_mdp__1.spudd'), '--horizon', 3,
                '--out', out)
        pol = FactoredPolicy.load(out)
        self.assertEqual(len(pol.variables), 10)
        up = dict((n, 'true') for n, _ in pol.variables)
        self.assertAlmostEqual(pol.value(up), s['value_init'], delta=1e-6)
        self.assertEqual(pol.action(up), 'noop')  # nothing to reboot
        down = dict(up, running__c3='false')
        self.assertEqual(pol.action(down), 'reboot__c3')
        self.assertLess(pol.value(down), pol.value(up))
        with self.assertRaises(KeyError):
            pol.action({'running__c1': 'true'})
        with self.assertRaises(ValueError):
            pol.action(dict(up, running__c1='maybe'))

    def test_factored_observation_belief_tracking(self):
        from sigma_robot.factored import FactoredBelief
        path = os.path.join(self.tmp, 'tiger.pomdp')
        mdp('flatten', os.path.join(SPUDD, 'tiger.95.SPUDD'), '--out', path)
        bel = FactoredBelief.load(path)
        self.assertAlmostEqual(bel.marginals()['tiger-location']['tiger-left'], 0.5)
        p = bel.update('listen', {'growl': 'growl-left'})
        self.assertAlmostEqual(p, 0.5)
        self.assertAlmostEqual(bel.marginals()['tiger-location']['tiger-left'], 0.85)
        bel.update('listen', {'growl': 'growl-left'})
        self.assertAlmostEqual(bel.marginals()['tiger-location']['tiger-left'],
                               0.7225 / 0.745)
        self.assertEqual(bel.most_likely(), {'tiger-location': 'tiger-left'})
        with self.assertRaises(ValueError):
            bel.update('listen', {'growl': 'purr'})
        # Coffee: two observation variables, mixed radix.
        path = os.path.join(self.tmp, 'coffee.pomdp')
        mdp('flatten', os.path.join(SPUDD, 'coffee.90.SPUDD'), '--out', path)
        bel = FactoredBelief.load(path)
        self.assertEqual(bel.observation_index({'wetp': 'dry', 'charge': 'two'}), 5)
        bel.update('measurewet', {'wetp': 'wet', 'charge': 'two'})
        rain = bel.marginals()['r']
        self.assertGreater(rain['heavy'] + rain['light'], 0.66)  # wet pavement: rain likelier

    def test_bad_input_is_reported_with_file_and_line(self):
        bad = os.path.join(self.tmp, 'bad.spudd')
        with open(bad, 'w') as f:
            f.write('(variables (a x y))\naction go\n a (a (x (1)) (q (0)))\nendaction\n')
        out = mdp('solve', bad, check=False)
        self.assertEqual(out.returncode, 1)
        self.assertIn('bad.spudd:3: ', out.stderr)
        self.assertIn("'q' is not a value of a", out.stderr)


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('sigma_robot', 'test_factored', TestFactored)
