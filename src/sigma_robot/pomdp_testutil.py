"""Helpers shared by the test_pomdp_*.py nosetests (not a test itself)."""
import json
import os
import subprocess

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BENCH = os.path.join(REPO, 'models', 'benchmarks')


def find_executable(name):
    """devel/lib/sigma_robot/<name> on CMAKE_PREFIX_PATH (source devel/setup.bash first)."""
    for prefix in os.environ.get('CMAKE_PREFIX_PATH', '').split(os.pathsep):
        path = os.path.join(prefix, 'lib', 'sigma_robot', name)
        if prefix and os.access(path, os.X_OK):
            return path
    raise AssertionError('%s not found under CMAKE_PREFIX_PATH/lib/sigma_robot (build it and '
                         'source devel/setup.bash)' % name)


def run_json(args, timeout=300):
    """Runs the pomdp tool; returns the parsed JSON of its last output line."""
    out = subprocess.run([find_executable('pomdp')] + [str(a) for a in args],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout,
                         universal_newlines=True)
    assert out.returncode == 0, 'pomdp %s failed: %s' % (' '.join(map(str, args)), out.stderr)
    return json.loads(out.stdout.strip().splitlines()[-1])


def run_fuzzer(test, name, corpus_files, seconds, max_len):
    """Runs the libFuzzer target `name` for `seconds` (seed 1) on a corpus of copies of
    `corpus_files`; fails `test` (a unittest.TestCase) on a non-zero exit or any crash, leak,
    timeout or out-of-memory artifact, with the log's tail."""
    import shutil
    import tempfile
    fuzzer = find_executable(name)
    work = tempfile.mkdtemp(prefix=name + '_')
    try:
        corpus = os.path.join(work, 'corpus')
        os.mkdir(corpus)
        for f in corpus_files:
            shutil.copy(f, corpus)
        out = subprocess.run(
            [fuzzer, '-max_total_time=%d' % seconds, '-max_len=%d' % max_len, '-timeout=20',
             '-rss_limit_mb=2048', '-seed=1', '-artifact_prefix=%s/' % work, corpus],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, cwd=work,
            universal_newlines=True, timeout=seconds + 120)
        log = out.stdout
        crashes = [f for f in os.listdir(work)
                   if f.startswith(('crash-', 'leak-', 'timeout-', 'oom-'))]
        test.assertEqual(out.returncode, 0, log[-3000:])
        test.assertEqual(crashes, [], log[-3000:])
        test.assertIn('Done', log)
    finally:
        shutil.rmtree(work, ignore_errors=True)
