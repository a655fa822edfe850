"""The messenger's executives (thesis Ch. 4 POMDP §4.1.2, Ch. 3 MS-MDP; issue 15 items 3–4),
ROS-free: each second they read the behaviours' outputs, update their state and send each
action to its behaviour (a world object with the interface of messenger_mock.MockMessengerWorld:
nav_start/nav_cancel, localize_start, ask, give_message, tick() -> Outputs).

PomdpExecutive: belief over the 1,728 states, Δχ = 1 s step of the multi-step model
(β = step_hazard(k, K_a), running-observation W, L not pre-empted — docs/messenger_models.md),
the ΔX policy's action each second: the same action continues the running behaviour, another
pre-empts it. MsmdpExecutive: the three sub-policies on the MS-MDP state (most likely values,
messenger_observations.MsmdpState), conflicts resolved by the arbiter (msmdp.MessengerMsmdp).
"""
from sigma_robot.factored import step_hazard
from sigma_robot.messenger_observations import MsmdpState, pomdp_observation
from sigma_robot.messenger_people import LocationGenerator
from sigma_robot.messenger_pomdp import MAX_DURATIONS, idle_state

QUESTION = {'ASN': 'sender_name', 'ARN': 'receiver_name', 'AM': 'message', 'C': 'yes_no'}


class _Task(object):
    """What both executives share: the generator, the goal, the counters and the timeline."""

    def __init__(self, world, db):
        self.world, self.db = world, db
        self.gen = LocationGenerator(db)
        self.receiver = self.goal = None
        self.questions, self.timeline, self.gave_up = 0, [], False

    def heard(self, out):
        for kind, v in out.answers:
            if kind == 'receiver_name' and v:
                try:
                    self.gen.start(v)
                    self.receiver = v
                except ValueError:
                    pass                  # not in the database: no receiver yet

    def next_goal(self):
        """GNG / get_new_goal: 'val' with self.goal set, or 'nomore'."""
        if self.receiver is None:
            return None
        self.goal = self.gen.next_goal()
        g = 'val' if self.goal is not None else 'nomore'
        self.gave_up = self.goal is None
        if hasattr(self.world, 'announce_goal'):      # the ROS world: messenger/goal
            self.world.announce_goal(g)
        return g

    def result(self, t):
        w = self.world
        return {'delivered': w.delivered or w.wrong_delivery, 'right_person': w.delivered,
                'contacts': 0, 'sim_time_s': t, 'questions': self.questions,
                'locations_tried': len(self.gen.tried), 'gave_up': self.gave_up}


class PomdpExecutive(_Task):
    def __init__(self, policy, belief, world, db, commit=('L',)):
        _Task.__init__(self, world, db)
        self.policy, self.belief, self.commit = policy, belief, commit
        self.running, self.k = None, 0
        self.impossible = 0       # observations the model calls impossible (belief kept)
        belief.set_state(idle_state())

    def start(self, a, out_goal):
        w = self.world
        if self.running == 'N' and a != 'N':
            w.nav_cancel()
        if a in QUESTION:
            self.questions += 1
            w.ask(QUESTION[a])
        elif a == 'GM':
            w.give_message()
        elif a == 'GNG':
            out_goal.append(self.next_goal())
        elif a == 'N' and self.goal is not None:
            w.nav_start(self.goal)
        elif a == 'L':
            w.localize_start()

    def step(self, t):
        names = self.belief.model.action_names
        if self.running in self.commit and self.k < MAX_DURATIONS[self.running]:
            a = self.running
        else:
            a = names[self.policy.action(self.belief.belief)]
        goal = []
        if a != self.running:
            self.start(a, goal)
            self.k = 1
        else:
            self.k += 1
            if a == 'N' and self.world.nav_left is None and self.goal is not None:
                self.world.nav_start(self.goal)      # continue: ends at once when there
            elif a in ('W', 'GNG') or (a in QUESTION and self.world.question is None and
                                       self.k > MAX_DURATIONS[a]):
                self.start(a, goal)                 # a whole new one-step action
        self.running = a
        if hasattr(self.world, 'set_action'):         # the ROS world: messenger/action
            self.world.set_action(a)
        out = self.world.tick()
        out.goal = goal[0] if goal else None
        if a == 'N' and out.nav is not None:
            self.gen.navigation_ended(out.nav.success)
        self.heard(out)
        z = pomdp_observation(a, out)
        K = MAX_DURATIONS[a]
        try:
            self.belief.update(a, z, beta=step_hazard(min(self.k, K), K),
                               running_observation='W')
        except ValueError:
            self.impossible += 1
            self.belief.update(a, {'fv': z['fv']}, beta=step_hazard(min(self.k, K), K),
                               running_observation='W')
        self.timeline.append({'t': t, 'action': a, 'k': self.k,
                              'obs': dict((v, x) for v, x in z.items() if x not in
                                          ('none', 'false'))})

    def run(self, time_limit=1200):
        t = 0
        for t in range(1, int(time_limit) + 1):
            self.step(t)
            w = self.world
            if w.delivered or w.wrong_delivery or self.gave_up:
                break
        return self.result(t)


