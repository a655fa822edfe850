"""Headless task runner: `rosrun sigma_robot run_task waiter --world reception --seed N --out DIR`.

Starts its own ROS master, the simulator (sim.launch, simulated clock), the stack (--stack: a
launch file that starts the navigator, σMCL with /map and the perception for the simulator;
default launch/waiter_stack.launch) and the waiter (waiter.launch sim:=true max_trips:=1), runs one
whole task and judges it against ground truth. Prints one JSON line (success, groups_total,
groups_served, docking_error_m, docking_error_deg, contacts, sim_time_s, ...) and writes
DIR/timeline.json and DIR/run.png. --mock replaces the simulator and the stack by mock_stack
(a kinematic robot in the world's room with its people), for testing the runner itself.
If an interface is missing it stops with exit code 2 and names what is missing."""
import argparse
import json
import math
import os
import re
import socket
import subprocess
import sys
import time

import yaml

REQUIRED = [  # (kind, name, what provides it)
    ('topic', '/move_base/status', 'the navigator (move_base action server)'),
    ('topic', '/map', 'the static map (σMCL / map server)'),
    ('topic', '/amcl_pose', 'σMCL'),
    ('topic', '/people', 'the perception (person clusters)'),
    ('topic', '/tray/level', 'the tray monitor (or sim_people ~simulate_tray)'),
    ('topic', '/ground_truth/odom', 'the simulator'),
    ('topic', '/sim/contacts', 'the simulator (contact counter)'),
]
OPTIONAL = [  # without them the waiter docks without global localization
    ('topic', '/particlecloud', 'σMCL'),
    ('service', '/global_localization', 'σMCL'),
]


def pkg_dir():
    return os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..',
                                        '..'))


def load_world(world):
    path = world if world.endswith('.yaml') else os.path.join(pkg_dir(), 'worlds', world + '.yaml')
    with open(path) as f:
        w = yaml.safe_load(f)
    return path, w


def groups_of(points, link=1.5, min_size=2):
    """Centroids (x, y, n) of single-linkage clusters (link [m]) with at least min_size people."""
    pts = [tuple(p[:2]) for p in points]
    label = list(range(len(pts)))

    def find(i):
        while label[i] != i:
            label[i] = label[label[i]]
            i = label[i]
        return i
    for i in range(len(pts)):
        for j in range(i + 1, len(pts)):
            if math.hypot(pts[i][0] - pts[j][0], pts[i][1] - pts[j][1]) <= link:
                label[find(i)] = find(j)
    groups = {}
    for i, p in enumerate(pts):
        groups.setdefault(find(i), []).append(p)
    out = [(sum(p[0] for p in g) / len(g), sum(p[1] for p in g) / len(g), len(g))
           for g in groups.values() if len(g) >= min_size]
    return sorted(out)


def served(groups, offers, radius=2.0):
    """Indices of the groups with an offer (robot position when it offered food) within radius."""
    return [i for i, g in enumerate(groups)
            if any(math.hypot(g[0] - o[0], g[1] - o[1]) <= radius for o in offers)]


def free_port():
    s = socket.socket()
    s.bind(('localhost', 0))
    port = s.getsockname()[1]
    s.close()
    return port


def launch_xml(args, world_path, world, out):
    hb = world['home_base']
    standing = [p['at'] for p in world.get('people', []) if 'at' in p]
    lines = ['<launch>']
    if args.mock:
        fx = world['floor']['max']
        lines += ['  <node pkg="sigma_robot" type="mock_stack" name="mock_stack">',
                  '    <rosparam param="start">[%g, %g, %g]</rosparam>' % (hb[0], hb[1], math.radians(hb[2])),
                  '    <rosparam param="map_size">[%g, %g]</rosparam>' % (fx[0], fx[1]),
                  '    <rosparam param="sim_people">%s</rosparam>' % json.dumps(standing),
                  '    <rosparam param="people">%s</rosparam>' % json.dumps(
                      [[g[0], g[1], float(g[2])] for g in groups_of(standing)]),
                  '    <param name="speed" value="%g"/>' % args.mock_speed,
                  '    <param name="seed" value="%d"/>' % args.seed, '  </node>']
    else:
        lines += ['  <include file="$(find sigma_robot)/launch/sim.launch">',
                  '    <arg name="world" value="%s"/>' % world_path,
                  '    <arg name="seed" value="%d"/>' % args.seed,
                  '    <arg name="publish_clock" value="true"/>',
                  '    <arg name="realtime_factor" value="%g"/>' % args.realtime_factor, '  </include>',
                  '  <include file="%s">' % args.stack]
        if os.path.basename(args.stack) == 'waiter_stack.launch':
            lines.append('    <arg name="world" value="%s"/>' % args.world)
        lines.append('  </include>')
    for k, v in sorted(args.param.items()):
        lines.append('  <param name="%s" value="%s"/>' % (k, v))
    lines += ['  <include file="$(find sigma_robot)/launch/waiter.launch">',
              '    <arg name="sim" value="true"/>', '    <arg name="world" value="%s"/>' % world_path,
              '    <arg name="seed" value="%d"/>' % args.seed, '    <arg name="max_trips" value="1"/>',
              '    <arg name="port" value="0"/>', '    <arg name="resume" value="false"/>',
              '    <arg name="state_file" value="%s"/>' % os.path.join(out, 'state.json'),
              '    <arg name="wav_dir" value="%s"/>' % os.path.join(out, 'speech'),
              '    <arg name="play" value="false"/>', '  </include>', '</launch>']
    return '\n'.join(lines) + '\n'


