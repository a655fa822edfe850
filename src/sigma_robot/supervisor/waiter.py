"""José the waiter's supervisor policy (thesis §2.4): the FSA of waiter_fsa.TABLE driven by the
behaviours' small interfaces and the desirability goal planner. ROS-free: waiter_node feeds it
the real behaviours, the tests feed it fakes. Call tick(now) at a few Hz.

Behaviours it uses: nav (start/poll/cancel), dock (procedure()), tray (known/has_food/taken),
people (clusters()), speech (say(text, expression)), face (show(expression)), look (mode(name),
optional), screen (update/ask/clear_question/answers, optional), pose() -> (x, y, yaw) | None.
people may also have persons() (one point per person, None when unknown): where people walked
is then remembered from those (walkways()), else from the clusters."""
import logging
import math

from transitions import Machine

logging.getLogger("transitions").setLevel(logging.WARNING)

from sigma_robot.supervisor import waiter_fsa
from sigma_robot.supervisor.walkways import via_point
from sigma_robot.supervisor.waiter_fsa import UTTERANCES

DEFAULTS = dict(
    scan_time=3.0,          # [s] look around for people at the base before the first plan
    serve_pause=6.0,        # [s] the "brief pause" in Serving before checking the tray
    take_time=8.0,          # [s] extra wait after a "yes" for the person to take food
    replan_period=2.0,      # [s] re-run the goal planner this often while driving
    replan_distance=1.0,    # [m] a new target this far from the current one...
    replan_margin=0.05,     # ...and this much more desirable replaces it
    nav_timeout=120.0,      # [s] per goal, plus nav_time_per_m per metre to it (straight line):
    nav_time_per_m=20.0,    # the navigator drives 9-15 s/m at the thesis' speeds (docs/navigation.md)
    refill_timeout=10.0,    # [s] at the base without food after a trip -> No-more-food
    max_trips=0,            # trips after which Start -> Done (0 = keep serving)
    serve_distance=1.5,     # [m] stand-off from the group's centre (conversation distance)
    steal_cooldown=10.0,    # [s] between two "Stop stealing food!"
    retry_after=60.0,       # [s] a target whose trip failed counts as visited (C_h) this long,
    max_failures=3,         # then it is tried again from another serving pose, until it has
                            # failed max_failures times (then it stays in the history)
    avoid_radius=0.5,       # [m] serving poses this close to a failed goal are not used again
    walk_memory=60.0,       # [s] where people were seen this long ago and are no longer: their
    walk_sample=0.5,        # (sampled every walk_sample s, on walk_cell [m] cells) walking
    walk_cell=0.1,          # lines, kept walk_clearance [m] away from by serving poses
    walk_clearance=0.9,     # (robot radius + a person + a step)
    still_radius=0.3,       # [m] a cell this close to a person now is not left
    via_radius=0.8,         # [m] a way to a goal that crosses a walkway goes around it at this
    via_max_detour=8.0,     # clearance through via points, when that is at most this longer [m]
    max_vias=3,             # via points per goal
)


