#!/usr/bin/python3
"""Runs the libFuzzer target for the .pomdp reader (src/pomdp/fuzz) for a bounded time,
seeded with the benchmark models; any crash, sanitizer report or leak fails the test.
POMDP_FUZZ_SECONDS overrides the default 30 s."""
import os
import unittest

from sigma_robot.pomdp_testutil import BENCH, run_fuzzer


class TestPomdpFuzz(unittest.TestCase):
    def test_reader_survives_fuzzing(self):
        corpus = [os.path.join(BENCH, f) for f in os.listdir(BENCH)
                  if f.lower().endswith('.pomdp')]
        run_fuzzer(self, 'pomdp_reader_fuzz', corpus,
                   int(os.environ.get('POMDP_FUZZ_SECONDS', '30')), 4096)


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('sigma_robot', 'test_pomdp_fuzz', TestPomdpFuzz)
