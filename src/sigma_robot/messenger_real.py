"""`run_task messenger` on the real simulator stack (issue 15; docs/messenger.md).

Starts its own ROS master and one launch file (DIR/run.launch): sim.launch (the run's world
DIR/world.yaml = office + the people of the database, messenger_sim.run_world; colour view and
true depth for the face detector; simulated clock), navigation.launch (map loader from the
world's true grid, localization ground_truth | mcl, the navigator's move_base) and
messenger.launch (executive, observation node, face detector, speech, simulated people).
Waits for every interface, then for `messenger/result` (or the time limit), and judges by
ground truth: prints one JSON line (delivered, right_person, contacts, sim_time_s, questions,
locations_tried, ...), writes DIR/timeline.json, DIR/run.png (route over the occupancy map),
DIR/trace.txt (Fig 4.6/4.7-style lines: time, what was observed, the new action)."""
import json
import os
import sys
import time

from sigma_robot.messenger_sim import REPO, Grid, run_world

REQUIRED = [
    ('topic', '/ground_truth/odom', 'the simulator'),
    ('topic', '/sim/contacts', 'the simulator (contact counter)'),
    ('topic', '/map', 'the map loader'),
    ('topic', '/amcl_pose', 'the localization (ground truth or sigma-MCL)'),
    ('topic', '/move_base/status', 'the navigator (move_base action server)'),
    ('topic', '/messenger/observation', 'the observation node'),
    ('topic', '/screen/url', 'the messenger executive (its page)'),
]


BAG_TOPICS = ['/ground_truth/odom', '/amcl_pose', '/faces', '/screen/answer', '/screen/press',
              '/messenger/observation', '/messenger/action', '/messenger/event',
              '/messenger/result', '/move_base/goal', '/move_base/result', '/move_base/cancel',
              '/battery/level', '/sim/contacts', '/sim/people', '/speech/utterance', '/head/tilt']


def launch_xml(a, sc, world_yaml, roles, out, policy_file):
    L = ['<launch>',
         '  <include file="$(find sigma_robot)/launch/sim.launch">',
         '    <arg name="world" value="%s"/>' % world_yaml,
         '    <arg name="seed" value="%d"/>' % a.seed,
         '    <arg name="publish_clock" value="true"/>',
         '    <arg name="publish_depth" value="true"/>',
         '    <arg name="realtime_factor" value="%g"/>' % a.realtime_factor,
         # localization mcl: navigation.launch runs the features + VO pipeline with sigma_mcl
         '  </include>',
         '  <param name="/sim/publish_color" value="true"/>',
         '  <include file="$(find sigma_robot)/launch/navigation.launch">',
         '    <arg name="world" value="%s"/>' % a.world,
         '    <arg name="localization" value="%s"/>' % a.localization,
         '    <arg name="map_dir" value="%s"/>' % (a.map_dir or ''), '  </include>',
         '  <include file="$(find sigma_robot)/launch/messenger.launch">']
    args = dict(policy=a.policy, arbiter=a.arbiter, policy_file=policy_file or '',
                time_limit=a.time_limit, out=out, faces=a.faces, sender=sc['sender'],
                receiver=sc['receiver'], roles=json.dumps(roles),
                missing_answer='true' if sc['missing_answer'] else 'false', seed=a.seed,
                wav_dir=os.path.join(out, 'speech'))
    for k, v in args.items():
        L.append('    <arg name="%s" value="%s"/>' % (k, str(v).replace('"', '&quot;')))
    L.append('  </include>')
    if sc.get('lost_after_s') and a.localization == 'mcl':
        # the "localization degraded" runs: sigma-MCL given a wrong, uncertain pose mid-route
        L += ['  <node pkg="sigma_robot" type="localization_degrader" name="localization_degrader">',
              '    <param name="route" value="%d"/>' % sc['lost_route'],
              '    <param name="after" value="%g"/>' % sc['lost_after_s'], '  </node>']
    if a.bag:
        L.append('  <node pkg="rosbag" type="record" name="record" args="-O %s %s"/>' % (
            os.path.join(out, 'run.bag'), ' '.join(BAG_TOPICS)))
    L.append('</launch>')
    return '\n'.join(L) + '\n'


def plot(out, world, db, path, sc, people_at):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    import numpy as np
    g = Grid(os.path.join(REPO, 'worlds', world + '_grid.yaml'))
    img = np.array([list(r) for r in g.rows], dtype=float)
    fig, ax = plt.subplots(figsize=(6, 6.5))
    ax.imshow(img, cmap='gray', extent=g.extent(), origin='upper', vmin=0, vmax=255)
    if path:
        ax.plot([p[1] for p in path], [p[2] for p in path], 'b-', lw=1.2,
                label='route (ground truth)')
    for p in db.people:
        for i, loc in enumerate(p.locations):
            ax.plot(loc[0], loc[1], 'o', mfc='none', color='tab:orange')
            ax.annotate('%s %d' % (p.name, i + 1), loc[:2], fontsize=7)
    shown = set()
    for role, (x, y) in people_at:
        ax.plot(x, y, '^', color={'receiver': 'tab:green', 'sender': 'tab:purple'}.get(
            role, 'tab:red'), ms=8, label=None if role in shown else role)
        shown.add(role)
    ax.plot(db.home[0], db.home[1], 'rx', ms=10, mew=2, label='home')
    ax.legend(loc='upper right', fontsize=7)
    ax.set_title('messenger (%s): %s -> %s at location %d' % (
        sc['policy'], sc['sender'], sc['receiver'], sc['receiver_at']), fontsize=9)
    fig.savefig(os.path.join(out, 'run.png'), dpi=80)
    plt.close(fig)


