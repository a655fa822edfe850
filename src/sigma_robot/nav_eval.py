"""Closed-loop navigation evaluation on the simulator (`make eval-nav`, docs/navigation.md).

`run_eval` starts, per follower, its own roslaunch (sim.launch nav:=true: simulator, map loader,
localization, navigator; --localization ground_truth: the world's true grid as the map,
mcl: sigma-MCL in the shipped map maps/<world> and its grid) on a free master port, and a client
process (`python3 -m sigma_robot.nav_eval --client ...`) that sends seeded random goals through
the move_base action and measures, against the simulator's ground truth:
  success   action SUCCEEDED and the true position within 0.3 m of the goal
  contacts  increase of /sim/contacts during the goal
  clearance minimum distance between the robot's disc (0.25 m) and the true grid's obstacles
  s/m       time per metre of the initial A* plan
  loc_err   amcl_pose against the ground truth during the goal (median, max) [m]
Goals: free cells of the true grid with >= 0.6 m clearance, alternating between the office's
room A, room B and the corridor (so every route passes a door), A*-reachable (make_plan),
drawn by random.Random(seed): both followers get the same goals."""
import argparse
import json
import math
import os
import random
import socket
import subprocess
import sys
import time

import numpy as np

REGIONS = {  # office: name -> (x0, y0, x1, y1)
    'A': (0.0, 0.0, 16.0, 10.0), 'B': (0.0, 10.0, 16.0, 20.0), 'corridor': (16.0, 0.0, 18.4, 20.0)}


def read_grid(yaml_path):
    """map_server YAML + P5 PGM -> (occupied bool array [row = y from the bottom], res, origin)."""
    import yaml
    with open(yaml_path) as f:
        meta = yaml.safe_load(f)
    pgm = os.path.join(os.path.dirname(yaml_path), meta['image'])
    with open(pgm, 'rb') as f:
        data = f.read()
    parts, pos = [], 0
    while len(parts) < 4:  # P5 w h maxval, skipping comments
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b'#':
            pos = data.index(b'\n', pos)
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        parts.append(data[pos:end])
        pos = end
    w, h = int(parts[1]), int(parts[2])
    img = np.frombuffer(data[pos + 1:pos + 1 + w * h], np.uint8).reshape(h, w)[::-1]
    return img < 50, img == 205, float(meta['resolution']), meta['origin'][:2]


