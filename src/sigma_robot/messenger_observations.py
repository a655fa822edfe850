"""The messenger's observations at 1 Hz (thesis §1, §5.5; issue 15 item 2), ROS-free.

Each second the behaviours' outputs (`Outputs`) become
* the POMDP's observation variables (`pomdp_observation`, Fig 4.4): fv from the face detector;
  sn / rn / omsg and rsp from the robot's web page; oal / olu from the navigator's result; loc
  from the location generator. A variable the running action's behaviour does not produce keeps
  its default (the model gives it probability 1 there, docs/messenger_models.md), so an answer
  typed while the robot navigates is not reported as sn;
* the MS-MDP's 13 state variables (`MsmdpState`, Table 3.1): the most likely value of each
  module's belief, as the thesis' Manager does (person_close is a binary Bayes filter over the
  face detector with the POMDP's sensor model; the others are the behaviours' latest outputs).
nodes/messenger_observations is the rospy wrapper.
"""
from sigma_robot.messenger_pomdp import P_APPROACH, P_FACE_FALSE, P_FACE_HIT, P_STAY_WAIT

DEFAULT = dict(omsg='false', sn='none', rn='none', rsp='none', fv='false', oal='false',
               olu='false', loc='none')
ANSWER_KINDS = ('sender_name', 'receiver_name', 'message', 'yes_no')
UNREACHABLE = ('aborted', 'rejected')    # NavResult reasons meaning "location unreachable"


class Outputs(object):
    """One second of behaviour outputs.
    face_visible: the face detector saw a face; answers: [(kind, value)] from the page
    (kind in ANSWER_KINDS; an empty value is a missing answer); nav: the navigator's result
    if it ended this second (supervisor.navigate.NavResult), else None; goal: the generator's
    answer this second: 'val' | 'nomore' | None; voice: speech heard; battery: level 0–1 or
    None; std_xy: σMCL's spread [m] or None; called: someone called HOMER on the page."""

    def __init__(self, face_visible=False, answers=(), nav=None, goal=None, voice=False,
                 battery=None, std_xy=None, called=False):
        for kind, _ in answers:
            if kind not in ANSWER_KINDS:
                raise ValueError('messenger observations: unknown answer kind %r (one of %s)'
                                 % (kind, ', '.join(ANSWER_KINDS)))
        if goal not in (None, 'val', 'nomore'):
            raise ValueError("messenger observations: goal must be 'val', 'nomore' or None, "
                             "not %r" % (goal,))
        self.face_visible, self.answers = face_visible, list(answers)
        self.nav, self.goal = nav, goal
        self.voice, self.battery, self.std_xy, self.called = voice, battery, std_xy, called

    def answer(self, kind):
        """The last answer of kind this second ('' = given empty), or None."""
        vals = [v for k, v in self.answers if k == kind]
        return vals[-1] if vals else None


def pomdp_observation(action, out):
    """The POMDP observation {var: value} for one second of the running action."""
    z = dict(DEFAULT)
    z['fv'] = 'true' if out.face_visible else 'false'
    if action in ('ASN', 'ARN', 'AM'):
        var, kind = {'ASN': ('sn', 'sender_name'), 'ARN': ('rn', 'receiver_name'),
                     'AM': ('omsg', 'message')}[action]
        v = out.answer(kind)
        if v:
            z[var] = 'true' if var == 'omsg' else 'name'
        if out.answers:
            z['rsp'] = 'other'      # typing an answer is a response of another kind
    elif action == 'C':
        yn = out.answer('yes_no')
        if yn in ('yes', 'no'):
            z['rsp'] = yn
        elif out.answers:
            z['rsp'] = 'other'
    elif action == 'N' and out.nav is not None:
        if out.nav.success:
            z['oal'] = 'true'
        elif out.nav.reason in UNREACHABLE:
            z['olu'] = 'true'
    elif action == 'GNG' and out.goal is not None:
        z['loc'] = out.goal
    return z


