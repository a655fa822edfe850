"""The messenger as a multiply sectioned MDP (thesis Ch. 3, Tables 3.1/3.2; DIGEST §4.2).

One joint world model over the 13 variables of Table 3.1 and the joint action (navigator,
dialogue, gesture) of Table 3.2; every number is ours (docs/messenger_models.md). From it:

* the three sub-MDPs (Navigator, Dialogue, Gesture) over their Table 3.1 variables: sub-MDP i
  sees only its variables and actions; a variable outside its set is averaged out with a
  uniform marginal, and the other modules' actions are averaged uniformly over those that do
  not conflict with its own action (the designer's assumption "the others do not block me");
* the joint MDP over the non-conflicting joint actions (the optimum the MS-MDP approximates),
  written only for a reduced domain (``reduced=True``: names {none, p1}; voice heard and
  called Homer dropped), where it has 4,608 states and 48 actions.

``write_all(dir)`` writes navigator/dialogue/gesture.spudd (full domain) to models/messenger/
(`python3 -m sigma_robot.messenger_msmdp`); ``Domain.sample_next`` simulates the joint world.
"""
import itertools
import os
import sys

from sigma_robot.spudd_writer import cpt_text, fmt, value_text

T, F = 'true', 'false'
NAV_ACTIONS = ['explore', 'navigate', 'go_home', 'wait', 'localize', 'get_new_goal']
DLG_ACTIONS = ['ask', 'confirm', 'give_message', 'mute']
GES_ACTIONS = ['neutral', 'happy', 'sad', 'angry']
DRIVING = ('explore', 'navigate', 'go_home')
HEAD_AWAY = DRIVING + ('localize',)      # the head cannot face a person
TALK = ('ask', 'confirm', 'give_message')
DISCOUNT = 0.95
R_RECEIVE, R_DELIVER, R_BATTERY = 1.0, 10.0, -5.0
TALK_COST = 0.05       # Dialogue: speaking when it achieves nothing annoys (mute otherwise)
GESTURE_COST = 0.002   # Gesture: a non-neutral face costs a little (neutral when it does not help)
PC_STAY = dict(neutral=0.85, happy=0.95, sad=0.8, angry=0.5)  # a close person stays
P_APPROACH = 0.1       # someone walks up to the stationary robot
P_ANSWER = dict(neutral=0.8, happy=0.9, sad=0.7, angry=0.5)  # ask: the question is answered
P_GIVE = dict(neutral=0.85, happy=0.95, sad=0.8, angry=0.6)   # give_message after "yes"
P_RECEIVER_THERE = 0.6  # confirm at a location: "yes"
P_ARRIVE = 0.3         # navigate: arrives this step
P_UNREACH = 0.03       # navigate: the location turns out unreachable
P_GET_LOST = 0.05      # driving: the pose becomes uncertain
P_LOCALIZE = 0.8       # localize: σMCL converges
P_GOAL = 0.95          # get_new_goal: the location generator answers
P_BATTERY = 0.01, 0.02  # battery becomes low: stationary, driving
P_RECHARGE = 0.3       # go_home: home reached and recharged this step
P_ARRIVE_PERSON = 0.6  # arriving at the location: someone is there


def conflict(nav, dlg):
    return nav in HEAD_AWAY and dlg in TALK


JOINT_ACTIONS = [(n, d, g) for n in NAV_ACTIONS for d in DLG_ACTIONS for g in GES_ACTIONS
                 if not conflict(n, d)]