def client(args):
    import actionlib
    import rospy
    from actionlib_msgs.msg import GoalStatus
    from geometry_msgs.msg import PoseStamped
    from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
    from nav_msgs.msg import Odometry
    from nav_msgs.srv import GetPlan
    from scipy import ndimage
    from std_msgs.msg import UInt32

    occ, unknown, res, origin = read_grid(args.grid)
    dist = ndimage.distance_transform_edt(~occ) * res  # centre of a cell to the nearest obstacle
    rospy.init_node('nav_eval_client')
    state = {'gt': None, 'contacts': 0, 'min_clear': 1e9, 'yaw': 0.0, 'loc_err': []}

    def on_gt(m):
        p = m.pose.pose
        state['gt'] = (p.position.x, p.position.y)
        q = p.orientation
        state['yaw'] = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        cx, cy = int((p.position.x - origin[0]) / res), int((p.position.y - origin[1]) / res)
        if 0 <= cy < dist.shape[0] and 0 <= cx < dist.shape[1]:
            state['min_clear'] = min(state['min_clear'], dist[cy, cx] - 0.5 * res - args.robot_radius)

    rospy.Subscriber('/ground_truth/odom', Odometry, on_gt, queue_size=5)
    def on_pose(m):  # the localization's estimate (amcl_pose) against the ground truth
        if state['gt'] is not None:
            p = m.pose.pose.position
            state['loc_err'].append(math.hypot(p.x - state['gt'][0], p.y - state['gt'][1]))

    from geometry_msgs.msg import PoseWithCovarianceStamped
    rospy.Subscriber('/amcl_pose', PoseWithCovarianceStamped, on_pose, queue_size=5)
    rospy.Subscriber('/sim/contacts', UInt32, lambda m: state.__setitem__('contacts', m.data), queue_size=5)
    ac = actionlib.SimpleActionClient('move_base', MoveBaseAction)
    if not ac.wait_for_server(rospy.Duration(120)):
        print(json.dumps({'error': 'no move_base action server'}), flush=True)
        return 1
    rospy.wait_for_service('/navigator/make_plan', 60)
    make_plan = rospy.ServiceProxy('/navigator/make_plan', GetPlan)
    while state['gt'] is None and not rospy.is_shutdown():
        rospy.sleep(0.1)
    rospy.sleep(2.0)  # the navigator's map, the localization's first transform
    import tf2_ros
    tf_buf = tf2_ros.Buffer()
    tf2_ros.TransformListener(tf_buf)
    t_end = time.time() + 120
    while not rospy.is_shutdown() and time.time() < t_end:  # sigma-MCL: its first update
        if tf_buf.can_transform('map', 'base_link', rospy.Time(0), rospy.Duration(1.0)):
            break

    def pose(x, y, yaw):
        p = PoseStamped()
        p.header.frame_id = 'map'
        p.pose.position.x, p.pose.position.y = x, y
        p.pose.orientation.z, p.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        return p

    goals = [tuple(g) for g in json.loads(args.goals_json)] if args.goals_json else \
        office_goals(args.grid, args.world, args.goals, args.seed, state['gt'])
    for k in range(len(goals)):
        gx, gy, gyaw = goals[k]
        plan = make_plan(start=PoseStamped(), goal=pose(gx, gy, gyaw), tolerance=0.0).plan.poses
        length = sum(math.hypot(b.pose.position.x - a.pose.position.x, b.pose.position.y - a.pose.position.y)
                     for a, b in zip(plan, plan[1:]))
        c0, state['min_clear'], state['loc_err'] = state['contacts'], 1e9, []
        t0 = time.time()
        g = MoveBaseGoal()
        g.target_pose = pose(gx, gy, gyaw)
        ac.send_goal(g)
        finished = ac.wait_for_result(rospy.Duration(args.timeout_base + 4.0 * length / 0.3))
        if not finished:
            ac.cancel_goal()
            ac.wait_for_result(rospy.Duration(5))
        secs = time.time() - t0
        s = ac.get_state()
        x, y = state['gt']
        err = math.hypot(x - gx, y - gy)
        yaw_err = abs(math.remainder(state['yaw'] - gyaw, 2 * math.pi))
        row = {'yaw_error_deg': round(math.degrees(yaw_err), 2), 'goal': args.goal_index[k] if args.goal_index else k, 'x': round(gx, 2), 'y': round(gy, 2), 'yaw_deg': round(math.degrees(gyaw), 1),
               'plan_m': round(length, 2), 'state': GoalStatus.to_string(s) if hasattr(GoalStatus, 'to_string') else s,
               'text': ac.get_goal_status_text() if finished else 'timeout',
               'error_m': round(err, 3), 'success': bool(s == GoalStatus.SUCCEEDED and err < 0.3),
               'contacts': state['contacts'] - c0, 'min_clearance_m': round(state['min_clear'], 3),
               'seconds': round(secs, 1), 's_per_m': round(secs / max(length, 1e-6), 2)}
        if state['loc_err']:  # amcl_pose vs ground truth during the goal [m]
            row['loc_err_median_m'] = round(float(np.median(state['loc_err'])), 3)
            row['loc_err_max_m'] = round(float(np.max(state['loc_err'])), 3)
        print(json.dumps(row), flush=True)
    return 0