def trace_lines(timeline):
    """Fig 4.6/4.7 style: time, what was observed in the second before, the new action."""
    lines, prev, seen = [], None, {}
    for e in timeline:
        act = e['action'] if isinstance(e['action'], str) else '/'.join(e['action'][:2])
        if act != prev:
            lines.append('%4d s  %-50s -> %s' % (e['t'], seen, act))
        prev, seen = act, e.get('obs', e.get('state'))
    return lines


def run(a, db, sc, pomdp_policy_file):
    """One delivery on the real stack; returns the exit code (prints the JSON line)."""
    from sigma_robot.supervisor.run_task import run_launch
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)

    def fail(msg):
        print(json.dumps({'delivered': False, 'right_person': False, 'error': msg}))
        sys.stdout.flush()
        return 2
    try:
        world, roles = run_world(db, sc['sender'], sc['receiver'], sc['receiver_at'],
                                 arrival=sc['arrival_s'], world=a.world,
                                 out=os.path.join(out, 'world.yaml'))
    except (OSError, ValueError) as e:
        return fail('run_task messenger: %s' % e)
    with open(os.path.join(out, 'run.launch'), 'w') as f:
        f.write(launch_xml(a, sc, os.path.join(out, 'world.yaml'), roles, out,
                           pomdp_policy_file))
    return run_launch(os.path.join(out, 'run.launch'), out, a.wait_stack, 'run_task messenger',
                      fail, lambda wall0: monitor(a, db, sc, roles, out, wall0), REQUIRED)


def monitor(a, db, sc, roles, out, wall0):
    import rospy
    from std_msgs.msg import String, UInt32
    from sigma_robot.msg import PersonClusters
    rospy.init_node('run_task_messenger', disable_signals=True)
    st = {'contacts': 0, 'result': None, 'people': []}
    rospy.Subscriber('/sim/contacts', UInt32, lambda m: st.update(contacts=m.data))
    rospy.Subscriber('/messenger/result', String,
                     lambda m: st.update(result=json.loads(m.data)))
    st['degraded'] = None
    rospy.Subscriber('/localization_degrader/degraded', String,
                     lambda m: st.update(degraded=json.loads(m.data)))
    rospy.Subscriber('/sim/people', PersonClusters,
                     lambda m: st.update(people=[(q.x, q.y) for q in m.positions]),
                     queue_size=1)
    t0 = rospy.Time.now().to_sec()
    while st['result'] is None and rospy.Time.now().to_sec() - t0 < a.time_limit + 60 and \
            time.time() - wall0 < a.wall_limit:
        time.sleep(0.5)
    ex = {}
    path = os.path.join(out, 'executive.json')
    for _ in range(20):
        if os.path.exists(path):
            break
        time.sleep(0.5)
    try:
        with open(path) as f:
            ex = json.load(f)
    except (OSError, ValueError):
        pass
    res = dict(st['result'] or {'delivered': False, 'right_person': False,
                                'error': 'no messenger/result within the time limit'})
    res.update(task='messenger', policy=a.policy,
               arbiter=a.arbiter if a.policy == 'msmdp' else None, world=a.world,
               seed=a.seed, mock=False, localization=a.localization, faces=a.faces,
               contacts=st['contacts'], wall_time_s=round(time.time() - wall0, 1),
               degraded=st['degraded'],
               **dict((k, sc[k]) for k in ('sender', 'receiver', 'receiver_at',
                                           'missing_answer', 'lost_after_s')))
    from sigma_robot.messenger_scenario import collapse
    tl = ex.get('timeline', [])
    res['actions'] = collapse([e['action'] if isinstance(e['action'], str)
                               else '/'.join(e['action'][:2]) for e in tl])
    lines = trace_lines(tl)
    with open(os.path.join(out, 'trace.txt'), 'w') as f:
        f.write('\n'.join(lines) + '\n')
    people_at = list(zip(roles, st['people']))
    with open(os.path.join(out, 'timeline.json'), 'w') as f:
        json.dump({'result': res, 'timeline': tl, 'path': ex.get('path', []),
                   'said': ex.get('said', []), 'events': ex.get('events', []),
                   'people': people_at}, f)
    try:
        plot(out, a.world, db, ex.get('path', []), dict(sc, policy=a.policy), people_at)
    except ImportError as e:
        res['plot_error'] = str(e)
    if a.trace:
        sys.stderr.write('\n'.join(lines) + '\n')
    print(json.dumps(res))
    sys.stdout.flush()
    return 0 if res.get('right_person') else 1
