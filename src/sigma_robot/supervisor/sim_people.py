"""Simulated people who interact with the robot (simulator only; ROS-free core of
sim_people_node). Seeded and scripted: when the robot faces a person at conversation distance and
its screen shows a question, that person answers after a reaction delay as people would - mostly
yes, sometimes no, sometimes not at all, sometimes a wrong name - and takes food after a yes.
Now and then someone near the robot helps themselves while it is not serving (provocation).

    people = SimPeople(seed)
    for kind, value in people.step(now, robot_pose, person_positions, question, serving):
        kind 'answer' -> value = {'id', 'kind', 'value'} (press it on the screen)
        kind 'take'   -> value = amount of food taken (tray share)
"""
import math
import random

NAMES = ['Alice', 'Bob', 'Carmen', 'Deepak', 'Elena', 'Farid', 'Grace', 'Hiro', 'Ines', 'Jamal',
         'Kofi', 'Lena', 'Marta', 'Nils', 'Olga', 'Pavel']
MESSAGES = ['The meeting moved to three.', 'Lunch is ready.', 'Please call me back.']


class SimPeople(object):
    def __init__(self, seed=0, talk_distance=2.0, facing_deg=35.0, p_yes=0.75, p_missing=0.15,
                 p_wrong=0.1, p_take=0.9, take_amount=0.1, reaction=(1.0, 3.0),
                 steal_rate=0.01):
        self.rng = random.Random(seed)
        self.talk_distance, self.facing = talk_distance, math.radians(facing_deg)
        self.p_yes, self.p_missing, self.p_wrong, self.p_take = p_yes, p_missing, p_wrong, p_take
        self.take_amount, self.reaction, self.steal_rate = take_amount, reaction, steal_rate
        self._handled = set()        # question ids someone already reacted to
        self._pending = []           # (time, action, value)
        self._last = None
        self.log = []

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
