"""`run_task messenger --policy pomdp|msmdp [--arbiter priority|value] --world office --seed N
--out DIR`: one seeded delivery by HOMER the messenger (issue 15), printing one JSON line
(delivered, right_person, contacts, sim_time_s, questions, locations_tried, ...) and writing
DIR/timeline.json (per second: action, observation / state) and DIR/run.png (the route).

By default on the real simulator stack (messenger_real: sim.launch with the database's
people, the navigator, ground-truth localization or σMCL, the face detector, the observation
node, the page, the executive node); --mock runs the in-process mock instead (messenger_mock: 1-Hz
kinematic robot, scripted people, no obstacles). The seed picks the sender and receiver from the people
database and, unless given, the scenario: receiver at location 1 + seed % 2; a missing answer
when seed % 5 == 3; the localization degraded 10 s into the route to the receiver when
seed % 5 == 4.
"""
import argparse
import hashlib
import json
import os
import random
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODEL = os.path.join(REPO, 'models', 'messenger', 'messenger.pomdp.spudd')
SOLVE = dict(beliefs=3500, time_limit=120, selection='sm', seed=1, max_iterations=60,
             strict=False, collection='random')      # docs/messenger_models.md


def find_mdp():
    for prefix in os.environ.get('CMAKE_PREFIX_PATH', '').split(os.pathsep):
        p = os.path.join(prefix, 'lib', 'sigma_robot', 'mdp')
        if prefix and os.access(p, os.X_OK):
            return p
    raise RuntimeError('run_task messenger: the `mdp` tool is not under CMAKE_PREFIX_PATH/lib/'
                       'sigma_robot (build the package and source devel/setup.bash)')


def model_hash():
    with open(MODEL, 'rb') as f:
        return hashlib.sha1(f.read()).hexdigest()[:12]


def alpha_path(cache_dir):
    """Where pomdp_policy caches the solved policy."""
    return os.path.join(cache_dir, 'messenger_%s_perseus.alpha' % model_hash())


def pomdp_policy(cache_dir, policy_file=None):
    """(policy, FactoredBelief): the model flattened and its Perseus policy solved once, cached
    in cache_dir by the model's hash (policy_file: an already solved alpha file)."""
    from sigma_robot import pomdp
    from sigma_robot.factored import FactoredBelief
    h = model_hash()
    os.makedirs(cache_dir, exist_ok=True)
    flat = os.path.join(cache_dir, 'messenger_%s.pomdp' % h)
    if not os.path.exists(flat):
        subprocess.check_call([find_mdp(), 'flatten', MODEL, '--out', flat + '.tmp'],
                              stdout=subprocess.DEVNULL)
        os.rename(flat + '.tmp', flat)
    belief = FactoredBelief.load(flat)
    alpha = policy_file or os.path.join(cache_dir, 'messenger_%s_perseus.alpha' % h)
    if os.path.exists(alpha):
        return pomdp.Policy.load(alpha), belief
    policy, _ = pomdp.solve_perseus(belief.model, **SOLVE)
    policy.save(alpha)
    return policy, belief


def scenario(seed, names, receiver_at=None, missing=None, lost_after=None):
    rng = random.Random(seed)
    sender, receiver = rng.sample(names, 2)
    receiver_at = receiver_at or 1 + seed % 2
    return dict(sender=sender, receiver=receiver, receiver_at=receiver_at,
                arrival_s=float(random.Random(seed + 1000).randint(2, 6)),
                lost_route=receiver_at,   # degraded on the route to the receiver
                missing_answer=(seed % 5 == 3) if missing is None else missing,
                lost_after_s=(10 if seed % 5 == 4 else None) if lost_after is None
                else (lost_after or None))


def plot(path, world, db, out_png):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    import yaml
    fig, ax = plt.subplots(figsize=(6, 6.5))
    with open(os.path.join(REPO, 'worlds', 'office.yaml')) as f:
        w = yaml.safe_load(f)
    for wall in w.get('walls', []):
        ax.plot([wall['from'][0], wall['to'][0]], [wall['from'][1], wall['to'][1]], 'k-', lw=2)
    ax.plot([p[1] for p in path], [p[2] for p in path], 'b-', lw=1, label='route')
    for p in db.people:
        for i, loc in enumerate(p.locations):
            ax.plot(loc[0], loc[1], 'o', mfc='none', color='tab:orange')
            ax.annotate('%s %d' % (p.name, i + 1), loc[:2], fontsize=7)
    ax.plot(db.home[0], db.home[1], 'rx', ms=10, mew=2, label='home')
    ax.set_aspect('equal')
    ax.legend(loc='upper right', fontsize=8)
    ax.set_title('messenger: %s -> %s' % (world.sender, world.receiver))
    fig.savefig(out_png, dpi=80)
    plt.close(fig)