def missing_interfaces(timeout, required=REQUIRED, alive=lambda: True):
    """The `required` entries not present within timeout wall seconds."""
    import rosgraph
    import rosservice
    master = rosgraph.Master('/run_task')
    deadline = time.time() + timeout
    while True:
        pubs = set(t for t, _ in master.getPublishedTopics(''))
        try:
            services = set(rosservice.get_service_list())
        except rosservice.ROSServiceIOException:
            services = set()
        miss = [(k, n, w) for k, n, w in required
                if (k == 'topic' and n not in pubs) or (k == 'service' and n not in services)]
        if not miss or time.time() > deadline or not alive():
            return miss
        time.sleep(0.5)


def run_launch(launch, out, wait_stack, label, fail, body, required=REQUIRED):
    """Starts roscore on a free port and `roslaunch launch` (both logged to out/roslaunch.log),
    waits up to wait_stack s for the `required` interfaces, then returns body(wall0) (wall0 =
    when roscore was started); a roslaunch that exits or a missing interface is reported by
    fail(text) naming them. Everything started is stopped (SIGINT, then kill) at the end."""
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
    os.environ['ROS_MASTER_URI'] = env['ROS_MASTER_URI']
    log = open(os.path.join(out, 'roslaunch.log'), 'w')
    procs = [subprocess.Popen(['roscore', '-p', str(port)], env=env, stdout=log, stderr=log)]
    wall0 = time.time()
    try:
        import rosgraph
        while not rosgraph.is_master_online() and time.time() - wall0 < 30:
            time.sleep(0.2)
        procs.append(subprocess.Popen(['roslaunch', launch], env=env, stdout=log, stderr=log))
        miss = missing_interfaces(wait_stack, required, alive=lambda: procs[-1].poll() is None)
        if procs[-1].poll() is not None:
            log.flush()
            with open(os.path.join(out, 'roslaunch.log')) as f:
                tail = [re.sub(r'\x1b\[[0-9;]*m', '', l).strip() for l in f if l.strip()][-3:]
            return fail('%s: roslaunch %s exited (%d): %s' % (
                label, launch, procs[-1].returncode, ' | '.join(tail)))
        if miss:
            return fail('%s: missing after %.0f s: %s' % (label, wait_stack, '; '.join(
                '%s %s (%s)' % (k, n, w) for k, n, w in miss)))
        return body(wall0)
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.send_signal(2)
                try:
                    p.wait(20)
                except subprocess.TimeoutExpired:
                    p.kill()
        log.close()


def plot(out, world, path, offers, groups, hb):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 6))
    for wall in world.get('walls', []):
        ax.plot([wall['from'][0], wall['to'][0]], [wall['from'][1], wall['to'][1]], 'k-', lw=2)
    for b in world.get('boxes', []):
        (cx, cy), (sx, sy) = b['center'], b['size'][:2]
        ax.add_patch(plt.Rectangle((cx - sx / 2, cy - sy / 2), sx, sy, color='0.6'))
    if path:
        ax.plot([p[1] for p in path], [p[2] for p in path], 'b-', lw=1, label='path (ground truth)')
    for p in world.get('people', []):
        if 'at' in p:
            ax.plot(p['at'][0], p['at'][1], '.', color='tab:orange')
    ax.plot([g[0] for g in groups], [g[1] for g in groups], 's', mfc='none', color='tab:orange',
            ms=14, label='groups')
    ax.plot([o[0] for o in offers], [o[1] for o in offers], 'go', mfc='none', ms=9,
            label='served places')
    ax.plot(hb[0], hb[1], 'rx', ms=12, mew=2, label='home base')
    ax.set_aspect('equal')
    ax.legend(loc='upper right', fontsize=8)
    ax.set_title('waiter run')
    fig.savefig(os.path.join(out, 'run.png'), dpi=90)
    plt.close(fig)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == 'messenger':      # HOMER (issue 15): sigma_robot.messenger_task
        from sigma_robot.messenger_task import main as messenger_main
        return messenger_main(argv[1:])
    ap = argparse.ArgumentParser(prog='run_task', description=__doc__.split('\n')[0])
    ap.add_argument('task', choices=['waiter', 'messenger'])
    ap.add_argument('--world', default='reception')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--out', required=True)
    ap.add_argument('--stack', default=os.path.join(pkg_dir(), 'launch', 'waiter_stack.launch'))
    ap.add_argument('--time-limit', type=float, default=1200.0, help='simulated seconds')
    ap.add_argument('--wait-stack', type=float, default=60.0, help='wall seconds')
    ap.add_argument('--realtime-factor', type=float, default=1.0)
    ap.add_argument('--mock', action='store_true', help='mock_stack instead of sim + stack')
    ap.add_argument('--mock-speed', type=float, default=2.0)
    ap.add_argument('--param', action='append', default=[], metavar='NAME=VALUE',
                    help='extra ROS param, e.g. /waiter/serve_pause=3')
    args = ap.parse_args(argv)
    args.param = dict(p.split('=', 1) for p in args.param)
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)

    def fail(msg, code=2):
        print(json.dumps({'success': False, 'error': msg}))
        sys.stdout.flush()
        return code
    try:
        world_path, world = load_world(args.world)
    except (OSError, yaml.YAMLError) as e:
        return fail('run_task: cannot read world %r: %s' % (args.world, e))
    if 'home_base' not in world:
        return fail('run_task: %s has no home_base' % world_path)
    if not args.mock and not os.path.exists(args.stack):
        return fail('run_task: the stack launch file %s does not exist: it must start the '
                    'navigator (move_base), sigma-MCL (/map, amcl_pose, particlecloud, '
                    'global_localization) and the perception (people, tray) for the simulator; '
                    'pass --stack FILE' % args.stack)
    with open(os.path.join(out, 'run.launch'), 'w') as f:
        f.write(launch_xml(args, world_path, world, out))
    def ready(_wall0):
        optional_missing = missing_interfaces(0.0, OPTIONAL)
        return monitor(args, out, world, math.radians(world['home_base'][2]),
                       global_localization=not optional_missing)
    return run_launch(os.path.join(out, 'run.launch'), out, args.wait_stack, 'run_task', fail,
                      ready)


