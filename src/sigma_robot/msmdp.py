"""Run-time of the messenger's MS-MDP (thesis Ch. 3): the three sub-policies act concurrently
on the global state, and conflicting actions are arbitrated.

Two arbiters (a conflict: a Navigator action that turns the head away from the person —
explore, navigate, go home, localize — with a Dialogue action that talks to them):

* ``priority`` — the thesis' rule: the Navigator wins, the Dialogue is muted;
* ``value`` — the thesis' future work: among the resolutions (Navigator's action, mute) and
  (a non-conflicting Navigator action, Dialogue's action), the one with the largest
  Q_N + Q_D, each Q_i(s_i, a) = R_i + γ Σ P_i(s_i' | s_i, a) V_i(s_i') from the sub-MDP's own
  model and solved value function.

    from sigma_robot.msmdp import MessengerMsmdp
    agent = MessengerMsmdp.load('models/messenger', arbiter='value')
    agent.act(state)      # -> ('navigate', 'mute', 'neutral'); state: {var: value} (13 vars)

The policies are the `mdp solve` outputs <module>.policy beside the .spudd files.
"""
import os

from sigma_robot.factored import FactoredPolicy
from sigma_robot.messenger_msmdp import DISCOUNT, Domain, conflict

MODULES = ('navigator', 'dialogue', 'gesture')


class MessengerMsmdp(object):
    def __init__(self, domain, policies, arbiter='priority'):
        if arbiter not in ('priority', 'value'):
            raise ValueError("arbiter must be 'priority' or 'value', not %r" % arbiter)
        self.domain = domain
        self.policies = policies        # {module: FactoredPolicy}
        self.arbiter = arbiter
        self.conflicts = 0   # decisions with conflicting proposals
        self.overrides = 0   # of which the value arbiter did not keep the Navigator's action

    @classmethod
    def load(cls, directory, arbiter='priority', reduced=False, suffix=''):
        pols = {}
        for m in MODULES:
            path = os.path.join(directory, '%s%s.policy' % (m, suffix))
            if not os.path.exists(path):
                raise IOError('%s: no solved policy (run `mdp solve %s --out %s`)'
                              % (path, path.replace('.policy', '.spudd'), path))
            pols[m] = FactoredPolicy.load(path)
        return cls(Domain(reduced), pols, arbiter)

    def local(self, module, state):
        return dict((v, state[v]) for v in self.domain.modules[module][0])

    def proposals(self, state):
        """Each sub-policy's action at the global state (projected on its variables)."""
        return tuple(self.policies[m].action(self.local(m, state)) for m in MODULES)

    def q(self, module, state, action):
        s = self.local(module, state)
        pol = self.policies[module]
        nxt = self.domain.local_next(module, action, s)
        return self.domain.local_reward(module, action, s) + DISCOUNT * sum(
            p * pol.value(s2) for p, s2 in nxt)

    def act(self, state):
        nav, dlg, ges = self.proposals(state)
        if not conflict(nav, dlg):
            return nav, dlg, ges
        self.conflicts += 1
        if self.arbiter == 'priority':
            return nav, 'mute', ges
        best, choice = None, None
        options = [(nav, 'mute')] + [(n, dlg) for n in self.domain.modules['navigator'][1]
                                     if not conflict(n, dlg)]
        for n, d in options:
            v = self.q('navigator', state, n) + self.q('dialogue', state, d)
            if best is None or v > best + 1e-12:
                best, choice = v, (n, d)
        if choice[0] != nav:
            self.overrides += 1
        return choice[0], choice[1], ges


def simulate(domain, policy_fn, runs, horizon, seed, start=None):
    """Mean and standard error of the discounted joint reward of policy_fn(state) -> joint
    action in the joint world, from `start` (default: idle) over `runs` seeded runs."""
    import math
    import random
    rng = random.Random(seed)
    totals = []
    for _ in range(runs):
        s = dict(start or domain.idle_state())
        total, disc = 0.0, 1.0
        for _ in range(horizon):
            j = policy_fn(s)
            if conflict(j[0], j[1]):
                raise ValueError('policy issued conflicting actions %s' % (j,))
            s2 = domain.sample_next(s, j, rng)
            total += disc * domain.joint_reward(s, s2)
            disc *= DISCOUNT
            s = s2
        totals.append(total)
    m = sum(totals) / len(totals)
    sd = math.sqrt(sum((t - m) ** 2 for t in totals) / max(1, len(totals) - 1))
    return m, sd / math.sqrt(len(totals))
