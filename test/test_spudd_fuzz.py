#!/usr/bin/python3
"""Runs the libFuzzer target for the SPUDD reader (src/pomdp/fuzz/spudd_reader_fuzz.cc) for a
bounded time, seeded with the small staged SPUDD files; any crash, sanitizer report or leak
fails the test. SPUDD_FUZZ_SECONDS overrides the default 30 s."""
import os
import shutil
import subprocess
import tempfile
import unittest

from sigma_robot.pomdp_testutil import REPO, find_executable


class TestSpuddFuzz(unittest.TestCase):
    def test_reader_survives_fuzzing(self):
        fuzzer = find_executable('spudd_reader_fuzz')
        seconds = int(os.environ.get('SPUDD_FUZZ_SECONDS', '30'))
        work = tempfile.mkdtemp(prefix='spudd_fuzz_')
        try:
            corpus = os.path.join(work, 'corpus')
            os.mkdir(corpus)
            spudd = os.path.join(REPO, 'models', 'spudd')
            for f in os.listdir(spudd):
                p = os.path.join(spudd, f)
                if not f.endswith('.md') and os.path.getsize(p) <= 8192:
                    shutil.copy(p, corpus)
            out = subprocess.run(
                [fuzzer, '-max_total_time=%d' % seconds, '-max_len=8192', '-timeout=20',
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
    rosunit.unitrun('sigma_robot', 'test_spudd_fuzz', TestSpuddFuzz)