def main(argv=None):
    from sigma_robot.messenger_executive import MsmdpExecutive, PomdpExecutive
    from sigma_robot.messenger_mock import MockMessengerWorld
    from sigma_robot.messenger_people import PeopleDatabase, PeopleError
    ap = argparse.ArgumentParser(prog='run_task messenger', description=__doc__.split('\n')[0])
    ap.add_argument('--policy', choices=['pomdp', 'msmdp'], required=True)
    ap.add_argument('--arbiter', choices=['priority', 'value'], default='priority')
    ap.add_argument('--world', default='office')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--out', required=True)
    ap.add_argument('--mock', action='store_true',
                    help='the in-process mock world instead of the real simulator stack')
    ap.add_argument('--sim', action='store_true', help='the real simulator stack (default)')
    ap.add_argument('--localization', choices=['ground_truth', 'mcl'], default='ground_truth',
                    help='real stack: navigation.launch localization (mcl: with the pipeline '
                    'and --map-dir; not tried on messenger runs)')
    ap.add_argument('--map-dir', default='', help='real stack: sigma-MCL map (localization mcl)')
    ap.add_argument('--faces', choices=['detector', 'truth'], default='detector',
                    help="real stack: the face detector or the simulator's true faces")
    ap.add_argument('--realtime-factor', type=float, default=1.0)
    ap.add_argument('--wait-stack', type=float, default=90.0, help='wall seconds')
    ap.add_argument('--wall-limit', type=float, default=3600.0, help='wall seconds')
    ap.add_argument('--bag', action='store_true',
                    help='real stack: record DIR/run.bag (poses, faces, page, observations, '
                    'actions, navigation; no images)')
    ap.add_argument('--receiver-at', type=int, choices=[1, 2])
    ap.add_argument('--missing-answer', type=int, choices=[0, 1])
    ap.add_argument('--lost-after', type=int,
                    help='localization degraded S s into the route to the receiver (0: never; '
                    'real stack: with --localization mcl, nodes/localization_degrader)')
    ap.add_argument('--met-after', type=int,
                    help='the receiver steps in front of the robot S s into the first route')
    ap.add_argument('--time-limit', type=int, default=1200, help='simulated seconds')
    ap.add_argument('--policy-file', help='a solved POMDP alpha file (else solved and cached)')
    ap.add_argument('--cache', default=os.path.join(os.environ.get(
        'ROS_HOME', os.path.expanduser('~/.ros')), 'messenger'))
    ap.add_argument('--trace', action='store_true', help='print the Fig 4.6/4.7-style lines')
    a = ap.parse_args(argv)

    def fail(msg):
        print(json.dumps({'delivered': False, 'error': msg}))
        sys.stdout.flush()
        return 2
    if a.mock and a.sim:
        return fail('run_task messenger: --mock and --sim exclude each other')
    people = a.world if a.world.endswith('.yaml') else os.path.join(
        REPO, 'worlds', a.world + '_people.yaml')
    try:
        db = PeopleDatabase.load(people)
    except PeopleError as e:
        return fail('run_task messenger: %s' % e)
    sc = scenario(a.seed, db.names(), a.receiver_at,
                  None if a.missing_answer is None else bool(a.missing_answer), a.lost_after)
    if not a.mock:
        from sigma_robot.messenger_real import run
        if a.met_after:
            return fail('run_task messenger: --met-after is mock-only')
        if a.lost_after and a.localization != 'mcl':
            return fail('run_task messenger: --lost-after on the real stack degrades sigma-MCL: '
                        'give --localization mcl (ground-truth localization cannot be degraded)')
        if sc['lost_after_s'] and a.localization != 'mcl':
            sc['lost_after_s'] = None   # seed % 5 == 4 on ground truth: nothing to degrade
        pf = None
        if a.policy == 'pomdp':          # solve (or load the cached policy) before the sim
            pf = a.policy_file or alpha_path(a.cache)
            if not a.policy_file:
                pomdp_policy(a.cache)
        return run(a, db, sc, pf)
    sc.pop('arrival_s')
    world = MockMessengerWorld(db, seed=a.seed, met_after_s=a.met_after, **sc)
    if a.policy == 'pomdp':
        policy, belief = pomdp_policy(a.cache, a.policy_file)
        ex = PomdpExecutive(policy, belief, world, db)
    else:
        from sigma_robot.msmdp import MessengerMsmdp
        ex = MsmdpExecutive(MessengerMsmdp.load(os.path.join(REPO, 'models', 'messenger'),
                                                arbiter=a.arbiter), world, db)
    res = ex.run(a.time_limit)
    res.update(task='messenger', policy=a.policy, arbiter=a.arbiter if a.policy == 'msmdp'
               else None, world=a.world, seed=a.seed, mock=True, **sc)
    from sigma_robot.messenger_scenario import collapse
    acts = [e['action'] if isinstance(e['action'], str) else '/'.join(e['action'][:2])
            for e in ex.timeline]
    res['actions'] = collapse(acts)
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, 'timeline.json'), 'w') as f:
        json.dump({'result': res, 'timeline': ex.timeline, 'path': world.path,
                   'said': world.said}, f)
    try:
        plot(world.path, world, db, os.path.join(out, 'run.png'))
    except ImportError as e:
        res['plot_error'] = str(e)
    if a.trace:
        # Fig 4.6/4.7 style: time, what was observed in the second before, the new action
        prev, seen = None, {}
        for e in ex.timeline:
            if e['action'] != prev:
                sys.stderr.write('%4d s  %-50s -> %s\n' % (e['t'], seen, e['action']))
            prev, seen = e['action'], e.get('obs', e.get('state'))
    print(json.dumps(res))
    sys.stdout.flush()
    return 0 if res['right_person'] else 1
