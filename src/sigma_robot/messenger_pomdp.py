"""The messenger POMDP of thesis chapter 4 (§4.2, Figs 4.4/4.5; DIGEST §5.5).

9 hidden variables, 8 observation variables, 9 actions; 1,728 states, 768 observations. The
model is written at the ΔX (whole-action) level; MAX_DURATIONS are the K_a of Fig 4.5 for the
Δχ = 1 s model (src/pomdp/multistep.h). The thesis gives no CPT: every number below is ours and
docs/messenger_models.md says why. ``write(path)`` writes models/messenger/messenger.pomdp.spudd
(`python3 -m sigma_robot.messenger_pomdp` regenerates it; a test checks the file is current).
"""
import sys

from sigma_robot.spudd_writer import bern, cpt_text, fmt, same, value_text

T, F = 'true', 'false'
STATE = [  # Fig 4.4, file order (the first variable is the most significant in flat indices)
    ('msg', ['none', 'has', 'del']),
    ('hrn', [T, F]),
    ('hsn', [T, F]),
    ('al', [T, F]),
    ('tloc', ['none', 'loc', 'nomore']),
    ('lost', [T, F]),
    ('pc', [T, F]),
    ('conf', ['yes', 'no', 'never']),
    ('lu', [T, F]),
]
OBS = [
    ('omsg', [T, F]),
    ('sn', ['name', 'none']),
    ('rn', ['name', 'none']),
    ('rsp', ['yes', 'no', 'none', 'other']),
    ('fv', [T, F]),
    ('oal', [T, F]),
    ('olu', [T, F]),
    ('loc', ['none', 'val', 'nomore']),
]
ACTIONS = ['W', 'N', 'L', 'GNG', 'ASN', 'ARN', 'AM', 'C', 'GM']
MAX_DURATIONS = dict(W=1, N=120, L=20, GNG=1, ASN=8, ARN=8, AM=8, C=8, GM=8)  # Fig 4.5
DIALOGUE = ('ASN', 'ARN', 'AM', 'C', 'GM')
DISCOUNT = 0.95
DELIVERY_REWARD = 10.0
# Every action also costs STEP_COST: a constant shift of all rewards, which leaves the optimal
# policy unchanged, but with all rewards >= 0 Perseus' V_0 = 0 ties every belief after any
# backup and HM backs up one point forever (docs/messenger_models.md).
STEP_COST = 0.05

# Transition parameters (docs/messenger_models.md, table "transitions").
P_APPROACH = 0.2      # W: someone walks up to the waiting robot, per action
P_STAY_WAIT = 0.9     # W / L / GNG: a close person is still there
P_STAY_TALK = 0.95    # dialogue: the person stays while spoken to
P_ANSWER = 0.9        # ASN / ARN / AM: the GUI answer is given
P_REACH = 0.9         # N, localized, reachable target: the location is reached
P_UNREACH = 0.05      # N: the location turns out unreachable (of the remaining 0.1)
P_GET_LOST = 0.1      # N: the pose becomes uncertain on the way
P_LOCALIZE = 0.95     # L: σMCL converges
P_SECOND_LOC = 0.5    # GNG after a first location: a second one (else nomore)
P_PERSON_AT_LOC = 0.7  # N reaching the target: someone is there
P_PERSON_ELSE = 0.05   # N not reaching it: someone is close anyway
P_RECEIVER_AT_LOC = 0.5  # C at the target: the person is the receiver
P_RECEIVER_ELSE = 0.05   # C elsewhere
# Observation parameters (table "observations").
P_FACE_HIT, P_FACE_FALSE = 0.9, 0.05
P_ANSWER_SEEN, P_ANSWER_FALSE = 0.95, 0.05
P_RSP_RIGHT = 0.9
P_OAL_HIT, P_OAL_FALSE = 0.9, 0.05
P_OLU_HIT, P_OLU_FALSE = 0.9, 0.05
P_LOC_SEEN = 0.95


def domain(name):
    for n, vals in STATE + OBS:
        if n == name:
            return vals
    raise KeyError(name)


def P(*names):
    """Parent list [(name, values)]; a name ending in ' is a next-state parent."""
    return [(n, domain(n.rstrip("'"))) for n in names]


def resets(a):
    """The task restarts: the message was given (msg = del) or both locations failed."""
    return a['msg'] == 'del' or a['tloc'] == 'nomore'


def gng_works(a):
    """GNG fetches a location of the message's receiver (needs the message and the name)."""
    return a['msg'] == 'has' and a['hrn'] == T and a['tloc'] != 'nomore'


