"""An in-process mock of the messenger's world and behaviours at 1 Hz (issue 15; ROS-free).

The robot drives straight-line routes at `speed` (× `detour` for the path around walls) in
the office; the people of the database stand at their locations; the sender walks up to the
waiting robot after a seeded number of seconds and answers the page's questions `answer_s`
seconds after each is asked; at a location the person there (the receiver or someone else)
answers the yes/no question. Options per run (seeded): the receiver at their first or second
location; a missing receiver name (the first answer is empty: the robot must re-ask); the
localization degraded `lost_after_s` seconds into a route (the route then never ends until a
localization); the receiver met on the way (`met_after_s` into the first route: they stand
in front of the robot, which cannot pass). Behaviour interfaces as the supervisor's (navigate: start/poll/cancel →
NavResult; localize: start/poll → LocalizeResult), so the executives drive either.
There are no obstacles here: `contacts` is always 0 (only the real simulator measures it).
"""
import math
import random

from sigma_robot.messenger_observations import Outputs
from sigma_robot.supervisor.localize import LocalizeResult
from sigma_robot.supervisor.navigate import NavResult


class MockMessengerWorld(object):
    def __init__(self, db, sender, receiver, seed=0, receiver_at=1, missing_answer=False,
                 lost_after_s=None, lost_route=2, speed=0.3, detour=1.3, answer_s=3,
                 localize_s=5, arrival=None, met_after_s=None, battery=None, abort_routes=()):
        rng = random.Random(seed)
        self.db, self.sender, self.receiver = db, sender, receiver
        self.receiver_at = receiver_at
        self.missing_answer = missing_answer
        self.lost_after_s, self.lost_route = lost_after_s, lost_route
        self.speed, self.detour = speed, detour
        self.answer_s, self.localize_s = answer_s, localize_s
        self.met_after_s = met_after_s   # the receiver walks up S s into the first route
        self.met = False
        self.abort_routes = set(abort_routes)   # route numbers the navigator aborts at once
        self.arrival = arrival if arrival is not None else rng.randint(2, 6)
        self.t = 0
        self.pose = db.home
        self.place = 'home'        # home | (name, i) a person's location i | 'away'
        self.sender_here = False
        self.nav_goal = self.nav_left = self.nav_result = None
        self.routes = self.cancelled = 0
        self.lost = False
        self.loc_left = self.loc_result = None
        self.question, self.q_age, self.asked = None, 0, {}
        self.said = []
        self.delivered = self.wrong_delivery = False
        self.path = [(0,) + tuple(self.pose[:2])]
        self.battery = battery     # messenger_battery.Battery or None (no battery output)
        self._out = Outputs()

    # ------------------------------------------------------------ who is where
    def person_here(self):
        """The person in front of the robot: the sender at home, else whoever stands at the
        location the robot is at (the receiver only at receiver_at)."""
        if self.place == 'home':
            return self.sender if self.sender_here else None
        if self.met:
            return self.receiver
        if self.place == 'away' or self.nav_left is not None:
            return None
        name, i = self.place
        if name == self.receiver:
            return self.receiver if i == self.receiver_at - 1 else 'someone'
        return None

    # ------------------------------------------------------------ behaviours
    def nav_start(self, goal):
        self.nav_goal, self.nav_result = goal, None
        d = math.hypot(goal[0] - self.pose[0], goal[1] - self.pose[1])
        self.nav_left = int(math.ceil(d * self.detour / self.speed))
        self.routes += 1
        self._route_t = 0

    def nav_cancel(self):
        if self.nav_left is not None:
            self.nav_left = None
            self.place = 'away'
            self.cancelled += 1

    def localize_start(self):
        self.loc_left, self.loc_result = self.localize_s, None

    def ask(self, kind):
        """A question on the page: 'sender_name' | 'receiver_name' | 'message' | 'yes_no'."""
        self.question, self.q_age = kind, 0
        self.asked[kind] = self.asked.get(kind, 0) + 1

    def say(self, text):
        self.said.append((self.t, text))

    def give_message(self):
        who = self.person_here()
        if who == self.receiver:
            self.delivered = True
        elif who is not None:
            self.wrong_delivery = True
        self.say('message for %s' % self.receiver)

    def set_place(self, place):
        self.place = place

    # ------------------------------------------------------------ one second
    def tick(self):
        """Advances one second; returns the behaviours' Outputs of that second."""
        self.t += 1
        out = Outputs()
        if self.place == 'home' and not self.sender_here and self.t >= self.arrival \
                and not (self.delivered or self.wrong_delivery):
            self.sender_here = True
        if self.nav_left is not None and self.routes in self.abort_routes:
            self.abort_routes.discard(self.routes)   # a person stands on the stop pose
            self.nav_left = None
            out.nav = self.nav_result = NavResult(False, 'aborted', 'goal in an obstacle', 0)
        if self.nav_left is not None:
            self._route_t += 1
            self.place = 'away'
            if (self.lost_after_s is not None and self.routes == self.lost_route and
                    self._route_t == self.lost_after_s):
                self.lost = True
                self.lost_after_s = None       # once
            if self.met_after_s is not None and self.routes == 1 and \
                    self._route_t == self.met_after_s:
                self.met = True                # the receiver stands in the robot's way
            if not self.lost and not self.met:
                self.nav_left -= 1
                f = 1.0 / max(1, self.nav_left + 1)
                g = self.nav_goal
                self.pose = (self.pose[0] + f * (g[0] - self.pose[0]),
                             self.pose[1] + f * (g[1] - self.pose[1]), g[2])
                if self.nav_left <= 0:
                    self.nav_left = None
                    self.place = self.goal_place(g)
                    out.nav = self.nav_result = NavResult(True, 'reached', '', self._route_t)
        if self.loc_left is not None:
            self.loc_left -= 1
            if self.loc_left <= 0:
                self.loc_left = None
                self.lost = False
                self.loc_result = LocalizeResult(True, 'converged', 0.05, 0.02, self.pose)
        if self.battery is not None:   # charges standing at home
            out.battery = self.battery.update(self.t, self.pose[:2], charging=(
                self.place == 'home' and self.nav_left is None))
        who = self.person_here()
        out.face_visible = who is not None
        out.std_xy = 1.5 if self.lost else 0.1
        if self.question is not None:
            self.q_age += 1
            if self.q_age == self.answer_s and who is not None:
                out.answers = [self.answer(self.question, who)]
                self.question = None
        self.path.append((self.t,) + tuple(round(v, 3) for v in self.pose[:2]))
        return out

    def answer(self, kind, who):
        if kind == 'yes_no':
            return (kind, 'yes' if who == self.receiver else 'no')
        if who != self.sender:
            return (kind, '')
        if kind == 'sender_name':
            return (kind, self.sender)
        if kind == 'receiver_name':
            if self.missing_answer and self.asked[kind] == 1:
                return (kind, '')               # the sender skipped the field
            return (kind, self.receiver)
        return (kind, 'Meeting moved to 3 pm. -- %s' % self.sender)

    def goal_place(self, g):
        for p in self.db.people:
            for i, loc in enumerate(p.locations):
                if math.hypot(loc[0] - g[0], loc[1] - g[1]) < 0.01:
                    return (p.name, i)
        if math.hypot(self.db.home[0] - g[0], self.db.home[1] - g[1]) < 0.01:
            return 'home'
        return 'away'
