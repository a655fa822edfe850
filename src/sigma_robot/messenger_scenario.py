"""The scripted delivery of thesis Figs 4.6/4.7 at the ΔX (whole-action) level.

A small world answers whatever action the policy picks: the sender walks up after a seeded
number of waits, answers the three questions on the GUI, the receiver is NOT at the first
location (someone else there answers "no"), on the way to the second location the robot gets
lost once (the navigation ends neither at the goal nor at an unreachable mark), and after
localizing it reaches the receiver, who answers "yes". ``run(policy, belief)`` returns the
(action, observation) trace; the policy's belief is tracked with sigma_robot.factored.
"""
import random

from sigma_robot.messenger_pomdp import idle_state

EXPECTED = ['W', 'ASN', 'ARN', 'AM', 'GNG', 'N', 'C', 'GNG', 'N', 'L', 'N', 'C', 'GM']
EXPECTED_FIRST = ['W', 'ASN', 'ARN', 'AM', 'GNG', 'N', 'C', 'GM']  # receiver at location 1


def collapse(actions):
    """Consecutive repeats of an action are one (a running behaviour, or a repeated wait)."""
    out = []
    for a in actions:
        if not out or out[-1] != a:
            out.append(a)
    return out


class ScriptedWorld(object):
    """Ground truth of the Fig 4.6/4.7 run; step(action) -> observation {var: value}."""

    def __init__(self, seed, lost_on_second_route=True, receiver_at=2):
        rng = random.Random(seed)
        self.arrival = rng.randint(2, 6)     # waits before the sender walks up
        self.waits = 0
        self.person = None                   # None | 'sender' | 'other' | 'receiver'
        self.names = set()                   # answers given: 'sender', 'receiver', 'message'
        self.place = 'home'                  # home | loc1 | loc2 | away (between places)
        self.target = 0                      # 0: none yet, 1, 2, 3: no more
        self.lost = False
        self.get_lost = lost_on_second_route
        self.delivered = self.wrong_delivery = False
        self.receiver_at = 'loc%d' % receiver_at

    def obs(self, **kw):
        z = dict(omsg='false', sn='none', rn='none', rsp='none', fv='false', oal='false',
                 olu='false', loc='none')
        z['fv'] = 'true' if self.person else 'false'
        z.update(kw)
        return z

    def step(self, a):
        if a == 'W':
            self.waits += 1
            if self.place == 'home' and self.person is None and self.waits >= self.arrival \
                    and not self.delivered:
                self.person = 'sender'
            return self.obs()
        if a in ('ASN', 'ARN', 'AM'):
            if self.person != 'sender':
                return self.obs()
            if a == 'ASN':
                self.names.add('sender')
                return self.obs(sn='name', rsp='other')
            if a == 'ARN' and 'sender' in self.names:
                self.names.add('receiver')
                return self.obs(rn='name', rsp='other')
            if a == 'AM' and {'sender', 'receiver'} <= self.names:
                self.names.add('message')
                return self.obs(omsg='true', rsp='other')
            return self.obs(rsp='other')
        if a == 'GNG':
            if 'message' not in self.names or self.target >= 3:
                return self.obs()
            self.target += 1
            return self.obs(loc='val' if self.target <= 2 else 'nomore')
        if a == 'L':
            self.lost = False
            return self.obs()
        if a == 'N':
            goal = {1: 'loc1', 2: 'loc2'}.get(self.target)
            if goal is None or self.place == goal:
                return self.obs(oal='true' if goal and self.place == goal else 'false')
            self.person = None
            if self.lost or (goal == 'loc2' and self.get_lost):
                self.get_lost = False
                self.lost = True
                self.place = 'away'
                return self.obs()
            self.place = goal
            self.person = 'receiver' if goal == self.receiver_at else 'other'
            return self.obs(oal='true')
        if a == 'C':
            if self.person in ('other', 'receiver') and self.place in ('loc1', 'loc2'):
                return self.obs(rsp='yes' if self.person == 'receiver' else 'no')
            return self.obs()
        if a == 'GM':
            if 'message' in self.names and self.person is not None:
                if self.person == 'receiver':
                    self.delivered = True
                else:
                    self.wrong_delivery = True
            return self.obs()
        raise ValueError('unknown messenger action %r' % a)