def moves(a):
    """N drives: there is a target, not reached, not known unreachable."""
    return a['tloc'] == 'loc' and a['al'] == F and a['lu'] == F


def transition(act, var):
    """(parents, fn) of P_act(var' | parents) at the ΔX level."""
    if var == 'msg':
        def fn(a):
            if resets(a):
                return same('none')
            if act == 'AM' and a['msg'] == 'none' and a['pc'] == T and a['hsn'] == T \
                    and a['hrn'] == T:
                return {'has': P_ANSWER, 'none': 1 - P_ANSWER}
            if act == 'GM' and a['msg'] == 'has' and a['pc'] == T:
                return same('del')
            return same(a['msg'])
        return P('msg', 'tloc', 'pc', 'hsn', 'hrn'), fn
    if var == 'hsn':
        def fn(a):
            if resets(a):
                return same(F)
            if act == 'ASN' and a['pc'] == T and a['hsn'] == F:
                return bern(P_ANSWER)
            return same(a['hsn'])
        return P('msg', 'tloc', 'pc', 'hsn'), fn
    if var == 'hrn':
        def fn(a):
            if resets(a):
                return same(F)
            if act == 'ARN' and a['pc'] == T and a['hsn'] == T and a['hrn'] == F:
                return bern(P_ANSWER)
            return same(a['hrn'])
        return P('msg', 'tloc', 'pc', 'hsn', 'hrn'), fn
    if var == 'tloc':
        def fn(a):
            if resets(a):
                return same('none')
            if act == 'GNG' and gng_works(a):
                if a['tloc'] == 'none':
                    return same('loc')
                return {'loc': P_SECOND_LOC, 'nomore': 1 - P_SECOND_LOC}
            return same(a['tloc'])
        return P('msg', 'tloc', 'hrn'), fn
    if var == 'al':
        def fn(a):
            if resets(a) or (act == 'GNG' and gng_works(a)):
                return same(F)
            if act == 'N' and moves(a) and a['lost'] == F:
                return bern(P_REACH)
            return same(a['al'])
        return P('msg', 'tloc', 'hrn', 'al', 'lu', 'lost'), fn
    if var == 'lu':
        def fn(a):
            if resets(a) or (act == 'GNG' and gng_works(a)):
                return same(F)
            if act == 'N' and moves(a) and a['lost'] == F and a["al'"] == F:
                return bern(P_UNREACH / (1 - P_REACH))
            return same(a['lu'])
        return P('msg', 'tloc', 'hrn', 'al', 'lu', 'lost', "al'"), fn
    if var == 'lost':
        def fn(a):
            if act == 'N' and a['tloc'] == 'loc' and a['msg'] != 'del':
                return same(T) if a['lost'] == T else bern(P_GET_LOST)
            if act == 'L':
                return bern(1 - P_LOCALIZE)
            return same(a['lost'])
        return P('msg', 'tloc', 'lost'), fn
    if var == 'pc':
        def fn(a):
            if act == 'W':
                return bern(P_STAY_WAIT if a['pc'] == T else P_APPROACH)
            if act in DIALOGUE:
                return bern(P_STAY_TALK) if a['pc'] == T else same(F)
            if act == 'N' and moves(a) and not resets(a):
                return bern(P_PERSON_AT_LOC if a["al'"] == T else P_PERSON_ELSE)
            return bern(P_STAY_WAIT) if a['pc'] == T else same(F)
        return P('msg', 'tloc', 'al', 'lu', 'pc', "al'"), fn
    if var == 'conf':
        def fn(a):
            if resets(a) or (act == 'GNG' and gng_works(a)):
                return same('never')
            if act == 'C' and a['msg'] == 'has' and a['pc'] == T and a['conf'] == 'never':
                p = P_RECEIVER_AT_LOC if a['al'] == T else P_RECEIVER_ELSE
                return {'yes': p, 'no': 1 - p}
            return same(a['conf'])
        return P('msg', 'tloc', 'hrn', 'al', 'pc', 'conf'), fn
    raise KeyError(var)


