"""The messenger's behaviours on the ROS graph (issue 15): the world interface the executives
drive (messenger_executive: nav_start / nav_cancel / nav_left, localize_start / loc_left, ask /
question, give_message, tick() -> Outputs), with the real behaviours:

* navigate: supervisor.navigate.Navigate (move_base action), goal timeout 120 s + 20 s/m;
* localize: supervisor.localize.Localize (σMCL's global_localization + particlecloud) when the
  service exists, else (ground-truth localization) a 5 s stand-still;
* the page: supervisor.screen.Screen (questions shown; answers from the page's WebSocket or
  `screen/press`, echoed on `screen/answer`);
* speech: supervisor.speech_client.SpeechClient (`say` action of speech_node);
* look: supervisor.look.Look, the head up to faces (`people`) whenever the robot is not driving
  (the navigator tilts it down to the floor while a goal runs);
* tick(): waits for the next `messenger/observation` of the observation node (1 Hz, sim time)
  and takes the second's face / answers / battery / σMCL spread from it; the navigation and
  localization results come from the behaviours themselves. It publishes `messenger/action`
  (the running POMDP action, or the MS-MDP's navigator action mapped to N / W) for the node.

Judging (ground truth, not seen by the executives): give_message is a delivery to whoever
the robot faces within 2 m (messenger_sim.facing over `/sim/people`, roles by index); to
anyone else or to nobody it ends the task as a wrong delivery.
"""
import json
import math
import threading

from sigma_robot.messenger_observations import Outputs

QUESTION_TEXT = {'sender_name': 'Hello, I am HOMER. What is your name?',
                 'receiver_name': 'Who is the message for?',
                 'message': 'What is the message?',
                 'yes_no': 'Are you %s?'}
PAGE_KIND = {'sender_name': 'name', 'receiver_name': 'name', 'message': 'message',
             'yes_no': 'yes_no'}