class MsmdpState(object):
    """The MS-MDP's global state from the behaviours' outputs (most likely values)."""
    BATTERY_LOW = 0.2       # level below which battery_low
    BATTERY_OK = 0.5        # ... and above which no more (ours: hysteresis, charge before going on)
    UNCERTAIN_XY = 0.5      # σMCL spread [m] above which uncertain_location

    def __init__(self, db=None):
        self.db = db        # PeopleDatabase (names -> p1..p4); None: any name -> p1
        self.p_close = 0.0
        self.s = dict(has_message='no', receiver_name='none', sender_name='none',
                      at_location='false', has_location='false', location_unreachable='false',
                      receiver_unreachable='false', battery_low='false',
                      uncertain_location='false', voice_heard='false', person_close='false',
                      called_homer='false', yes_no='none')

    def _symbol(self, name):
        if not name:
            return 'none'
        if self.db is None:
            return 'p1'
        try:
            return self.db.symbol(name)
        except ValueError:
            return 'none'      # a name not in the database is no name

    def new_goal(self):
        """A new target: not there, reachability unknown, no reply yet."""
        self.s.update(at_location='false', location_unreachable='false',
                      receiver_unreachable='false', yes_no='none')

    def delivered(self):
        self.s.update(has_message='given', yes_no='none', has_location='false',
                      at_location='false')

    def update(self, out, driving=False):
        s = self.s
        if s['has_message'] == 'given':        # one step, then no message (the cycle)
            s.update(has_message='no', sender_name='none', receiver_name='none')
        # person_close: predict (people stay 0.9, walk up 0.2: the POMDP's W), then the face
        p = self.p_close * P_STAY_WAIT + (1 - self.p_close) * P_APPROACH
        hit = P_FACE_HIT if out.face_visible else 1 - P_FACE_HIT
        miss = P_FACE_FALSE if out.face_visible else 1 - P_FACE_FALSE
        self.p_close = p * hit / (p * hit + (1 - p) * miss)
        s['person_close'] = 'true' if self.p_close > 0.5 else 'false'
        s['voice_heard'] = 'true' if (out.voice or out.answers) else 'false'
        s['called_homer'] = 'true' if out.called else 'false'
        for kind, v in out.answers:
            if kind == 'sender_name':
                s['sender_name'] = self._symbol(v)
            elif kind == 'receiver_name' and s['sender_name'] != 'none':
                s['receiver_name'] = self._symbol(v)
            elif kind == 'message' and v and 'none' not in (s['sender_name'], s['receiver_name']):
                s['has_message'] = 'yes'
            elif kind == 'yes_no' and v in ('yes', 'no'):
                s['yes_no'] = v
                if v == 'no' and s['at_location'] == 'true':
                    # the Manager discards the ruled-out location (ours: the Navigator's
                    # sub-MDP does not see yes_no, and its policy would wait there)
                    s.update(receiver_unreachable='true', has_location='false',
                             at_location='false')
        if out.goal == 'val':
            self.new_goal()
            s['has_location'] = 'true'
        elif out.goal == 'nomore':
            self.new_goal()
            s.update(has_location='false', has_message='no', sender_name='none',
                     receiver_name='none')      # gives up: the task resets
        if out.nav is not None:
            s['at_location'] = 'true' if out.nav.success else 'false'
            if out.nav.reason in UNREACHABLE:
                s['location_unreachable'] = 'true'
        elif driving:
            s['at_location'] = 'false'
        if out.battery is not None:
            if out.battery < self.BATTERY_LOW:
                s['battery_low'] = 'true'
            elif out.battery >= self.BATTERY_OK:
                s['battery_low'] = 'false'
        if out.std_xy is not None:
            s['uncertain_location'] = 'true' if out.std_xy > self.UNCERTAIN_XY else 'false'
        return dict(s)
