"""Stand-ins for the behaviours with the same small interfaces, for testing the policies without
ROS (and for run_task's mocked servers). Each records what was asked of it."""
from sigma_robot.supervisor.dock import DockResult, Procedure
from sigma_robot.supervisor.localize import LocalizeResult
from sigma_robot.supervisor.navigate import NavResult


class FakeClock(object):
    def __init__(self, t=0.0):
        self.t = t

    def __call__(self):
        return self.t


class FakeNavigate(object):
    """Each goal takes `steps` polls, then ends with the next scripted outcome ('reached' when
    the script is exhausted); a reached goal moves `pose` there."""

    def __init__(self, outcomes=(), steps=2, pose=(0.0, 0.0, 0.0)):
        self.outcomes = list(outcomes)
        self.steps = steps
        self.pose = tuple(pose)
        self.goals, self.cancelled, self.cleared = [], 0, 0
        self.goal, self.result, self._left = None, None, 0

    def clear_costmaps(self):
        self.cleared += 1
        return True

    @property
    def active(self):
        return self.goal is not None and self.result is None

    def start(self, x, y, yaw, timeout=120.0):
        self.goal, self.result, self._left = (x, y, yaw), None, self.steps
        self.goals.append(self.goal)

    def poll(self):
        if self.result is None and self.goal is not None:
            self._left -= 1
            if self._left <= 0:
                reason = self.outcomes.pop(0) if self.outcomes else 'reached'
                if reason == 'reached':
                    self.pose = self.goal
                self.result = NavResult(reason == 'reached', reason, '', 0.0)
        return self.result

    def cancel(self):
        if self.active:
            self.cancelled += 1
            self.result = NavResult(False, 'preempted', '', 0.0)


class FakeLocalize(object):
    """Localizations take `steps` polls and succeed unless the script says False; pose() is the
    navigator's pose plus `offset` (the estimate's error)."""

    def __init__(self, nav, outcomes=(), steps=2, offset=(0.0, 0.0, 0.0)):
        self.nav, self.outcomes, self.steps, self.offset = nav, list(outcomes), steps, offset
        self.calls = 0
        self.result, self._left = None, 0

    def start(self, timeout=30.0):
        self.calls += 1
        self.result, self._left = None, self.steps

    def poll(self):
        if self.result is None:
            self._left -= 1
            if self._left <= 0:
                ok = self.outcomes.pop(0) if self.outcomes else True
                self.result = LocalizeResult(ok, 'converged' if ok else 'timeout',
                                             0.05 if ok else 1.0, 0.02 if ok else 1.0, self.pose())
        return self.result

    def pose(self):
        p = self.nav.pose
        return (p[0] + self.offset[0], p[1] + self.offset[1], p[2] + self.offset[2])

    def uncertainty(self):
        return (0.05, 0.02)


class FakeLook(object):
    def __init__(self):
        self.modes = []

    def mode(self, name):
        self.modes.append(name)

    def set(self, tilt):
        self.modes.append(tilt)


class FakePeople(object):
    def __init__(self, clusters=()):
        self.c = list(clusters)

    def clusters(self):
        return list(self.c)

    def people_map(self):
        return None


class FakeSpeech(object):
    """say() is immediate; `said` lists (text, expression)."""

    def __init__(self):
        self.said = []

    def say(self, text, expression='talking'):
        self.said.append((text, expression))

    def busy(self):
        return False


class FakeFace(object):
    def __init__(self):
        self.expressions = []

    def show(self, expression):
        self.expressions.append(expression)


class FakeDock(object):
    """A Dock whose procedure takes `steps` steps and returns the scripted results in turn."""

    def __init__(self, results=(), steps=2, nav=None, base=(0.0, 0.0, 0.0)):
        self.results, self.steps, self.nav, self.base = list(results), steps, nav, base
        self.runs = 0

    def procedure(self):
        self.runs += 1
        return Procedure(self._run())

    def _run(self):
        for _ in range(self.steps):
            yield 'final'
        ok = self.results.pop(0) if self.results else True
        if ok and self.nav is not None:
            self.nav.pose = self.base
        return DockResult(ok, 'docked' if ok else 'final_failed', 0.02, 1.0, ['final'])


class FakeScreen(object):
    """The Screen's interface without a web server; press() queues an answer."""

    def __init__(self):
        self.state, self.questions, self._answers = {}, [], []

    def update(self, **fields):
        self.state.update(fields)

    def ask(self, qid, text, kind='yes_no'):
        self.questions.append((qid, text, kind))
        self.state['question'] = {'id': qid, 'text': text, 'kind': kind}

    def clear_question(self):
        self.state['question'] = None

    def press(self, answer):
        self._answers.append(dict(answer))

    def answers(self):
        out, self._answers = self._answers, []
        return out
