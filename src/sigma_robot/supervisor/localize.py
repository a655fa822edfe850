"""Localize behaviour: asks σMCL for a global localization (std_srvs/Empty
`global_localization`) and waits until the particle cloud has converged; the uncertainty is the
spread of `particlecloud` (geometry_msgs/PoseArray)."""
import collections
import math

from sigma_robot.supervisor.geometry import yaw_of

LocalizeResult = collections.namedtuple('LocalizeResult', 'success reason std_xy std_yaw pose')
# reason: 'converged' | 'timeout' (spread still above the thresholds) | 'no_service' | 'no_cloud'


def cloud_spread(poses):
    """(std_xy [m], std_yaw [rad]) of a particle set given as (x, y, yaw) tuples:
    std_xy = sqrt(var x + var y); std_yaw = circular std sqrt(-2 ln R) (R = mean resultant
    length of the headings). Raises ValueError on an empty set."""
    n = len(poses)
    if n == 0:
        raise ValueError('empty particle cloud')
    mx = sum(p[0] for p in poses) / n
    my = sum(p[1] for p in poses) / n
    var = sum((p[0] - mx) ** 2 + (p[1] - my) ** 2 for p in poses) / n
    c = sum(math.cos(p[2]) for p in poses) / n
    s = sum(math.sin(p[2]) for p in poses) / n
    r = min(1.0, math.hypot(c, s))
    std_yaw = math.sqrt(-2.0 * math.log(r)) if r > 1e-12 else math.pi
    return math.sqrt(var), std_yaw


class Localize(object):
    """start() calls `global_localization`; poll() returns None until `stable` consecutive clouds
    received at least `settle` s after the call have std_xy <= converged_xy and std_yaw <=
    converged_yaw (LocalizeResult success), or `timeout` s pass (failure, with the spread).
    With spin_speed > 0 it turns in place on `cmd_vel` while waiting (more views for the filter).
    pose() is the latest `amcl_pose`, uncertainty() the latest cloud's spread."""

    def __init__(self, service='global_localization', cloud_topic='particlecloud',
                 pose_topic='amcl_pose', converged_xy=0.25, converged_yaw=0.15, stable=3,
                 settle=1.0, spin_speed=0.0, cmd_vel='cmd_vel'):
        import rospy
        from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped, Twist
        self.service = service
        self.converged_xy, self.converged_yaw = converged_xy, converged_yaw
        self.stable, self.settle, self.spin_speed = stable, settle, spin_speed
        self._cloud = None           # (stamp, std_xy, std_yaw)
        self._pose = None
        self._good = 0
        self._t0 = None
        self._timeout = None
        self.result = None
        rospy.Subscriber(cloud_topic, PoseArray, self._on_cloud, queue_size=2)
        rospy.Subscriber(pose_topic, PoseWithCovarianceStamped, self._on_pose, queue_size=2)
        self._cmd = rospy.Publisher(cmd_vel, Twist, queue_size=1) if spin_speed > 0 else None

    def _on_cloud(self, msg):
        import rospy
        if not msg.poses:
            return
        sxy, syaw = cloud_spread([(p.position.x, p.position.y, yaw_of(p.orientation))
                                  for p in msg.poses])
        self._cloud = (rospy.Time.now(), sxy, syaw)
        if self._t0 is not None and (self._cloud[0] - self._t0).to_sec() >= self.settle:
            ok = sxy <= self.converged_xy and syaw <= self.converged_yaw
            self._good = self._good + 1 if ok else 0

    def _on_pose(self, msg):
        p = msg.pose.pose
        self._pose = (p.position.x, p.position.y, yaw_of(p.orientation))

    def pose(self):
        """Latest (x, y, yaw) estimate in the map, or None before the first one."""
        return self._pose

    def uncertainty(self):
        """(std_xy, std_yaw) of the latest particle cloud, or None before the first one."""
        return None if self._cloud is None else self._cloud[1:]

    def start(self, timeout=30.0):
        import rospy
        from std_srvs.srv import Empty
        self.result = None
        self._good = 0
        self._t0 = rospy.Time.now()
        self._timeout = timeout
        try:
            rospy.wait_for_service(self.service, timeout=5.0)
            rospy.ServiceProxy(self.service, Empty)()
        except (rospy.ROSException, rospy.ServiceException) as e:
            self.result = LocalizeResult(False, 'no_service', float('nan'), float('nan'), None)
            rospy.logwarn('localize: service %s failed: %s', rospy.resolve_name(self.service), e)

    def poll(self):
        import rospy
        from geometry_msgs.msg import Twist
        if self.result is not None or self._t0 is None:
            return self.result
        sxy, syaw = self.uncertainty() or (float('nan'), float('nan'))
        if self._good >= self.stable:
            self.result = LocalizeResult(True, 'converged', sxy, syaw, self._pose)
        elif (rospy.Time.now() - self._t0).to_sec() > self._timeout:
            self.result = LocalizeResult(False, 'no_cloud' if self._cloud is None else 'timeout',
                                         sxy, syaw, self._pose)
        if self._cmd is not None:
            t = Twist()
            t.angular.z = self.spin_speed if self.result is None else 0.0
            self._cmd.publish(t)
        return self.result