def observation(act, var):
    """(parents, fn) of P_act(var' | next state). A variable the action's behaviour does not
    produce takes its default value (probability 1), except fv: the face detector always runs."""
    if var == 'fv':
        return P("pc'"), lambda a: bern(P_FACE_HIT if a["pc'"] == T else P_FACE_FALSE)
    if var == 'sn' and act == 'ASN':
        return P("hsn'"), lambda a: bern(P_ANSWER_SEEN if a["hsn'"] == T else P_ANSWER_FALSE,
                                         'name', 'none')
    if var == 'rn' and act == 'ARN':
        return P("hrn'"), lambda a: bern(P_ANSWER_SEEN if a["hrn'"] == T else P_ANSWER_FALSE,
                                         'name', 'none')
    if var == 'omsg' and act == 'AM':
        return P("msg'"), lambda a: bern(P_ANSWER_SEEN if a["msg'"] == 'has' else
                                         P_ANSWER_FALSE)
    if var == 'rsp' and act == 'C':
        def fn(a):
            c = a["conf'"]
            if c == 'never':
                return {'none': P_RSP_RIGHT, 'other': 1 - P_RSP_RIGHT}
            wrong = (1 - P_RSP_RIGHT) / 2
            return {c: P_RSP_RIGHT, ('no' if c == 'yes' else 'yes'): wrong, 'other': wrong}
        return P("conf'"), fn
    if var == 'rsp' and act in ('ASN', 'ARN', 'AM'):
        return P("pc'"), lambda a: (bern(P_RSP_RIGHT, 'other', 'none') if a["pc'"] == T
                                    else bern(P_RSP_RIGHT, 'none', 'other'))
    if var == 'oal' and act == 'N':
        return P("al'"), lambda a: bern(P_OAL_HIT if a["al'"] == T else P_OAL_FALSE)
    if var == 'olu' and act == 'N':
        return P("lu'"), lambda a: bern(P_OLU_HIT if a["lu'"] == T else P_OLU_FALSE)
    if var == 'loc' and act == 'GNG':
        def fn(a):
            t = a["tloc'"]
            if t == 'none':
                return same('none')
            seen = 'val' if t == 'loc' else 'nomore'
            return {seen: P_LOC_SEEN, 'none': 1 - P_LOC_SEEN}
        return P("tloc'"), fn
    default = {'omsg': F, 'sn': 'none', 'rn': 'none', 'rsp': 'none', 'oal': F, 'olu': F,
               'loc': 'none'}[var]
    return [], lambda a: same(default)


def reward(act):
    """GM to the confirmed receiver (present) earns the delivery reward; every action costs
    STEP_COST."""
    if act != 'GM':
        return [], lambda a: -STEP_COST
    return P('msg', 'pc', 'conf'), lambda a: (DELIVERY_REWARD if a['msg'] == 'has' and
                                              a['pc'] == T and a['conf'] == 'yes' else 0.0) \
        - STEP_COST


def text():
    out = ['// HOMER\'s message-delivery POMDP (thesis §4.2, Figs 4.4/4.5), ΔX (whole-action)',
           '// level. Generated by `python3 -m sigma_robot.messenger_pomdp`; every number is',
           '// explained in docs/messenger_models.md. No init: the initial belief is uniform.',
           '// Maximum durations K_a (Δχ = 1 s steps, Fig 4.5):']
    out.append('//   ' + ' '.join('%s:%d' % (a, MAX_DURATIONS[a]) for a in ACTIONS))
    out.append('(variables')
    out += ['  (%s %s)' % (n, ' '.join(v)) for n, v in STATE]
    out.append(')')
    out.append('(observations')
    out += ['  (%s %s)' % (n, ' '.join(v)) for n, v in OBS]
    out.append(')')
    for act in ACTIONS:
        out.append('')
        out.append('action %s' % act)
        for var, vals in STATE:
            parents, fn = transition(act, var)
            out.append('  %s %s' % (var, cpt_text(var, vals, parents, fn, '%s/%s' % (act, var))))
        out.append('  observe')
        for var, vals in OBS:
            parents, fn = observation(act, var)
            out.append('    %s %s' % (var, cpt_text(var, vals, parents, fn,
                                                    '%s/obs %s' % (act, var))))
        out.append('  endobserve')
        r = reward(act)
        out.append('  cost %s' % value_text(r[0], lambda a, f=r[1]: -f(a)))
        out.append('endaction')
    out.append('')
    out.append('reward (0)')
    out.append('discount %s' % fmt(DISCOUNT))
    out.append('tolerance 0.001')
    return '\n'.join(out) + '\n'


def idle_state():
    """The robot at home, localized, nobody close, no task: the scripted runs' start."""
    return dict(msg='none', hrn=F, hsn=F, al=F, tloc='none', lost=F, pc=F, conf='never', lu=F)


def write(path):
    with open(path, 'w') as f:
        f.write(text())


if __name__ == '__main__':
    write(sys.argv[1] if len(sys.argv) > 1 else 'models/messenger/messenger.pomdp.spudd')