class RosMessengerWorld(object):
    def __init__(self, db, roles, screen, speech=None, localize=None, localize_s=5,
                 nav_timeout=120.0, nav_time_per_m=20.0, obs_timeout=5.0):
        import rospy
        from nav_msgs.msg import Odometry
        from std_msgs.msg import String
        from sigma_robot.msg import PersonClusters
        from sigma_robot.supervisor.geometry import yaw_of
        from sigma_robot.supervisor.look import Look
        from sigma_robot.supervisor.navigate import Navigate
        self.db, self.roles, self.screen, self.speech = db, roles, screen, speech
        self.nav = Navigate()
        self.look = Look()         # the navigator tilts the head down while driving; faces
        self.look.mode('people')   # need it up when it stops
        self.localizer = localize
        self.localize_s = localize_s
        self.nav_timeout, self.nav_time_per_m = nav_timeout, nav_time_per_m
        self.obs_timeout = obs_timeout
        self.nav_left = self.loc_left = None
        self.nav_goal = None
        self.question, self.qid, self.nq = None, None, 0
        self.delivered = self.wrong_delivery = False
        self.said, self.path, self.events = [], [], []
        self.pose, self.people = None, []
        self.receiver_of = None         # () -> the receiver's name the executive heard
        self.t = 0
        self.missed_observations = 0
        self._obs, self._cv = None, threading.Condition()
        self._loc_t0 = None

        def on_odom(m):
            p = m.pose.pose
            self.pose = (p.position.x, p.position.y, yaw_of(p.orientation))

        def on_obs(m):
            with self._cv:
                self._obs = json.loads(m.data)
                self._cv.notify_all()
        rospy.Subscriber('/ground_truth/odom', Odometry, on_odom, queue_size=1)
        rospy.Subscriber('/sim/people', PersonClusters,
                         lambda m: setattr(self, 'people', [(q.x, q.y) for q in m.positions]),
                         queue_size=1)
        rospy.Subscriber('messenger/observation', String, on_obs, queue_size=5)
        self._pub_action = rospy.Publisher('messenger/action', String, queue_size=2, latch=True)
        self._pub_goal = rospy.Publisher('messenger/goal', String, queue_size=2)
        self._pub_event = rospy.Publisher('messenger/event', String, queue_size=20)

    # ------------------------------------------------------------ helpers
    def now(self):
        import rospy
        return rospy.Time.now().to_sec()

    def event(self, kind, **kw):
        from std_msgs.msg import String
        e = dict(kw, kind=kind, t=self.t)
        self.events.append(e)
        self._pub_event.publish(String(json.dumps(e)))

    def say(self, text, expression='neutral'):
        self.said.append((self.t, text))
        if self.screen is not None:
            self.screen.update(utterance=text, expression=expression)
        if self.speech is not None:
            self.speech.say(text, expression)

    def set_action(self, a):
        """The running action, for the observation node's mapping (messenger/action)."""
        from std_msgs.msg import String
        self._pub_action.publish(String(a))

    def announce_goal(self, g):
        from std_msgs.msg import String
        if g in ('val', 'nomore'):
            self._pub_goal.publish(String(g))

    # ------------------------------------------------------------ behaviours
    def nav_start(self, goal):
        d = 0.0 if self.pose is None else math.hypot(goal[0] - self.pose[0],
                                                     goal[1] - self.pose[1])
        self.nav_goal = tuple(goal)
        self.nav.start(goal[0], goal[1], goal[2],
                       timeout=self.nav_timeout + self.nav_time_per_m * d)
        self.nav_left = 1
        self.event('navigate', goal=[round(v, 3) for v in goal])

    def nav_cancel(self):
        if self.nav_left is not None:
            self.nav.cancel()
            self.nav_left = None
            self.look.mode('people')
            self.event('nav_cancel')

    def localize_start(self):
        self.loc_left = 1
        self._loc_t0 = self.now()
        if self.localizer is not None:
            self.localizer.start(timeout=30.0)
        self.event('localize', sigma_mcl=self.localizer is not None)

    def ask(self, kind):
        self.nq += 1
        self.question, self.qid = kind, 'q%d_%s' % (self.nq, kind)
        text = QUESTION_TEXT[kind]
        if kind == 'yes_no':
            name = self.receiver_of() if self.receiver_of else None
            text = text % (name or 'the person I am looking for')
        if self.screen is not None:
            self.screen.ask(self.qid, text, PAGE_KIND[kind])
        self.say(text)
        self.event('ask', question=kind, id=self.qid)

    def give_message(self):
        from sigma_robot.messenger_sim import facing
        who = facing(self.pose, self.people) if self.pose is not None else None
        role = self.roles[who] if who is not None and who < len(self.roles) else None
        if role == 'receiver':
            self.delivered = True
        else:                      # someone else, or nobody there: the task ends, failed
            self.wrong_delivery = True
        self.say('I have a message for you: Meeting moved to 3 pm.', 'happy')
        self.event('give_message', to=role, person=who)

    # ------------------------------------------------------------ one second
    def tick(self):
        """Blocks until the observation node's next 1-Hz message; the Outputs of that second."""
        import rospy
        self.t += 1
        with self._cv:
            self._obs = None
            self._cv.wait_for(lambda: self._obs is not None or rospy.is_shutdown(),
                              self.obs_timeout)
            obs = self._obs
        raw = (obs or {}).get('outputs', {})
        if obs is None:
            self.missed_observations += 1
        answers = [tuple(a) for a in raw.get('answers', [])]
        out = Outputs(bool(raw.get('face')), answers, battery=raw.get('battery'),
                      std_xy=raw.get('std_xy'))
        if self.question is not None and any(k == self.question for k, _ in answers):
            self.question = None
            if self.screen is not None:
                self.screen.clear_question()
        if self.nav_left is not None:
            r = self.nav.poll()
            if r is not None:
                self.nav_left = None
                self.look.mode('people')
                out.nav = r
                self.event('nav_result', reason=r.reason, text=r.text,
                           elapsed=round(r.elapsed, 1))
        if self.loc_left is not None:
            if self.localizer is not None:
                r = self.localizer.poll()
            else:
                r = True if self.now() - self._loc_t0 >= self.localize_s else None
            if r is not None:
                self.loc_left = None
                self.event('localized', success=bool(getattr(r, 'success', True)))
        if self.speech is not None:
            self.speech.pump()
        if self.pose is not None:
            self.path.append((self.t,) + tuple(round(v, 3) for v in self.pose))
        return out
