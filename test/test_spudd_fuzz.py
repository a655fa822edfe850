#!/usr/bin/python3
"""Runs the libFuzzer target for the SPUDD reader (src/pomdp/fuzz/spudd_reader_fuzz.cc) for a
bounded time, seeded with the small staged SPUDD files; any crash, sanitizer report or leak
fails the test. SPUDD_FUZZ_SECONDS overrides the default 30 s."""
import os
import unittest

from sigma_robot.pomdp_testutil import REPO, run_fuzzer


class TestSpuddFuzz(unittest.TestCase):
    def test_reader_survives_fuzzing(self):
        spudd = os.path.join(REPO, 'models', 'spudd')
        corpus = [os.path.join(spudd, f) for f in os.listdir(spudd)
                  if not f.endswith('.md') and os.path.getsize(os.path.join(spudd, f)) <= 8192]
        run_fuzzer(self, 'spudd_reader_fuzz', corpus,
                   int(os.environ.get('SPUDD_FUZZ_SECONDS', '30')), 8192)


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('sigma_robot', 'test_spudd_fuzz', TestSpuddFuzz)
