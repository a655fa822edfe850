"""The messenger's run in the real simulator (issue 15), ROS-free parts.

* `run_world(db, scenario)`: the run's world file, the office (worlds/office.yaml) plus the
  people of the database as the simulator's people: the sender walks up to HOMER's home
  (a scripted walker: from 3 m away, starting `arrival` s into the run, once) and stays there;
  the receiver stands facing the robot's stop pose of their location `receiver_at`; when the
  receiver is at their second location somebody else stands at the first (who answers "no").
  The robot starts at home (`start` = the database's home).
* `Answerer`: the simulated people's scripted answers on the page (the sender's names and
  message, with the receiver's name left empty at the first ask when `missing_answer`; "yes"
  from the receiver, "no" from anyone else), after a seeded 1-3 s reaction, only from the
  person the robot faces at conversation distance (supervisor.sim_people.SimPeople's rule).
* `facing(robot, people)`: who the robot faces (index or None), used for answers and to judge
  a delivery by ground truth.
"""
import math
import os
import random

import yaml

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STAND_OFF = 1.4            # [m] person in front of the robot's stop pose (face in view)
SHIRT_HUE = {'red': 0, 'blue': 220, 'green': 120, 'yellow': 55, 'grey': 0}
TALK_DISTANCE, FACING_DEG = 2.0, 35.0


def read_pgm(path):
    """(width, height, rows of bytes) of a binary PGM (P5, maxval < 256)."""
    with open(path, 'rb') as f:
        data = f.read()
    fields, i = [], 0
    while len(fields) < 4:
        while data[i:i + 1].isspace():
            i += 1
        if data[i:i + 1] == b'#':
            while data[i:i + 1] not in (b'\n', b''):
                i += 1
            continue
        j = i
        while not data[j:j + 1].isspace():
            j += 1
        fields.append(data[i:j])
        i = j
    if fields[0] != b'P5':
        raise ValueError('%s: not a binary PGM (P5)' % path)
    w, h = int(fields[1]), int(fields[2])
    pix = data[i + 1:i + 1 + w * h]
    if len(pix) != w * h:
        raise ValueError('%s: %d pixel bytes, expected %d' % (path, len(pix), w * h))
    return w, h, [pix[r * w:(r + 1) * w] for r in range(h)]


class Grid(object):
    """The world's true occupancy grid (worlds/NAME_grid.yaml, map_server format)."""

    def __init__(self, yaml_path):
        with open(yaml_path) as f:
            meta = yaml.safe_load(f)
        self.res = float(meta['resolution'])
        self.origin = meta['origin'][:2]
        self.w, self.h, self.rows = read_pgm(os.path.join(os.path.dirname(yaml_path),
                                                          meta['image']))

    def extent(self):
        """[x0, x1, y0, y1] in map."""
        x0, y0 = self.origin
        return [x0, x0 + self.w * self.res, y0, y0 + self.h * self.res]

    def free(self, x, y, radius=0.0):
        r = int(math.ceil(radius / self.res))
        cx = int((x - self.origin[0]) / self.res)
        cy = int((y - self.origin[1]) / self.res)
        for dy in range(-r, r + 1):
            for dx in range(-r, r + 1):
                u, v = cx + dx, cy + dy
                if not (0 <= u < self.w and 0 <= v < self.h):
                    return False
                if self.rows[self.h - 1 - v][u] < 128:     # dark = occupied (negate 0)
                    return False
        return True


def in_front(pose, d):
    """The point d [m] ahead of pose (x, y, yaw [rad])."""
    return (pose[0] + d * math.cos(pose[2]), pose[1] + d * math.sin(pose[2]))


def person_entry(appearance, at=None, path=None, yaw=0.0, start_time=None):
    yaw = (yaw + 180.0) % 360.0 - 180.0
    e = {'height': float(appearance.get('height', 1.7)), 'clothing': [
        SHIRT_HUE.get(appearance.get('shirt'), 0), 0.8 if appearance.get('shirt') else 0.0]}
    if appearance.get('body'):
        e['body'] = appearance['body']
    if at is not None:
        e.update(at=[round(at[0], 3), round(at[1], 3)], yaw=round(yaw, 1))
    else:
        e.update(path=[[round(p[0], 3), round(p[1], 3)] for p in path], speed=0.6,
                 start_time=float(start_time), once=True)
    return e


