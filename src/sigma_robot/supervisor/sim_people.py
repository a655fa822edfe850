"""Simulated people who interact with the robot (simulator only; ROS-free core of
sim_people_node). Seeded and scripted: when the robot faces a person at conversation distance and
its screen shows a question, that person answers after a reaction delay as people would - mostly
yes, sometimes no, sometimes not at all, sometimes a wrong name - and takes food after a yes.
Now and then someone near the robot helps themselves while it is not serving (provocation), and
(step_in_rate > 0) a standing person near the driving robot steps in front of it: walks to a
point step_in_distance ahead of it, stands step_in_wait s, walks back (the simulator's
/sim/walk_person; at most one at a time, step_in_cooldown s apart).

    people = SimPeople(seed)
    for kind, value in people.step(now, robot_pose, person_positions, question, serving):
        kind 'answer' -> value = {'id', 'kind', 'value'} (press it on the screen)
        kind 'take'   -> value = amount of food taken (tray share)
        kind 'step_in' -> value = {'index', 'goals' (candidate points, best first), 'speed',
                          'wait'}; report the outcome with people.step_in_result(ok, walker)
"""
import math
import random

NAMES = ['Alice', 'Bob', 'Carmen', 'Deepak', 'Elena', 'Farid', 'Grace', 'Hiro', 'Ines', 'Jamal',
         'Kofi', 'Lena', 'Marta', 'Nils', 'Olga', 'Pavel']
MESSAGES = ['The meeting moved to three.', 'Lunch is ready.', 'Please call me back.']


