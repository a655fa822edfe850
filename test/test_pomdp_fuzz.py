#!/usr/bin/python3
"""Runs the libFuzzer target for the .pomdp reader (src/pomdp/fuzz) for a bounded time,
seeded with the benchmark models; any crash, sanitizer report or leak fails the test.
POMDP_FUZZ_SECONDS overrides the default 30 s."""
import os
import shutil
import subprocess
import tempfile
import unittest

from sigma_robot.pomdp_testutil import BENCH, find_executable


class TestPomdpFuzz(unittest.TestCase):
    def test_reader_survives_fuzzing(self):
        fuzzer = find_executable('pomdp_reader_fuzz')
        seconds = int(os.environ.get('POMDP_FUZZ_SECONDS', '30'))
        work = tempfile.mkdtemp(prefix='pomdp_fuzz_')
        try:
            corpus = os.path.join(work, 'corpus')
            os.mkdir(corpus)
            for f in os.listdir(BENCH):
                if f.lower().endswith('.pomdp'):
                    shutil.copy(os.path.join(BENCH, f), corpus)
            out = subprocess.run(
                [fuzzer, '-max_total_time=%d' % seconds, '-max_len=4096', '-timeout=20',
                 '-rss_limit_mb=2048', '-seed=1', '-artifact_prefix=%s/' % work, corpus],
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, cwd=work,
                universal_newlines=True, timeout=seconds + 120)
            log = out.stdout
            crashes = [f for f in os.listdir(work) if f.startswith(('crash-', 'leak-', 'timeout-',
                                                                  'oom-'))]
            self.assertEqual(out.returncode, 0, log[-3000:])
            self.assertEqual(crashes, [], log[-3000:])
            self.assertIn('Done', log)
        finally:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('sigma_robot', 'test_pomdp_fuzz', TestPomdpFuzz)