def run(policy, belief, seed=1, max_steps=60, **world_kw):
    """Runs the policy (sigma_robot.pomdp.Policy) with the tracked FactoredBelief from the idle
    state until the message is given; returns (world, [(action, observation)])."""
    world = ScriptedWorld(seed, **world_kw)
    belief.set_state(idle_state())
    trace = []
    for _ in range(max_steps):
        a = belief.model.action_names[policy.action(belief.belief)]
        z = world.step(a)
        trace.append((a, z))
        belief.update(a, z)
        if world.delivered or world.wrong_delivery:
            break
    return world, trace


class ScriptedWorld1Hz(object):
    """The same run at Δχ = 1 s: an answer comes ANSWER_S seconds into a question, the first
    route takes ROUTE_S[0] s, on the second the robot gets lost after LOST_S s and wanders
    (no flag) until it localizes (LOCALIZE_S s), after which the route takes ROUTE_S[1] s.
    step(action, k) -> observation, with k the seconds the action has run (1 = just started).
    """
    ANSWER_S, ROUTE_S, LOST_S, LOCALIZE_S = 3, (60, 40), 30, 5

    def __init__(self, seed):
        self.w = ScriptedWorld(seed)     # the whole-action outcomes
        self.lost_pending = True

    def step(self, a, k):
        w = self.w
        quiet = w.obs()
        if a in ('W', 'GNG'):
            return w.step(a)
        if a in ('ASN', 'ARN', 'AM', 'C', 'GM'):
            return w.step(a) if k == self.ANSWER_S else quiet
        if a == 'L':
            return w.step(a) if k == self.LOCALIZE_S else quiet
        if a == 'N':
            if w.target == 2 and self.lost_pending:
                if k == self.LOST_S:
                    self.lost_pending = False
                    w.lost = True
                    w.person = None
                return w.obs()
            if w.lost:
                return w.obs()
            w.get_lost = False
            route = self.ROUTE_S[0] if w.target == 1 else self.ROUTE_S[1]
            return w.step('N') if k == route else w.obs(fv='false')
        raise ValueError('unknown messenger action %r' % a)


def run_1hz(policy, belief, seed=1, max_seconds=900, hazard=True, running_observation='W',
            commit=('L',)):
    """The executive of thesis §4.1.2 at 1 Hz: each second the ΔX policy picks an action at
    the tracked belief; the same action continues the running one (k + 1), another pre-empts
    it (k = 1); the belief takes the Δχ step (1 - β)·I + β·T_a with β = step_hazard(k, K_a)
    (or step_beta). An action in `commit` (L: σMCL's convergence is not observed) runs its
    K_a steps unless pre-empted by nothing. Returns (world, [(second, action, k, obs)])."""
    from sigma_robot.factored import step_beta, step_hazard
    from sigma_robot.messenger_pomdp import MAX_DURATIONS
    world = ScriptedWorld1Hz(seed)
    belief.set_state(idle_state())
    trace, running, k = [], None, 0
    for t in range(1, max_seconds + 1):
        if running in commit and k < MAX_DURATIONS[running]:
            a = running
        else:
            a = belief.model.action_names[policy.action(belief.belief)]
        k = k + 1 if a == running else 1
        running = a
        z = world.step(a, k)
        K = MAX_DURATIONS[a]
        beta = step_hazard(min(k, K), K) if hazard else step_beta(k, K)
        belief.update(a, z, beta=beta, running_observation=running_observation)
        trace.append((t, a, k, z))
        if world.w.delivered or world.w.wrong_delivery:
            break
    return world.w, trace