class SimPeople(object):
    def __init__(self, seed=0, talk_distance=2.0, facing_deg=35.0, p_yes=0.75, p_missing=0.15,
                 p_wrong=0.1, p_take=0.9, take_amount=0.1, reaction=(1.0, 3.0),
                 steal_rate=0.01, step_in_rate=0.0, step_in_range=3.0, step_in_distance=1.0,
                 step_in_wait=6.0, step_in_speed=0.8, step_in_cooldown=60.0, standing=None):
        self.rng = random.Random(seed)
        self.talk_distance, self.facing = talk_distance, math.radians(facing_deg)
        self.p_yes, self.p_missing, self.p_wrong, self.p_take = p_yes, p_missing, p_wrong, p_take
        self.take_amount, self.reaction, self.steal_rate = take_amount, reaction, steal_rate
        self._handled = set()        # question ids someone already reacted to
        self._pending = []           # (time, action, value)
        self._last = None
        self.log = []
        # Stepping in front (own generator: the answers' draws stay the same whatever the rate).
        self.step_in = dict(rate=step_in_rate, range=step_in_range, distance=step_in_distance,
                            wait=step_in_wait, speed=step_in_speed, cooldown=step_in_cooldown)
        self.rng_step_in = random.Random(seed * 7919 + 17)
        self.standing = None if standing is None else set(standing)   # None: not known
        self.movers = set()            # people seen moving on their own (scripted walkers)
        self.walk = None               # the step-in under way: {'index', 'start', 'home', ...}
        self._last_step_in = -1e9
        self._last_robot = self._last_people = None
        self.robot_speed = 0.0

    def facing_person(self, robot, people):
        """Index of the nearest person within talk_distance and +-facing of the robot's heading."""
        best = None
        for i, (x, y) in enumerate(people):
            d = math.hypot(x - robot[0], y - robot[1])
            a = math.atan2(y - robot[1], x - robot[0]) - robot[2]
            a = (a + math.pi) % (2 * math.pi) - math.pi
            if d <= self.talk_distance and abs(a) <= self.facing and (best is None or d < best[0]):
                best = (d, i)
        return None if best is None else best[1]

    def step(self, now, robot, people, question, serving=False):
        out = []
        dt = 0.0 if self._last is None else max(0.0, now - self._last)
        self._last = now
        who = self.facing_person(robot, people) if robot is not None else None
        if question and who is not None and question['id'] not in self._handled:
            self._handled.add(question['id'])
            self._script(now, who, question)
        # provocation: someone nearby grabs food while the robot drives
        if not serving and robot is not None and self.rng.random() < self.steal_rate * dt:
            near = [p for p in people if math.hypot(p[0] - robot[0], p[1] - robot[1]) < 2.0]
            if near:
                self._pending.append((now + 0.5, 'take', self.take_amount))
                self.log.append((now, 'steal', None))
        out += self._step_in(now, dt, robot, people, serving)
        due = [p for p in self._pending if p[0] <= now]
        self._pending = [p for p in self._pending if p[0] > now]
        for _, kind, value in sorted(due, key=lambda p: p[0]):
            out.append((kind, value))
        return out

    def _script(self, now, who, q):
        t = now + self.rng.uniform(*self.reaction)
        r = self.rng.random()
        if r < self.p_missing:
            self.log.append((now, 'ignore', q['id']))
            return
        if q['kind'] == 'yes_no':
            value = 'yes' if self.rng.random() < self.p_yes else 'no'
        elif q['kind'] == 'name':
            value = NAMES[who % len(NAMES)]
            if self.rng.random() < self.p_wrong:
                value = self.rng.choice([n for n in NAMES if n != value])
        else:
            value = self.rng.choice(MESSAGES)
        self._pending.append((t, 'answer', {'id': q['id'], 'kind': q['kind'], 'value': value}))
        self.log.append((now, 'answer', value))
        if q['kind'] == 'yes_no' and value == 'yes' and self.rng.random() < self.p_take:
            self._pending.append((t + self.rng.uniform(1.0, 2.5), 'take', self.take_amount))

    def step_in_candidates(self, robot):
        """Points to step in at, best first: step_in_distance ahead of the robot on its heading,
        then nearby ones (the simulator refuses points inside walls or boxes)."""
        d0, out = self.step_in['distance'], []
        for dd in (0.0, 0.2, -0.2, 0.4):
            for lat in (0.0, 0.3, -0.3, 0.6, -0.6):
                d = d0 + dd
                out.append((math.hypot(dd, lat),
                            (robot[0] + d * math.cos(robot[2]) - lat * math.sin(robot[2]),
                             robot[1] + d * math.sin(robot[2]) + lat * math.cos(robot[2]))))
        return [p for _, p in sorted(out, key=lambda c: c[0])]

    def step_in_person(self, robot, people):
        """Index of the nearest standing person within step_in_range of the robot and not behind
        it (within +-90 deg of its heading), or None."""
        best = None
        for i, (x, y) in enumerate(people):
            if i in self.movers or (self.standing is not None and i not in self.standing):
                continue
            dx, dy = x - robot[0], y - robot[1]
            d = math.hypot(dx, dy)
            ahead = dx * math.cos(robot[2]) + dy * math.sin(robot[2])
            if d <= self.step_in['range'] and ahead > 0 and (best is None or d < best[0]):
                best = (d, i)
        return None if best is None else best[1]

    def step_in_result(self, ok, walker=False):
        """The simulator's answer to the last 'step_in': not ok ends it (walker: that person
        has a scripted path and is never chosen again)."""
        if self.walk is None:
            return
        if walker:
            self.movers.add(self.walk['index'])
        if not ok:
            self.log.append((self.walk['start'], 'step_in_refused', self.walk['index']))
            self.walk = None

    def _step_in(self, now, dt, robot, people, serving):
        people = list(people)
        if robot is not None and self._last_robot is not None and dt > 0:
            self.robot_speed = math.hypot(robot[0] - self._last_robot[0],
                                          robot[1] - self._last_robot[1]) / dt
        # People who move on their own are scripted walkers (not the one we sent walking).
        if self._last_people is not None and len(self._last_people) == len(people) and dt > 0:
            for i, (p, q) in enumerate(zip(people, self._last_people)):
                if (self.walk is None or self.walk['index'] != i) and \
                        math.hypot(p[0] - q[0], p[1] - q[1]) > 0.02:
                    self.movers.add(i)
        self._last_robot, self._last_people = robot, people
        w = self.walk
        if w is not None:   # under way until it is back home (or long overdue)
            i = w['index']
            home = i < len(people) and math.hypot(people[i][0] - w['home'][0],
                                                  people[i][1] - w['home'][1]) < 0.01
            overdue = now >= w['start'] + 3 * w['duration'] + 30
            if (now >= w['start'] + w['duration'] and home) or overdue:
                self.walk = None
            return []
        r = self.step_in
        if r['rate'] <= 0 or serving or robot is None or self.robot_speed < 0.05 or \
                now - self._last_step_in < r['cooldown']:
            return []
        who = self.step_in_person(robot, people)
        if who is None or self.rng_step_in.random() >= r['rate'] * dt:
            return []
        goals = self.step_in_candidates(robot)
        d = math.hypot(goals[0][0] - people[who][0], goals[0][1] - people[who][1])
        self.walk = {'index': who, 'start': now, 'home': people[who],
                     'duration': 2 * d / r['speed'] + r['wait']}
        self._last_step_in = now
        self.log.append((now, 'step_in', who))
        return [('step_in', {'index': who, 'goals': goals, 'speed': r['speed'], 'wait': r['wait']})]