class Waiter(object):
    def __init__(self, nav, dock, tray, people, speech, face, planner, pose, look=None,
                 screen=None, params=None, resume=None, log=None):
        self.nav, self.dock, self.tray, self.people = nav, dock, tray, people
        self.speech, self.face, self.look, self.screen = speech, face, look, screen
        self.planner, self.pose_fn = planner, pose
        self.p = dict(DEFAULTS, **(params or {}))
        self.log_fn = log
        self.now = 0.0
        self.history = []          # stopping places (x, y) for C_h, oldest first
        self.served = []           # (t, x, y) where food was offered
        self.failed = []           # (t, x, y, reason) goals the navigator did not reach
        self._failed_targets = []  # (t, x, y) the planner's targets of those goals
        self.trips = 0
        self.target = None         # (x, y) the planner's target; goal = its serving pose
        self.goal = None
        self._via, self._vias = None, 0   # the via point being driven to, and how many so far
        self.timeline = []
        self.dock_results = []
        self._entered_at = 0.0
        self._last_plan = -1e9
        self._last_steal = -1e9
        self._serve_until = 0.0
        self._question = None
        self._proc = None
        self._pending_entry = True
        self._planned = None
        self._taken = 0
        self.serving_people = False
        self._visited = {}         # walk_cell cell -> when a person was last on it
        self._left = set()         # visited cells that were then left: walkways
        self._last_seen = -1e9
        initial = 'start'
        if resume:
            initial = resume.get('state', 'start')
            self.history = [tuple(h) for h in resume.get('history', [])]
            self.served = [tuple(s) for s in resume.get('served', [])]
            self.trips = int(resume.get('trips', 0))
        self.machine = Machine(model=self, states=waiter_fsa.STATES,
                               transitions=waiter_fsa.transitions_list(), initial=initial,
                               auto_transitions=False, after_state_change='_entered')

    # ---------------------------------------------------------------- bookkeeping
    def snapshot(self):
        """What a restarted supervisor needs to resume (saved by waiter_node)."""
        return {'state': self.state, 'history': self.history, 'served': self.served,
                'trips': self.trips}

    def event(self, kind, **data):
        e = dict(t=round(self.now, 3), kind=kind, state=self.state, **data)
        self.timeline.append(e)
        if self.log_fn is not None:
            self.log_fn(e)

    def say(self, key, expression='neutral'):
        text = UTTERANCES[key]
        self.speech.say(text, expression)
        self.event('say', text=text, expression=expression)
        if self.screen is not None:
            self.screen.update(utterance=text, expression=expression)

    def show(self, expression):
        self.face.show(expression)
        if self.screen is not None:
            self.screen.update(expression=expression)

    def _mode(self, name):
        if self.look is not None:
            self.look.mode(name)

    def _entered(self):
        self.event('state', to=self.state)
        self._entered_at = self.now
        if self.screen is not None:
            self.screen.update(robot_state=self.state)
        getattr(self, '_enter_' + self.state)()

    # ---------------------------------------------------------------- planning
    def plan(self):
        """(target, serving pose, D, people there?) from the goal planner, or None (no pose yet or
        nothing reachable). A target with no free serving pose around it is skipped (it joins
        the history for this plan) and the next best is tried, up to 5 times."""
        robot = self.pose_fn()
        if robot is None:
            return None
        clusters = self.people.clusters()
        history = list(self.history) + self._recently_failed()
        if not clusters:        # nobody seen: where the robot is counts as visited (wander)
            history.append((robot[0], robot[1]))
        walkways = self.walkways()
        for _ in range(5):
            best = self.planner.best(robot, clusters, history)
            if best is None:
                return None
            target = (best[0], best[1])
            near = [(x, y) for x, y, _ in clusters
                    if math.hypot(x - target[0], y - target[1]) < 3.0]
            if not near:        # nobody there: wander to the spot itself
                return target, (target[0], target[1], math.atan2(target[1] - robot[1],
                                                                 target[0] - robot[0])), best[2], False
            pose = self.planner.serving_pose(robot, target, near, self.p['serve_distance'],
                                             avoid=[(f[1], f[2]) for f in self.failed],
                                             avoid_radius=self.p['avoid_radius'],
                                             walkways=walkways,
                                             walk_clearance=self.p['walk_clearance'])
            if pose is not None:
                return target, pose, best[2], True
            history.append(target)
        return None

    def _remember_people(self):
        """Every walk_sample s: the cells (walk_cell) people stand on are visited; a visited cell
        with nobody within still_radius of it now was left (walked through). Forgets visits
        older than walk_memory."""
        if self.now - self._last_seen < self.p['walk_sample']:
            return
        self._last_seen = self.now
        res, r = self.p['walk_cell'], self.p['still_radius']
        persons = [(x, y) for x, y, _ in self._persons()]
        for x, y in persons:
            self._visited[(int(math.floor(x / res)), int(math.floor(y / res)))] = self.now
        for c, t in list(self._visited.items()):
            if self.now - t > self.p['walk_memory']:
                del self._visited[c]
                self._left.discard(c)
                continue
            cx, cy = (c[0] + 0.5) * res, (c[1] + 0.5) * res
            if not any(math.hypot(cx - x, cy - y) < r for x, y in persons):
                self._left.add(c)

    def _persons(self):
        """People one by one when the people behaviour has them (persons()), else its clusters."""
        persons = getattr(self.people, 'persons', None)
        got = persons() if persons is not None else None
        return got if got is not None else self.people.clusters()

    def walkways(self):
        """Where people walked in the last walk_memory s: the centres of the cells that were
        visited and then left (a standing group's own cells are not walkways). A serving pose
        on such a line is where a walker runs into the serving robot."""
        res = self.p['walk_cell']
        return [((c[0] + 0.5) * res, (c[1] + 0.5) * res) for c in sorted(self._left)]

    def _recently_failed(self):
        """Targets whose trip failed less than retry_after ago: visited for the planner, so the
        next plan goes elsewhere first (the people who blocked the way may move on)."""
        return [(x, y) for t, x, y in self._failed_targets if self.now - t < self.p['retry_after']]

    def _start_goal(self, planned):
        self.target, self.goal, d, people = planned[0], planned[1], planned[2], planned[3]
        self.serving_people = people
        self._last_plan = self.now
        self._vias = 0
        self.event('goal', target=list(self.target), goal=list(self.goal), D=d, people=people)
        self._drive()

    def _drive(self):
        """Send the navigator to self.goal, or first to a via point around a walkway."""
        robot = self.pose_fn()
        to, self._via = self.goal, None
        if robot is not None and self._vias < self.p['max_vias']:
            via = via_point(self.planner, robot, self.goal, self.walkways(),
                            self.p['via_radius'], self.p['via_max_detour'])
            if via is not None:
                self._vias += 1
                to = self._via = (via[0], via[1],
                                  math.atan2(self.goal[1] - via[1], self.goal[0] - via[0]))
                self.event('via', via=list(to), goal=list(self.goal))
        dist = math.hypot(to[0] - robot[0], to[1] - robot[1]) if robot else 0.0
        self.nav.start(to[0], to[1], to[2], self.p['nav_timeout'] + self.p['nav_time_per_m'] * dist)

    # ---------------------------------------------------------------- states
    def _enter_start(self):
        self._mode('drive')
        self.show('neutral')

    def _tick_start(self):
        if not self.tray.known():
            return
        if self.tray.has_food():
            if self.now - self._entered_at < self.p['scan_time']:
                self._mode('people')        # José's visual scan before planning
                return
            planned = self.plan()
            if planned is not None:
                self._planned = planned
                self.has_food_and_target()
            return
        waited = self.now - self._entered_at
        if (self.p['max_trips'] and self.trips >= self.p['max_trips']) or \
                (self.trips > 0 and waited > self.p['refill_timeout']):
            self.no_more_food()

    def _enter_to_serve_location(self):
        self._mode('drive')
        planned = getattr(self, '_planned', None) or self.plan()
        self._planned = None
        if planned is None:
            self.goal = None
            return
        self._start_goal(planned)

    def _tick_to_serve_location(self):
        if not self.tray.has_food():
            self.nav.cancel()
            self.no_food()
            return
        if self.goal is None:                       # nothing plannable yet (no pose)
            planned = self.plan()
            if planned is not None:
                self._start_goal(planned)
            return
        r = self.nav.poll()
        if r is None:
            if self.now - self._last_plan >= self.p['replan_period']:
                self._last_plan = self.now
                self._check_target_moved()
            return
        if r.success:
            if self._via is not None:               # at a via point: on to the goal
                self._drive()
                return
            self.at_target()
            return
        # the navigator gave up: remember the place (C_h penalises it), apologise, re-plan
        self.failed.append((self.now, self.goal[0], self.goal[1], r.reason))
        self._failed_targets.append((self.now, self.target[0], self.target[1]))
        tries = sum(1 for _, x, y in self._failed_targets
                    if math.hypot(x - self.target[0], y - self.target[1]) < self.p['replan_distance'])
        if tries >= self.p['max_failures']:         # given up on this place: C_h for good
            self.history.append(self.target)
        self.event('nav_failed', reason=r.reason, text=r.text, goal=list(self.goal))
        if r.reason == 'aborted':
            self.say('sorry', 'sad')
            # people who blocked the way have usually moved on: let the navigator forget them
            if hasattr(self.nav, 'clear_costmaps'):
                self.nav.clear_costmaps()
        self.replan()

    def _check_target_moved(self):
        planned = self.plan()
        if planned is None or self.target is None:
            return
        robot = self.pose_fn()
        moved = math.hypot(planned[0][0] - self.target[0], planned[0][1] - self.target[1])
        if moved < self.p['replan_distance']:
            return
        current = self.planner.value_at(robot, self.people.clusters(), self.history,
                                        self.target[0], self.target[1])
        if planned[2] > current + self.p['replan_margin']:
            self.event('target_moved', old=list(self.target), new=list(planned[0]),
                       moved_m=round(moved, 3))
            self.nav.cancel()
            self._planned = planned
            self.replan()

    def _enter_serving(self):
        robot = self.pose_fn() or (self.goal[0], self.goal[1], 0.0)
        self.history.append((robot[0], robot[1]))
        if self.serving_people:
            self.served.append((round(self.now, 3), robot[0], robot[1]))
            self._mode('people')
            self.say('offer', 'happy')
            self._question = 'offer-%d' % len(self.served)
            if self.screen is not None:
                self.screen.ask(self._question, UTTERANCES['offer'], 'yes_no')
            self._serve_until = self.now + self.p['serve_pause']
        else:                                       # wandered here: look around briefly
            self._serve_until = self.now + 1.0

    def _tick_serving(self):
        if self._taken:
            self.say('enjoy', 'happy')
            self.event('food_taken')
        if self.now < self._serve_until:
            return
        if self.screen is not None and self._question is not None:
            self.screen.clear_question()
        self._question = None
        if not self.tray.has_food():
            self.no_food()
            return
        planned = self.plan()
        if planned is not None:
            self._planned = planned
            self.has_food_and_target()

    def on_answer(self, a):
        """An answer from the page (or a simulated person)."""
        self.event('answer', id=a.get('id'), answer_kind=a.get('kind'), value=a.get('value'))
        if self.state != 'serving' or a.get('id') != self._question:
            return
        if a.get('value') == 'yes':
            self.say('help_yourself', 'happy')
            self._serve_until = self.now + self.p['take_time']   # time to take food, then on
        elif a.get('value') == 'no':
            self.say('declined', 'neutral')
            self._serve_until = min(self._serve_until, self.now + 1.0)
        self._question = None
        if self.screen is not None:
            self.screen.clear_question()

    def _enter_go_to_base(self):
        self.target = self.goal = None
        self.say('no_food', 'sad')
        self._mode('drive')
        self._proc = self.dock.procedure()

    def _tick_go_to_base(self):
        r = self._proc.step()
        if r is None:
            return
        self.dock_results.append(r)
        self.event('dock', success=r.success, reason=r.reason, error_m=r.error_m,
                   error_deg=r.error_deg, stages=r.stages)
        if r.success:
            self.trips += 1
            self.reached_base()
        else:
            self.say('lost', 'sad')
            self.dock_failed()

    def _enter_done(self):
        self.say('done', 'happy')

    def _tick_done(self):
        pass

    # ---------------------------------------------------------------- the loop
    def tick(self, now):
        self.now = now
        if self._pending_entry:         # fresh start or resumed: run the state's entry
            self._pending_entry = False
            self._entered()
            return
        if self.screen is not None:
            for a in self.screen.answers():
                self.on_answer(a)
        self._remember_people()
        self._taken = self.tray.taken()
        if self._taken and self.state in ('to_serve_location', 'go_to_base'):
            if self.now - self._last_steal >= self.p['steal_cooldown']:
                self._last_steal = self.now
                self.say('stealing', 'angry')
                self.event('stealing')
        getattr(self, '_tick_' + self.state)()