def monitor(args, out, world, hb_yaw, global_localization=True):
    import rospy
    from nav_msgs.msg import Odometry
    from std_msgs.msg import String, UInt32
    from sigma_robot.supervisor.geometry import pose_error, yaw_of
    rospy.init_node('run_task', disable_signals=True)
    hb = (world['home_base'][0], world['home_base'][1], hb_yaw)
    st = {'pose': None, 'contacts': 0, 'state': None, 'events': [], 'path': [],
          'offers': []}

    def on_odom(m):
        p = m.pose.pose
        st['pose'] = (p.position.x, p.position.y, yaw_of(p.orientation))

    def on_event(m):
        e = json.loads(m.data)
        st['events'].append(e)
        if e['kind'] == 'say' and e['text'].startswith('Would you like') and st['pose']:
            st['offers'].append(st['pose'][:2])
    rospy.Subscriber('/ground_truth/odom', Odometry, on_odom, queue_size=1)
    rospy.Subscriber('/sim/contacts', UInt32, lambda m: st.update(contacts=m.data))
    rospy.Subscriber('waiter/state', String, lambda m: st.update(state=m.data))
    rospy.Subscriber('waiter/event', String, on_event, queue_size=100)
    t0 = rospy.Time.now().to_sec()
    wall0 = time.time()
    while not rospy.is_shutdown():
        now = rospy.Time.now().to_sec()
        if st['pose'] is not None:
            st['path'].append((round(now - t0, 2),) + tuple(round(v, 3) for v in st['pose']))
        if st['state'] == 'done' or now - t0 > args.time_limit:
            break
        time.sleep(0.5)
    sim_time = rospy.Time.now().to_sec() - t0
    # the groups to serve: the world file's standing people (walkers are no groups)
    groups = groups_of([p['at'] for p in world.get('people', []) if 'at' in p])
    got = served(groups, st['offers'])
    err_m, err_deg = pose_error(st['pose'], hb) if st['pose'] else (float('nan'),) * 2
    docks = [e for e in st['events'] if e['kind'] == 'dock']
    done = st['state'] == 'done'
    res = {'task': 'waiter', 'world': args.world, 'seed': args.seed, 'mock': args.mock,
           'success': bool(done and groups and len(got) == len(groups) and err_m <= 0.10 and
                           err_deg <= 5.0 and st['contacts'] == 0),
           'finished': done, 'groups_total': len(groups), 'groups_served': len(got),
           'offers': len(st['offers']), 'docking_error_m': round(err_m, 4),
           'docking_error_deg': round(err_deg, 3), 'docks': len(docks),
           'contacts': st['contacts'], 'global_localization': global_localization,
           'sim_time_s': round(sim_time, 2),
           'wall_time_s': round(time.time() - wall0, 2)}
    with open(os.path.join(out, 'timeline.json'), 'w') as f:
        json.dump({'result': res, 'events': st['events'], 'path': st['path'],
                   'groups': groups, 'offers': st['offers'], 'home_base': hb}, f)
    try:
        plot(out, world, st['path'], st['offers'], groups, hb)
    except ImportError as e:
        res['plot_error'] = str(e)
    print(json.dumps(res))
    sys.stdout.flush()
    return 0 if res['success'] else 1