def office_goals(grid, world, n, seed, start, inscribed=0.35):
    """n seeded goals (x, y, yaw): free cells with >= 0.6 m clearance, alternating the office's
    regions, >= 3 m from the previous goal (the start for the first), connected to the start
    through cells outside the inscribed radius (the planner's traversable cells). Each goal is
    drawn from where the previous one *is*, not from where the robot ended, so the sequence is
    the same whatever the robot does (and goal K can be run alone from goal K-1: --only)."""
    from scipy import ndimage
    occ, unknown, res, origin = read_grid(grid)
    dist = ndimage.distance_transform_edt(~occ) * res
    labels, _ = ndimage.label((dist > inscribed + 1e-9) & ~unknown, structure=np.ones((3, 3)))
    rng = random.Random(seed)
    free = np.argwhere((dist >= 0.6) & ~unknown)
    regions = list(REGIONS) if world.startswith('office') else [None]
    cell = lambda x, y: (int((y - origin[1]) / res), int((x - origin[0]) / res))
    comp = labels[cell(*start[:2])]
    goals, prev = [], start[:2]
    for k in range(n):
        for _ in range(10000):
            cy, cx = free[rng.randrange(len(free))]
            gx, gy = origin[0] + (cx + 0.5) * res, origin[1] + (cy + 0.5) * res
            reg = regions[k % len(regions)]
            if reg and not (REGIONS[reg][0] <= gx < REGIONS[reg][2] and REGIONS[reg][1] <= gy < REGIONS[reg][3]):
                continue
            if math.hypot(gx - prev[0], gy - prev[1]) >= 3.0 and (not comp or labels[cy, cx] == comp):
                break
        goals.append((gx, gy, rng.uniform(-math.pi, math.pi)))
        prev = (gx, gy)
    return goals


def world_start(world):
    import yaml
    share = subprocess.run(['rospack', 'find', 'sigma_robot'], stdout=subprocess.PIPE,
                           universal_newlines=True, check=True).stdout.strip()
    path = world if world.endswith('.yaml') else os.path.join(share, 'worlds', world + '.yaml')
    with open(path) as f:
        x, y, yaw_deg = yaml.safe_load(f)['start']
    return share, (float(x), float(y), math.radians(yaw_deg))


def free_port():
    s = socket.socket()
    s.bind(('localhost', 0))
    port = s.getsockname()[1]
    s.close()
    return port


def run_one(world, follower, n_goals, seed, localization, rate, goals_json=None, log=None,
            start=None, goal_index=None, debug=False):
    """One roslaunch + client for `follower`; returns the per-goal rows. `start` (x, y, yaw
    [rad]) places the robot (default: the world's start); `goal_index` numbers the rows; `debug`
    turns on the navigator's DEBUG output (pose, phase, windows, local layer, 1 Hz) into `log`."""
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
    if debug:
        conf = os.path.join(os.environ.get('ROS_HOME', '/tmp'), 'nav_eval_debug.config')
        os.makedirs(os.path.dirname(conf), exist_ok=True)
        with open(conf, 'w') as f:
            f.write('log4j.logger.ros=INFO\nlog4j.logger.ros.sigma_robot=DEBUG\n')
        env['ROSCONSOLE_CONFIG_FILE'] = conf
    share = subprocess.run(['rospack', 'find', 'sigma_robot'], stdout=subprocess.PIPE,
                           universal_newlines=True, check=True).stdout.strip()
    if start is None and localization == 'mcl':
        start = world_start(world)[1]  # the known start: sigma-MCL's initial pose (sim.launch)
    launch = subprocess.Popen(
        ['roslaunch', '-p', str(port), 'sigma_robot', 'sim.launch', 'world:=' + world, 'nav:=true',
         'nav_localization:=' + localization, 'rate:=%g' % rate, 'seed:=%d' % seed] +
        (['start:=[%.3f, %.3f, %.1f]' % (start[0], start[1], math.degrees(start[2]))] if start else []),
        env=env, stdout=log or subprocess.DEVNULL, stderr=subprocess.STDOUT)
    rows = []
    try:
        time.sleep(3.0)
        subprocess.run(['rosrun', 'dynamic_reconfigure', 'dynparam', 'set', '/navigator', 'follower', follower],
                       env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=120)
        cmd = [sys.executable, '-m', 'sigma_robot.nav_eval', '--client', '--world', world,
               '--grid', os.path.join(share, 'worlds', world + '_grid.yaml'),
               '--goals', str(n_goals), '--seed', str(seed)]
        if goals_json:
            cmd += ['--goals-json', goals_json]
        if goal_index:
            cmd += ['--goal-index', ','.join(map(str, goal_index))]
        proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, universal_newlines=True)
        for line in proc.stdout:  # streamed: rows appear as goals finish
            if line.startswith('{'):
                r = json.loads(line)
                r['follower'] = follower
                rows.append(r)
                print(json.dumps(r), flush=True)
        proc.wait()
    finally:
        launch.terminate()
        try:
            launch.wait(20)
        except subprocess.TimeoutExpired:
            launch.kill()
    return rows