class Domain(object):
    """Variables, their owners and the joint CPTs; full (Table 3.1) or reduced."""

    def __init__(self, reduced=False):
        names = ['none', 'p1'] if reduced else ['none', 'p1', 'p2', 'p3', 'p4']
        self.reduced = reduced
        self.names = names[1:]
        self.vars = [
            ('has_message', ['no', 'yes', 'given']),
            ('receiver_name', names),
            ('sender_name', names),
            ('at_location', [T, F]),
            ('has_location', [T, F]),
            ('location_unreachable', [T, F]),
            ('receiver_unreachable', [T, F]),
            ('battery_low', [T, F]),
            ('uncertain_location', [T, F]),
            ('voice_heard', [T, F]),
            ('person_close', [T, F]),
            ('called_homer', [T, F]),
            ('yes_no', ['none', 'yes', 'no']),
        ]
        if reduced:
            self.vars = [v for v in self.vars if v[0] not in ('voice_heard', 'called_homer')]
        self.domains = dict(self.vars)
        common = ['has_message', 'receiver_name', 'sender_name', 'at_location']
        self.modules = {  # Table 3.1's MDP column
            'navigator': (common + ['has_location', 'location_unreachable',
                                    'receiver_unreachable', 'battery_low',
                                    'uncertain_location'], NAV_ACTIONS),
            'dialogue': (common + ['voice_heard', 'person_close', 'called_homer', 'yes_no'],
                         DLG_ACTIONS),
            'gesture': (common + ['voice_heard', 'person_close', 'called_homer', 'yes_no'],
                        GES_ACTIONS),
        }
        for k, (vs, acts) in self.modules.items():
            self.modules[k] = ([v for v in vs if v in self.domains], acts)

    def sample_order(self, names):
        """`names` ordered so that a synchronic parent x' comes before its children."""
        out, pending = [], list(names)
        while pending:
            for v in pending:
                if all(p.rstrip("'") in out or p.rstrip("'") not in names
                       for p in self.cpt(v)[0] if p.endswith("'")):
                    out.append(v)
                    pending.remove(v)
                    break
            else:
                raise ValueError('synchronic arcs form a cycle among %s' % pending)
        return out

    # ---- the joint world: P(x' | parents, (nav, dlg, ges)) --------------------------------
    def cpt(self, var):
        """(parent names, fn(assign, nav, dlg, ges) -> {value: p}) of the joint model."""
        names = self.names

        def name_dist(g):
            out = dict((n, P_ANSWER[g] / len(names)) for n in names)
            out['none'] = 1 - P_ANSWER[g]
            return out

        if var == 'has_message':
            def fn(a, n, d, g):
                m = a['has_message']
                if m == 'given':
                    return {'no': 1.0}
                if n in HEAD_AWAY:
                    return {m: 1.0}
                if m == 'no' and d == 'ask' and a['person_close'] == T and \
                        a['sender_name'] != 'none' and a['receiver_name'] != 'none':
                    return {'yes': P_ANSWER[g], 'no': 1 - P_ANSWER[g]}
                if m == 'yes' and d == 'give_message' and a['person_close'] == T and \
                        a['at_location'] == T and a['yes_no'] == 'yes':
                    return {'given': P_GIVE[g], 'yes': 1 - P_GIVE[g]}
                return {m: 1.0}
            return ['has_message', 'sender_name', 'receiver_name', 'person_close',
                    'at_location', 'yes_no'], fn
        if var == 'sender_name':
            def fn(a, n, d, g):
                if a['has_message'] == 'given':
                    return {'none': 1.0}
                if a['sender_name'] == 'none' and d == 'ask' and n not in HEAD_AWAY and \
                        a['person_close'] == T:
                    return name_dist(g)
                return {a['sender_name']: 1.0}
            return ['has_message', 'sender_name', 'person_close'], fn
        if var == 'receiver_name':
            def fn(a, n, d, g):
                if a['has_message'] == 'given':
                    return {'none': 1.0}
                if a['receiver_name'] == 'none' and a['sender_name'] != 'none' and \
                        d == 'ask' and n not in HEAD_AWAY and a['person_close'] == T:
                    return name_dist(g)
                return {a['receiver_name']: 1.0}
            return ['has_message', 'sender_name', 'receiver_name', 'person_close'], fn
        if var == 'at_location':
            def fn(a, n, d, g):
                if a['has_message'] == 'given' or n in ('explore', 'go_home', 'get_new_goal'):
                    return {F: 1.0}
                if n == 'navigate' and a['at_location'] == F and a['has_location'] == T and \
                        a['location_unreachable'] == F and a['uncertain_location'] == F:
                    return {T: P_ARRIVE, F: 1 - P_ARRIVE}
                return {a['at_location']: 1.0}
            return ['has_message', 'at_location', 'has_location', 'location_unreachable',
                    'uncertain_location'], fn
        if var == 'has_location':
            def fn(a, n, d, g):
                if a['has_message'] == 'given':
                    return {F: 1.0}
                if n == 'get_new_goal' and a['has_message'] == 'yes' and \
                        a['receiver_name'] != 'none':
                    return {T: P_GOAL, F: 1 - P_GOAL}
                return {a['has_location']: 1.0}
            return ['has_message', 'has_location', 'receiver_name'], fn
        if var == 'location_unreachable':
            def fn(a, n, d, g):
                if a['has_message'] == 'given' or n == 'get_new_goal':
                    return {F: 1.0}
                if n == 'navigate' and a['at_location'] == F and a['has_location'] == T and \
                        a['location_unreachable'] == F and a['uncertain_location'] == F:
                    return {T: P_UNREACH, F: 1 - P_UNREACH}
                return {a['location_unreachable']: 1.0}
            return ['has_message', 'at_location', 'has_location', 'location_unreachable',
                    'uncertain_location'], fn
        if var == 'receiver_unreachable':
            def fn(a, n, d, g):
                if a['has_message'] == 'given' or n == 'get_new_goal':
                    return {F: 1.0}
                if a['yes_no'] == 'no' and a['at_location'] == T:
                    return {T: 1.0}     # the person at the location said "no"
                return {a['receiver_unreachable']: 1.0}
            return ['has_message', 'receiver_unreachable', 'yes_no', 'at_location'], fn
        if var == 'battery_low':
            def fn(a, n, d, g):
                if a['battery_low'] == T:
                    return {F: P_RECHARGE, T: 1 - P_RECHARGE} if n == 'go_home' else {T: 1.0}
                p = P_BATTERY[1] if n in DRIVING else P_BATTERY[0]
                return {T: p, F: 1 - p}
            return ['battery_low'], fn
        if var == 'uncertain_location':
            def fn(a, n, d, g):
                if n == 'localize':
                    return {F: P_LOCALIZE, T: 1 - P_LOCALIZE}
                if n in DRIVING and a['uncertain_location'] == F:
                    return {T: P_GET_LOST, F: 1 - P_GET_LOST}
                return {a['uncertain_location']: 1.0}
            return ['uncertain_location'], fn
        if var == 'person_close':
            def fn(a, n, d, g):
                if n in DRIVING:
                    if a['at_location'] == F and a["at_location'"] == T:
                        return {T: P_ARRIVE_PERSON, F: 1 - P_ARRIVE_PERSON}
                    return {F: 1.0}
                if a['person_close'] == T:
                    return {T: PC_STAY[g], F: 1 - PC_STAY[g]}
                return {T: P_APPROACH, F: 1 - P_APPROACH}
            return ['person_close', 'at_location', "at_location'"], fn
        if var == 'voice_heard':
            def fn(a, n, d, g):
                if a["person_close'"] == T:
                    p = 0.8 if d in TALK and n not in HEAD_AWAY else 0.5
                else:
                    p = 0.05
                return {T: p, F: 1 - p}
            return ["person_close'"], fn
        if var == 'called_homer':
            def fn(a, n, d, g):
                p = 0.3 if a["person_close'"] == T and a['has_message'] == 'no' else 0.02
                return {T: p, F: 1 - p}
            return ['has_message', "person_close'"], fn
        if var == 'yes_no':
            def fn(a, n, d, g):
                if a['has_message'] == 'given' or n in DRIVING or n == 'get_new_goal' or \
                        a['person_close'] == F:
                    return {'none': 1.0}
                if d == 'confirm' and n not in HEAD_AWAY:
                    if a['has_message'] == 'yes' and a['at_location'] == T and \
                            a['receiver_unreachable'] == F:
                        return {'yes': P_RECEIVER_THERE, 'no': 1 - P_RECEIVER_THERE}
                    return {'no': 0.8, 'none': 0.2}
                return {a['yes_no']: 1.0}
            return ['has_message', 'person_close', 'at_location', 'receiver_unreachable',
                    'yes_no'], fn
        raise KeyError(var)

    def joint_reward(self, s, s2):
        r = R_BATTERY if s['battery_low'] == T else 0.0
        if s['has_message'] == 'no' and s2['has_message'] == 'yes':
            r += R_RECEIVE
        if s['has_message'] == 'yes' and s2['has_message'] == 'given':
            r += R_DELIVER
        return r

    # ---- sub-MDPs -------------------------------------------------------------------------
    def others(self, module, act):
        """The joint actions sub-MDP `module` averages over, for its own action `act`."""
        idx = {'navigator': 0, 'dialogue': 1, 'gesture': 2}[module]
        return [j for j in JOINT_ACTIONS if j[idx] == act]

    def local_cpt(self, module, var, act):
        """(local parents, fn(assign) -> dist) of sub-MDP `module`: non-local parents are
        uniform, the other modules' actions uniform over the compatible joint actions."""
        local = self.modules[module][0]
        parents, fn = self.cpt(var)
        lp = [p for p in parents if p.rstrip("'") in local]
        hidden = [p for p in parents if p.rstrip("'") not in local]
        joints = self.others(module, act)

        def lfn(a):
            out = {}
            doms = [self.domains[h.rstrip("'")] for h in hidden]
            combos = list(itertools.product(*doms)) or [()]
            w = 1.0 / (len(combos) * len(joints))
            full = dict(a)
            for combo in combos:
                full.update(zip(hidden, combo))
                for j in joints:
                    for v, p in fn(full, *j).items():
                        out[v] = out.get(v, 0.0) + w * p
            return out
        return [(p, self.domains[p.rstrip("'")]) for p in lp], lfn

    def local_next(self, module, act, s):
        """[(probability, next local state)] of sub-MDP `module` from local state s."""
        local = self.modules[module][0]
        outs = [(1.0, {})]
        cpts = dict((v, self.local_cpt(module, v, act)) for v in local)
        for v in self.sample_order(local):
            parents, fn = cpts[v]
            nxt = []
            for p, s2 in outs:
                a = dict(s)
                a.update(("%s'" % k, x) for k, x in s2.items())
                for val, q in fn(a).items():
                    if q > 0:
                        d = dict(s2)
                        d[v] = val
                        nxt.append((p * q, d))
            outs = nxt
        return outs

    def local_reward(self, module, act, s):
        """Expected reward of sub-MDP `module` (Navigator: receive, deliver, battery; the
        others: receive, deliver) plus its own action costs."""
        dist = self.local_cpt(module, 'has_message', act)[1](s)
        r = 0.0
        if s['has_message'] == 'no':
            r += R_RECEIVE * dist.get('yes', 0.0)
        if s['has_message'] == 'yes':
            r += R_DELIVER * dist.get('given', 0.0)
        if module == 'navigator' and s['battery_low'] == T:
            r += R_BATTERY
        if module == 'dialogue' and act in TALK:
            r -= TALK_COST
        if module == 'gesture' and act != 'neutral':
            r -= GESTURE_COST
        return r

    def submdp_text(self, module):
        local, acts = self.modules[module]
        out = ['// HOMER MS-MDP, %s sub-MDP (thesis Ch. 3, Tables 3.1/3.2)%s.' % (
            module, ', reduced domain' if self.reduced else ''),
            '// Generated by sigma_robot.messenger_msmdp; numbers in docs/messenger_models.md.',
            '(variables']
        out += ['  (%s %s)' % (v, ' '.join(self.domains[v])) for v in local]
        out.append(')')
        rparents = [(v, self.domains[v]) for v in local]
        for act in acts:
            out.append('action %s' % act)
            for v in local:
                parents, fn = self.local_cpt(module, v, act)
                out.append('  %s %s' % (v, cpt_text(v, self.domains[v], parents, fn,
                                                    '%s/%s/%s' % (module, act, v))))
            out.append('  cost %s' % value_text(
                rparents, lambda a, act=act: -self.local_reward(module, act, a)))
            out.append('endaction')
        out.append('reward (0)')
        out.append('discount %s' % fmt(DISCOUNT))
        out.append('tolerance 0.0001')
        return '\n'.join(out) + '\n'

    def joint_text(self):
        """The joint MDP over the non-conflicting joint actions (reduced domain only)."""
        if not self.reduced:
            raise ValueError('the joint MDP is written for the reduced domain only')
        out = ['// HOMER joint MDP (reduced domain), the optimum the MS-MDP approximates.',
               '(variables']
        out += ['  (%s %s)' % (v, ' '.join(d)) for v, d in self.vars]
        out.append(')')
        allp = [(v, d) for v, d in self.vars]
        for j in JOINT_ACTIONS:
            out.append('action %s' % '__'.join(j))
            for v, dom in self.vars:
                parents, fn = self.cpt(v)
                out.append('  %s %s' % (v, cpt_text(
                    v, dom, [(p, self.domains[p.rstrip("'")]) for p in parents],
                    lambda a, fn=fn, j=j: fn(a, *j), 'joint/%s' % v)))

            def cost(a, j=j):
                p = self.cpt('has_message')[1](a, *j)
                r = R_BATTERY if a['battery_low'] == T else 0.0
                if a['has_message'] == 'no':
                    r += R_RECEIVE * p.get('yes', 0.0)
                if a['has_message'] == 'yes':
                    r += R_DELIVER * p.get('given', 0.0)
                return -r
            out.append('  cost %s' % value_text(allp, cost))
            out.append('endaction')
        out.append('reward (0)')
        out.append('discount %s' % fmt(DISCOUNT))
        out.append('tolerance 0.0001')
        return '\n'.join(out) + '\n'

    # ---- simulation -----------------------------------------------------------------------
    def idle_state(self):
        s = dict((v, d[-1] if d[0] == T else d[0]) for v, d in self.vars)
        return s   # no message, no names, every flag false, yes_no none

    def sample_next(self, s, joint, rng):
        s2 = {}
        for v in self.sample_order([n for n, _ in self.vars]):
            parents, fn = self.cpt(v)
            a = dict(s)
            a.update(("%s'" % k, x) for k, x in s2.items())
            dist = fn(a, *joint)
            u, acc = rng.random(), 0.0
            choice = None
            for val, p in dist.items():
                acc += p
                choice = val
                if u < acc:
                    break
            s2[v] = choice
        return s2


def write_all(directory, reduced=False):
    dom = Domain(reduced)
    paths = []
    for module in ('navigator', 'dialogue', 'gesture'):
        path = os.path.join(directory, '%s%s.spudd' % (module, '_reduced' if reduced else ''))
        with open(path, 'w') as f:
            f.write(dom.submdp_text(module))
        paths.append(path)
    if reduced:
        path = os.path.join(directory, 'joint_reduced.spudd')
        with open(path, 'w') as f:
            f.write(dom.joint_text())
        paths.append(path)
    return paths


if __name__ == '__main__':
    write_all(sys.argv[1] if len(sys.argv) > 1 else 'models/messenger')
