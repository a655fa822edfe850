"""Helpers shared by the integration tests and benchmarks that drive the command-line tools."""
import json
import os
import subprocess


def exe(name):
    """Path of a sigma_robot executable in the devel/install space on CMAKE_PREFIX_PATH."""
    for prefix in os.environ.get('CMAKE_PREFIX_PATH', '').split(':'):
        p = os.path.join(prefix, 'lib', 'sigma_robot', name)
        if prefix and os.access(p, os.X_OK):
            return p
    raise RuntimeError('%s not found on CMAKE_PREFIX_PATH (build it and source devel/setup.bash)'
                       % name)


def run(args, check=True, timeout=None):
    """Runs a command, capturing text output; with check, a non-zero exit raises an
    AssertionError carrying the command and the end of its stderr."""
    r = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=timeout)
    if check and r.returncode != 0:
        raise AssertionError('%s failed (%d):\n%s' % (' '.join(args), r.returncode,
                                                       r.stderr[-3000:]))
    return r


def sim_record(out, path, seed=None, rate=None, speed=None, turn_rate=None, world='office',
               extra=(), check=True):
    """Records a simulator run to the bag `out` with sim_record (None: the tool's default).
    `path` is a waypoint CSV file or a list of (x, y) waypoints (then written to
    <out without .bag>.path.csv). Returns run()'s CompletedProcess."""
    if not isinstance(path, str):
        csv = os.path.splitext(out)[0] + '.path.csv'
        with open(csv, 'w') as f:
            f.write(''.join('%g,%g\n' % tuple(p) for p in path))
        path = csv
    args = [exe('sim_record'), '--world', world, '--path', path, '--out', out]
    for flag, value in (('--seed', seed), ('--rate', rate), ('--speed', speed),
                        ('--turn-rate', turn_rate)):
        if value is not None:
            args += [flag, str(value)]
    return run(args + list(extra), check=check)


def run_parallel(cmds):
    """Runs the commands at the same time; their stdouts, in order (a failure raises with the
    command and the end of its stderr)."""
    procs = [subprocess.Popen(c, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True) for c in cmds]
    outs = []
    for c, p in zip(cmds, procs):
        out, err = p.communicate()
        if p.returncode != 0:
            raise RuntimeError('%s failed (%d):\n%s' % (' '.join(c), p.returncode, err[-3000:]))
        outs.append(out)
    return outs


def last_json(stdout):
    """The last line of stdout that is a JSON object, parsed."""
    return json.loads([l for l in stdout.splitlines() if l.startswith('{')][-1])


def ros_wait(cond, timeout, lock=None):
    """Polls cond() (holding lock, if given) every 0.1 s of ROS time until it is true (returns
    True) or timeout seconds pass or ROS shuts down (returns False). For rostest check nodes."""
    import rospy
    deadline = rospy.Time.now() + rospy.Duration(timeout)
    while not rospy.is_shutdown() and rospy.Time.now() < deadline:
        if lock is None:
            if cond():
                return True
        else:
            with lock:
                if cond():
                    return True
        rospy.sleep(0.1)
    return False


class CollectingTest(object):
    """Mixin for rostest check classes (before unittest.TestCase in the bases): subscriber
    callbacks append messages under cls.lock (set it in setUpClass), tests wait on them."""
    lock = None

    @classmethod
    def _add(cls, lst, m):
        with cls.lock:
            lst.append(m)

    @classmethod
    def wait(cls, cond, timeout):
        return ros_wait(cond, timeout, cls.lock)