def corridor_encounter(follower, seed, localization, rate, log=None, debug=False):
    """office: from (17.2, 17.5) facing south to (17.2, 2.5) while office.yaml's corridor walker
    walks north on x = 17.85 from (17.85, 1.5) at 0.6 m/s: they meet near y 12 after ~18 s and
    the walker stops for the robot (walkers_yield) beside its path."""
    rows = run_one('office', follower, 1, seed, localization, rate, goals_json='[[17.2, 2.5, -1.5708]]',
                   start=(17.2, 17.5, -math.pi / 2), log=log, debug=debug, goal_index=[0])
    for r in rows:
        r['scenario'] = 'corridor'
    return rows


def dock_goals(n, seed):
    """reception: n (away, home base) goal pairs; away = a free cell 2-3.5 m from the home base
    (>= 0.6 m clearance), random heading; home = worlds/reception.yaml's home_base."""
    import yaml
    from scipy import ndimage
    share = subprocess.run(['rospack', 'find', 'sigma_robot'], stdout=subprocess.PIPE,
                           universal_newlines=True, check=True).stdout.strip()
    with open(os.path.join(share, 'worlds', 'reception.yaml')) as f:
        hx, hy, hyaw = yaml.safe_load(f)['home_base']
    occ, unknown, res, origin = read_grid(os.path.join(share, 'worlds', 'reception_grid.yaml'))
    dist = ndimage.distance_transform_edt(~occ) * res
    rng = random.Random(seed)
    free = np.argwhere((dist >= 0.6) & ~unknown)
    goals = []
    while len(goals) < 2 * n:
        cy, cx = free[rng.randrange(len(free))]
        x, y = origin[0] + (cx + 0.5) * res, origin[1] + (cy + 0.5) * res
        if 2.0 <= math.hypot(x - hx, y - hy) <= 3.5:
            goals += [[x, y, rng.uniform(-math.pi, math.pi)], [hx, hy, math.radians(hyaw)]]
    return goals


