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