def run_world(db, sender, receiver, receiver_at=1, arrival=4.0, world='office', out=None):
    """(world dict, roles): the run's world and, per simulator person index, the role
    ('sender' | 'receiver' | 'someone' | 'walker' for the world's own people)."""
    base = os.path.join(REPO, 'worlds', world + '.yaml')
    with open(base) as f:
        w = yaml.load(f, Loader=getattr(yaml, 'CSafeLoader', yaml.SafeLoader))
    grid = Grid(os.path.join(REPO, 'worlds', world + '_grid.yaml'))
    people = list(w.get('people', []))
    roles = ['walker'] * len(people)
    for p in people:                       # textures relative to the world file's folder
        if 'body' in p and not os.path.isabs(p['body']):
            p['body'] = os.path.join(REPO, 'worlds', p['body'])

    def stand(pose):
        for d in (STAND_OFF, 1.2, 1.0):
            xy = in_front(pose, d)
            if grid.free(xy[0], xy[1], 0.3):
                return xy
        raise ValueError('messenger_sim: no free place in front of %s in %s_grid' % (pose, world))

    def app(name):
        a = dict(db.person(name).appearance)
        if a.get('body') and not os.path.isabs(a['body']):
            a['body'] = os.path.join(REPO, 'worlds', a['body'])
        return a
    home = db.home
    s_at = stand(home)
    approach = (home[0], home[1], home[2])
    far = [d for d in (4.4, 4.0, 3.5, 3.0, 2.5) if grid.free(*in_front(approach, d), radius=0.3)]
    s_from = in_front(approach, far[0] if far else STAND_OFF + 0.5)
    people.append(person_entry(app(sender), path=[s_from, s_at], start_time=arrival))
    roles.append('sender')
    loc = db.person(receiver).locations
    r_pose = loc[receiver_at - 1]
    people.append(person_entry(app(receiver), at=stand(r_pose),
                               yaw=math.degrees(r_pose[2]) + 180.0))
    roles.append('receiver')
    if receiver_at == 2:
        other = [n for n in db.names() if n not in (sender, receiver)][0]
        o_pose = loc[0]
        people.append(person_entry(app(other), at=stand(o_pose),
                                   yaw=math.degrees(o_pose[2]) + 180.0))
        roles.append('someone')
    w['people'] = people
    w['start'] = [home[0], home[1], round(math.degrees(home[2]), 3)]
    w['name'] = '%s_messenger' % world
    for key in ('floor', 'ceiling', 'wall_defaults'):
        if isinstance(w.get(key), dict) and 'texture' in w[key]:
            w[key]['texture'] = os.path.join(REPO, 'worlds', w[key]['texture'])
    for lst in ('walls', 'boxes', 'posters'):
        for item in w.get(lst, []) or []:
            if 'texture' in item and not os.path.isabs(item['texture']):
                item['texture'] = os.path.join(REPO, 'worlds', item['texture'])
    if out:
        with open(out, 'w') as f:
            yaml.dump(w, f, Dumper=getattr(yaml, 'CSafeDumper', yaml.SafeDumper),
                      default_flow_style=None, sort_keys=False)
    return w, roles


def facing(robot, people, talk_distance=TALK_DISTANCE, facing_deg=FACING_DEG):
    """Index of the nearest person within talk_distance and +-facing_deg of the robot's
    heading (robot (x, y, yaw)), or None."""
    best = None
    for i, (x, y) in enumerate(people):
        d = math.hypot(x - robot[0], y - robot[1])
        a = math.atan2(y - robot[1], x - robot[0]) - robot[2]
        a = (a + math.pi) % (2 * math.pi) - math.pi
        if d <= talk_distance and abs(a) <= math.radians(facing_deg) and \
                (best is None or d < best[0]):
            best = (d, i)
    return None if best is None else best[1]


class Answerer(object):
    """The simulated people's answers on the page, scripted per role."""

    def __init__(self, sender, receiver, roles, missing_answer=False, seed=0,
                 reaction=(1.0, 3.0)):
        self.sender, self.receiver, self.roles = sender, receiver, roles
        self.missing_answer = missing_answer
        self.rng = random.Random(seed)
        self.reaction = reaction
        self.handled, self.pending, self.asked = set(), [], {}
        self.log = []

    def value(self, role, kind, qid):
        if kind == 'yes_no':
            return 'yes' if role == 'receiver' else 'no'
        if role != 'sender':
            return ''
        if kind == 'message':
            return 'Meeting moved to 3 pm. -- %s' % self.sender
        if 'receiver' in qid:
            n = self.asked['receiver'] = self.asked.get('receiver', 0) + 1
            return '' if (self.missing_answer and n == 1) else self.receiver
        return self.sender

    def step(self, now, robot, people, question):
        """Answers ({'id', 'kind', 'value'}) due at `now` (sim s); question: the page's
        {'id', 'kind', 'text'} or None."""
        who = facing(robot, people) if robot is not None else None
        if question and who is not None and who < len(self.roles) and \
                question['id'] not in self.handled:
            self.handled.add(question['id'])
            role = self.roles[who]
            v = self.value(role, question['kind'], question['id'])
            self.pending.append((now + self.rng.uniform(*self.reaction),
                                 {'id': question['id'], 'kind': question['kind'], 'value': v}))
            self.log.append((round(now, 2), role, question['id'], v))
        due = [a for t, a in self.pending if t <= now]
        self.pending = [(t, a) for t, a in self.pending if t > now]
        return due