def summary(rows):
    n = len(rows)
    ok = [r for r in rows if r['success']]
    return {'goals': n, 'success': len(ok), 'contacts': sum(r['contacts'] for r in rows),
            'min_clearance_m': min((r['min_clearance_m'] for r in rows), default=float('nan')),
            'median_error_m': float(np.median([r['error_m'] for r in ok])) if ok else float('nan'),
            's_per_m': float(np.median([r['s_per_m'] for r in ok])) if ok else float('nan')}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--client', action='store_true', help=argparse.SUPPRESS)
    ap.add_argument('--grid', help=argparse.SUPPRESS)
    ap.add_argument('--goals-json', help=argparse.SUPPRESS)
    ap.add_argument('--robot-radius', type=float, default=0.25, help=argparse.SUPPRESS)
    ap.add_argument('--goal-index', type=lambda v: [int(i) for i in v.split(',')], help=argparse.SUPPRESS)
    ap.add_argument('--timeout-base', type=float, default=90.0, help=argparse.SUPPRESS)
    ap.add_argument('--world', default='office')
    ap.add_argument('--goals', type=int, default=20)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--followers', default='pomdp,pure_pursuit')
    ap.add_argument('--localization', default='ground_truth',
                    help='ground_truth | mcl (sigma-MCL in the shipped map maps/<world>, started at the known start pose) | none')
    ap.add_argument('--rate', type=float, default=10.0, help='simulator frame rate [Hz]')
    ap.add_argument('--walker', action='store_true', help='also the office_walker scenario')
    ap.add_argument('--corridor', action='store_true',
                    help="also the corridor encounter: office (17.2, 17.5) south to (17.2, 2.5) while "
                         "office.yaml's walker comes north on x = 17.85 (they meet near y 12 and he stops for the robot)")
    ap.add_argument('--dock', type=int, default=0, help='also N docking approaches in reception')
    ap.add_argument('--only', type=lambda v: [int(i) for i in v.split(',')],
                    help='run only these goals (comma-separated indices), each alone from the previous goal\'s pose')
    ap.add_argument('--debug', action='store_true', help="the navigator's DEBUG output into OUT.log")
    ap.add_argument('--out', default='out/nav_eval.md')
    a = ap.parse_args(argv)
    if a.client:
        return client(a)
    os.makedirs(os.path.dirname(a.out) or '.', exist_ok=True)
    all_rows, table, dock_line = [], [], ''
    with open(a.out + '.log', 'w') as log:
        for f in a.followers.split(','):
            if a.only:
                share, st = world_start(a.world)
                goals = office_goals(os.path.join(share, 'worlds', a.world + '_grid.yaml'), a.world,
                                     max(a.only) + 1, a.seed, st)
                rows = []
                for k in a.only:
                    rows += run_one(a.world, f, 1, a.seed, a.localization, a.rate, log=log,
                                    goals_json=json.dumps([goals[k]]), start=goals[k - 1] if k else st,
                                    goal_index=[k], debug=a.debug)
                all_rows += rows
                table.append((f, a.world, summary(rows)))
            elif a.goals > 0:
                rows = run_one(a.world, f, a.goals, a.seed, a.localization, a.rate, log=log, debug=a.debug)
                all_rows += rows
                table.append((f, a.world, summary(rows)))
            if a.corridor:
                rows = corridor_encounter(f, a.seed, a.localization, a.rate, log=log, debug=a.debug)
                all_rows += rows
                table.append((f, 'office corridor', summary(rows)))
            if a.walker:
                rows = run_one('office_walker', f, 1, a.seed, a.localization, a.rate,
                               goals_json='[[13.0, 5.0, 0.0]]', log=log, debug=a.debug)
                for r in rows:
                    r['scenario'] = 'walker'
                all_rows += rows
                table.append((f, 'office_walker', summary(rows)))
        if a.dock:
            f = a.followers.split(',')[0]
            rows = run_one('reception', f, 0, a.seed, a.localization, a.rate,
                           goals_json=json.dumps(dock_goals(a.dock, a.seed)), log=log, debug=a.debug)
            docks = [r for r in rows if r['goal'] % 2 == 1]
            for r in docks:
                r['scenario'] = 'dock'
            all_rows += rows
            within = [r for r in docks if r['error_m'] <= 0.10 and r['yaw_error_deg'] <= 5.0]
            dock_line = ('Docking (reception home base, %s, localization %s, judged on the ground truth): '
                         '%d / %d approaches end within 10 cm and 5 deg; errors %s m, %s deg; contacts %d '
                         '(all %d goals).\n\n' % (
                             f, a.localization, len(within), len(docks), [r['error_m'] for r in docks],
                             [r['yaw_error_deg'] for r in docks], sum(r['contacts'] for r in rows), len(rows)))
    with open(a.out, 'w') as out:
        out.write('# Navigation evaluation (%s, seed %d, localization %s)\n\n' % (a.world, a.seed, a.localization))
        out.write('| follower | world | success | contacts | min clearance [m] | median error [m] | s/m (median) |\n')
        out.write('|---|---|---|---|---|---|---|\n')
        for f, w, s in table:
            out.write('| %s | %s | %d / %d | %d | %.2f | %.3f | %.1f |\n' % (
                f, w, s['success'], s['goals'], s['contacts'], s['min_clearance_m'], s['median_error_m'], s['s_per_m']))
        out.write('\n' + dock_line)
        out.write('Per goal (JSON lines):\n\n```\n')
        for r in all_rows:
            out.write(json.dumps(r) + '\n')
        out.write('```\n')
    with open(a.out) as f:
        print(f.read())
    return 0


if __name__ == '__main__':
    sys.exit(main())
