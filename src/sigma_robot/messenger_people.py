"""HOMER's people database and location generator (thesis §4.2; issue 15 item 1).

Each known person has a name, an appearance (what the simulator draws and the face detector's
colour cue) and two searchable locations in `map`, as HOMER's hand-entered table
(worlds/office_people.yaml). The generator answers "get next goal" (the POMDP's GNG, the
Navigator's get_new_goal) with the person's next untried location, or None ("no more").
Sightings (a recognised face at a map position) update a static map of likely places: a grid
of counts per person; a location with more sightings near it is tried first.

    db = PeopleDatabase.load('worlds/office_people.yaml')
    gen = LocationGenerator(db)
    gen.start('alice'); gen.next_goal()   # -> (x, y, yaw_rad) or None
"""
import math

import yaml


class PeopleError(ValueError):
    pass


def _pose(path, where, v):
    if not isinstance(v, (list, tuple)) or len(v) != 3 or not all(
            isinstance(c, (int, float)) for c in v):
        raise PeopleError('%s: %s must be [x, y, yaw_deg], got %r' % (path, where, v))
    return (float(v[0]), float(v[1]), math.radians(float(v[2])))


class Person(object):
    def __init__(self, name, appearance, locations):
        self.name, self.appearance, self.locations = name, appearance, locations


class PeopleDatabase(object):
    def __init__(self, people, home, path='<memory>'):
        self.people = people          # [Person], in file order
        self.home = home
        self.path = path
        self.by_name = dict((p.name, p) for p in people)

    @classmethod
    def load(cls, path):
        try:
            with open(path) as f:
                d = yaml.safe_load(f)
        except (OSError, yaml.YAMLError) as e:
            raise PeopleError('%s: cannot read the people database: %s' % (path, e))
        if not isinstance(d, dict) or not isinstance(d.get('people'), list) or not d['people']:
            raise PeopleError('%s: needs a non-empty list `people`' % path)
        home = _pose(path, 'home', d.get('home'))
        people, seen = [], set()
        for i, p in enumerate(d['people']):
            if not isinstance(p, dict) or not isinstance(p.get('name'), str) or not p['name']:
                raise PeopleError('%s: people[%d] needs a `name`' % (path, i))
            if p['name'] in seen:
                raise PeopleError('%s: people[%d]: name %r repeated' % (path, i, p['name']))
            seen.add(p['name'])
            locs = p.get('locations')
            if not isinstance(locs, list) or len(locs) != 2:
                raise PeopleError('%s: %s needs exactly two `locations`, got %r'
                                  % (path, p['name'], locs))
            people.append(Person(p['name'], dict(p.get('appearance') or {}),
                                 [_pose(path, '%s.locations[%d]' % (p['name'], j), v)
                                  for j, v in enumerate(locs)]))
        return cls(people, home, path)

    def names(self):
        return [p.name for p in self.people]

    def symbol(self, name):
        """The MS-MDP's name value (p1..p4 in file order; 'none' for None)."""
        if name is None:
            return 'none'
        return 'p%d' % (self.names().index(self.person(name).name) + 1)

    def person(self, name):
        if name not in self.by_name:
            raise PeopleError('%s: unknown person %r (known: %s)'
                              % (self.path, name, ', '.join(self.names())))
        return self.by_name[name]


class LikelyPlaces(object):
    """Static map of likely places: per person, sighting counts on a grid (cell [m])."""

    def __init__(self, cell=1.0):
        self.cell = cell
        self.counts = {}    # name -> {(i, j): n}

    def _key(self, x, y):
        return (int(math.floor(x / self.cell)), int(math.floor(y / self.cell)))

    def sighting(self, name, x, y):
        c = self.counts.setdefault(name, {})
        k = self._key(x, y)
        c[k] = c.get(k, 0) + 1

    def near(self, name, x, y, radius=1.5):
        """Sightings of name within radius of (x, y) (cell centres)."""
        n = 0
        for (i, j), v in self.counts.get(name, {}).items():
            cx, cy = (i + 0.5) * self.cell, (j + 0.5) * self.cell
            if math.hypot(cx - x, cy - y) <= radius:
                n += v
        return n

    def most_likely(self, name):
        """Centre of the cell with the most sightings, or None."""
        c = self.counts.get(name)
        if not c:
            return None
        (i, j), _ = max(sorted(c.items()), key=lambda kv: kv[1])
        return ((i + 0.5) * self.cell, (j + 0.5) * self.cell)


class LocationGenerator(object):
    """get next goal: the person's untried locations, most-sighted first (ties: table order);
    then each location the robot was sent to but never reached (the navigation aborted or was
    cancelled: a person standing on the stop pose, a blocked corridor), up to `attempts`
    navigations per location. "No more" only when every location was reached or was sent
    `attempts` times."""

    def __init__(self, db, places=None, attempts=2):
        if attempts < 1:
            raise PeopleError('LocationGenerator: attempts must be >= 1 (got %r)' % attempts)
        self.db = db
        self.places = places or LikelyPlaces()
        self.attempts = attempts
        self.name, self.tried, self.sent, self.reached, self.last = None, [], {}, set(), None

    def start(self, name):
        self.db.person(name)
        self.name, self.tried, self.sent, self.reached, self.last = name, [], {}, set(), None

    def order(self, name):
        locs = self.db.person(name).locations
        return sorted(range(len(locs)),
                      key=lambda i: -self.places.near(name, locs[i][0], locs[i][1]))

    def next_goal(self):
        """The next location (x, y, yaw), or None when there is no more."""
        if self.name is None:
            raise PeopleError('LocationGenerator.next_goal: no receiver (call start(name))')
        order = self.order(self.name)
        retry = [i for i in order if i in self.sent and i not in self.reached and
                 self.sent[i] < self.attempts]
        for i in [i for i in order if i not in self.sent] + retry:
            if i not in self.tried:
                self.tried.append(i)
            self.sent[i] = self.sent.get(i, 0) + 1
            self.last = i
            return self.db.person(self.name).locations[i]
        return None

    def navigation_ended(self, success):
        """The navigation to the last location given ended: reached (done) or not (retried)."""
        if success and self.last is not None:
            self.reached.add(self.last)

    def sighting(self, name, x, y):
        self.places.sighting(name, x, y)
