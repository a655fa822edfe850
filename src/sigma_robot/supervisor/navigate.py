"""Navigate behaviour: a move_base action client that never blocks the supervisor and always
says why a goal ended (reached, aborted, rejected, preempted, timeout, no_server)."""
import collections
import math

from sigma_robot.supervisor.geometry import quat_of

NavResult = collections.namedtuple('NavResult', 'success reason text elapsed')
# reason: 'reached' | 'aborted' (server gave up, e.g. goal unreachable) | 'rejected' |
#         'preempted' (cancelled) | 'timeout' (our deadline) | 'no_server' | 'lost'


class Navigate(object):
    """move_base client. start(x, y, yaw) sends a goal in `frame`; poll() returns None while the
    goal runs and a NavResult once it ended; cancel() preempts it. go() is the blocking form."""

    def __init__(self, ns='move_base', frame='map', server_timeout=5.0,
                 clear_service='navigator/clear_costmaps'):
        import actionlib
        from move_base_msgs.msg import MoveBaseAction
        self.ns = ns
        self.frame = frame
        self.server_timeout = server_timeout
        self.clear_service = clear_service
        self._client = actionlib.SimpleActionClient(ns, MoveBaseAction)
        self._t0 = None
        self._deadline = None
        self.goal = None
        self.result = None

    def available(self, timeout=None):
        """True when the move_base action server answers within timeout seconds."""
        import rospy
        t = self.server_timeout if timeout is None else timeout
        return self._client.wait_for_server(rospy.Duration(t))

    @property
    def active(self):
        return self.goal is not None and self.result is None

    def start(self, x, y, yaw, timeout=120.0):
        """Sends the goal (x, y, yaw) [m, m, rad] in self.frame; timeout [s] of ROS time."""
        import rospy
        from move_base_msgs.msg import MoveBaseGoal
        self.goal = (float(x), float(y), float(yaw))
        self.result = None
        self._t0 = rospy.Time.now()
        self._deadline = self._t0 + rospy.Duration(timeout)
        if not self._client.wait_for_server(rospy.Duration(self.server_timeout)):
            self.result = NavResult(False, 'no_server',
                                    'no move_base action server on %s' % rospy.resolve_name(self.ns), 0.0)
            return
        g = MoveBaseGoal()
        g.target_pose.header.frame_id = self.frame
        g.target_pose.header.stamp = rospy.Time.now()
        g.target_pose.pose.position.x, g.target_pose.pose.position.y = self.goal[0], self.goal[1]
        q = quat_of(self.goal[2])
        o = g.target_pose.pose.orientation
        o.x, o.y, o.z, o.w = q
        self._client.send_goal(g)

    def poll(self):
        """None while the goal runs; the NavResult once it ended (also kept in self.result)."""
        import rospy
        from actionlib_msgs.msg import GoalStatus
        if self.result is not None or self.goal is None:
            return self.result
        now = rospy.Time.now()
        elapsed = (now - self._t0).to_sec()
        st = self._client.get_state()
        text = self._client.get_goal_status_text()
        if st == GoalStatus.SUCCEEDED:
            self.result = NavResult(True, 'reached', text, elapsed)
        elif st == GoalStatus.ABORTED:
            self.result = NavResult(False, 'aborted', text, elapsed)
        elif st == GoalStatus.REJECTED:
            self.result = NavResult(False, 'rejected', text, elapsed)
        elif st in (GoalStatus.PREEMPTED, GoalStatus.RECALLED):
            self.result = NavResult(False, 'preempted', text, elapsed)
        elif st == GoalStatus.LOST:
            self.result = NavResult(False, 'lost', text, elapsed)
        elif now > self._deadline:
            self._client.cancel_goal()
            self.result = NavResult(False, 'timeout', 'no result after %.1f s' % elapsed, elapsed)
        return self.result

    def cancel(self):
        """Preempts the running goal (no-op when none runs)."""
        if self.active:
            self._client.cancel_goal()
            import rospy
            self.result = NavResult(False, 'preempted', 'cancelled by the supervisor',
                                    (rospy.Time.now() - self._t0).to_sec())

    def clear_costmaps(self):
        """Asks the navigator to forget its local obstacles (std_srvs/Empty `clear_service`, as
        move_base's clear_costmaps); True when the service answered."""
        import rospy
        from std_srvs.srv import Empty
        try:
            rospy.wait_for_service(self.clear_service, timeout=1.0)
            rospy.ServiceProxy(self.clear_service, Empty)()
            return True
        except (rospy.ROSException, rospy.ServiceException):
            rospy.logwarn_throttle(60, 'navigate: no %s service' % rospy.resolve_name(self.clear_service))
            return False

    def go(self, x, y, yaw, timeout=120.0):
        """Blocking: sends the goal and waits for its NavResult."""
        import rospy
        self.start(x, y, yaw, timeout)
        r = rospy.Rate(10)
        while self.poll() is None and not rospy.is_shutdown():
            r.sleep()
        return self.poll() or NavResult(False, 'preempted', 'ROS shut down', 0.0)


def heading_to(frm, to):
    """Yaw [rad] of the direction from point frm to point to."""
    return math.atan2(to[1] - frm[1], to[0] - frm[0])