class MsmdpExecutive(_Task):
    """Navigator / Dialogue / Gesture policies on the global state; each action to its
    behaviour; `agent` a msmdp.MessengerMsmdp (its arbiter chosen at load)."""
    DLG_FSA = ('sender_name', 'receiver_name', 'message')

    def __init__(self, agent, world, db):
        _Task.__init__(self, world, db)
        self.agent = agent
        self.state = MsmdpState(db)
        self.nav_running = None
        self.route = None          # 'goal' | 'home': where the running route goes
        self.expressions = []

    def ask_next(self):
        s = self.state.s
        kind = ('sender_name' if s['sender_name'] == 'none' else
                'receiver_name' if s['receiver_name'] == 'none' else 'message')
        if self.world.question is None:
            self.questions += 1
            self.world.ask(kind)

    def step(self, t, out_prev):
        s = self.state.update(out_prev, driving=self.nav_running is not None)
        nav, dlg, ges = self.agent.act(s)
        w = self.world
        goal = None
        if nav != 'navigate' and self.nav_running == 'navigate' and w.nav_left is not None:
            w.nav_cancel()
        if nav == 'get_new_goal':
            goal = self.next_goal()
        elif nav == 'navigate' and self.goal is not None and w.nav_left is None and \
                s['at_location'] == 'false':
            w.nav_start(self.goal)
            self.route = 'goal'
        elif nav == 'localize' and w.loc_left is None:
            w.localize_start()
        elif nav == 'go_home' and w.nav_left is None:
            w.nav_start(self.db.home)
            self.route = 'home'
        self.nav_running = nav if nav in ('navigate', 'go_home') and w.nav_left is not None \
            else None
        if dlg == 'ask':
            self.ask_next()
        elif dlg == 'confirm' and w.question is None and s['yes_no'] == 'none':
            self.questions += 1
            w.ask('yes_no')
        elif dlg == 'give_message':
            w.give_message()
            self.state.delivered()
        self.expressions.append(ges)
        if hasattr(w, 'set_action'):
            w.set_action({'localize': 'L', 'get_new_goal': 'GNG'}.get(
                nav, 'N' if self.nav_running else 'W'))
        out = w.tick()
        out.goal = goal
        if out.nav is not None and self.route == 'home':
            out.nav = None         # home (the charger) is no target location
        elif out.nav is not None and self.route == 'goal':
            self.gen.navigation_ended(out.nav.success)
        self.heard(out)
        self.timeline.append({'t': t, 'action': [nav, dlg, ges],
                              'state': dict((k, v) for k, v in s.items()
                                            if v not in ('none', 'false', 'no'))})
        return out

    def run(self, time_limit=1200):
        from sigma_robot.messenger_observations import Outputs
        out, t = Outputs(), 0
        for t in range(1, int(time_limit) + 1):
            out = self.step(t, out)
            w = self.world
            if w.delivered or w.wrong_delivery or self.gave_up:
                break
        return self.result(t)
