"""A stand-in for the navigator + σMCL (+ optionally the tray monitor) for tests and for
run_task's self-test: a kinematic point robot that serves `move_base`, publishes `amcl_pose`,
`particlecloud` and `/ground_truth/odom`, and answers `global_localization` (the cloud spreads,
then shrinks over `~converge_time` s). Goals within `~unreachable_radius` of a point in
`~unreachable` abort with "goal unreachable". With `~map_size` [w, h] it also publishes a
latched `/map` (an empty room with walls, `~map_resolution`), with `~people` [[x, y, w], ...]
the perception's `people` clusters (1 Hz). Seeded (`~seed`)."""
import math
import random
import threading

import actionlib
import rospy
from geometry_msgs.msg import Pose, PoseArray, PoseWithCovarianceStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseResult
from nav_msgs.msg import OccupancyGrid, Odometry
from std_srvs.srv import Empty, EmptyResponse

from sigma_robot.supervisor.geometry import quat_of, wrap, yaw_of


class MockStack(object):
    def __init__(self):
        self.rng = random.Random(rospy.get_param('~seed', 0))
        self.pose = list(rospy.get_param('~start', [0.0, 0.0, 0.0]))
        self.speed = rospy.get_param('~speed', 2.0)             # m/s (fast: tests)
        self.turn = rospy.get_param('~turn_rate', 4.0)          # rad/s
        self.converge_time = rospy.get_param('~converge_time', 1.5)
        self.unreachable = rospy.get_param('~unreachable', [])  # [[x, y], ...]
        self.unreachable_radius = rospy.get_param('~unreachable_radius', 0.5)
        self.final_error = rospy.get_param('~final_error', 0.02)  # true docking error [m]
        self.lock = threading.Lock()
        self.spread = 0.05
        self.relocalize_t = None
        self.pub_pose = rospy.Publisher('amcl_pose', PoseWithCovarianceStamped, queue_size=2)
        self.pub_cloud = rospy.Publisher('particlecloud', PoseArray, queue_size=2)
        self.pub_gt = rospy.Publisher('/ground_truth/odom', Odometry, queue_size=2)
        rospy.Service('global_localization', Empty, self.on_global)
        if rospy.get_param('~serve_move_base', True):
            self.server = actionlib.SimpleActionServer('move_base', MoveBaseAction, self.execute,
                                                       auto_start=False)
            self.server.start()
        rospy.Timer(rospy.Duration(0.1), self.publish)
        size = rospy.get_param('~map_size', None)
        if size:
            self.pub_map = rospy.Publisher('map', OccupancyGrid, queue_size=1, latch=True)
            self.pub_map.publish(self.room(size, rospy.get_param('~map_resolution', 0.25)))
        self.individuals = rospy.get_param('~sim_people', None)   # [[x, y], ...] -> /sim/people
        if self.individuals is not None:
            from std_msgs.msg import UInt32
            from sigma_robot.msg import PersonClusters
            self.pub_sim_people = rospy.Publisher('/sim/people', PersonClusters, queue_size=1)
            self.pub_contacts = rospy.Publisher('/sim/contacts', UInt32, queue_size=1, latch=True)
            self.pub_contacts.publish(UInt32(0))
            rospy.Timer(rospy.Duration(0.5), self.publish_individuals)
        self.people = rospy.get_param('~people', None)
        if self.people is not None:
            from sigma_robot.msg import PersonClusters
            self.pub_people = rospy.Publisher('people', PersonClusters, queue_size=1)
            rospy.Timer(rospy.Duration(1.0), self.publish_people)

    def room(self, size, res):
        m = OccupancyGrid()
        m.header.frame_id = 'map'
        w, h = int(round(size[0] / res)), int(round(size[1] / res))
        m.info.resolution, m.info.width, m.info.height = res, w, h
        m.info.origin.orientation.w = 1.0
        data = [0] * (w * h)
        for r in range(h):
            for c in range(w):
                if r in (0, h - 1) or c in (0, w - 1):
                    data[r * w + c] = 100
        m.data = data
        return m

    def publish_individuals(self, _ev):
        from geometry_msgs.msg import Point
        from sigma_robot.msg import PersonClusters
        m = PersonClusters()
        m.header.stamp, m.header.frame_id = rospy.Time.now(), 'map'
        m.positions = [Point(p[0], p[1], 0.0) for p in self.individuals]
        m.weights = [1.0] * len(self.individuals)
        try:
            self.pub_sim_people.publish(m)
        except rospy.ROSException:
            pass

    def publish_people(self, _ev):
        from geometry_msgs.msg import Point
        from sigma_robot.msg import PersonClusters
        m = PersonClusters()
        m.header.stamp, m.header.frame_id = rospy.Time.now(), 'map'
        m.positions = [Point(p[0], p[1], 0.0) for p in self.people]
        m.weights = [p[2] for p in self.people]
        self.pub_people.publish(m)

    def on_global(self, _req):
        with self.lock:
            self.relocalize_t = rospy.Time.now()
            self.spread = 3.0
        return EmptyResponse()

    def publish(self, _ev):
        try:
            self._publish()
        except rospy.ROSException:      # shutting down
            pass

    def _publish(self):
        with self.lock:
            if self.relocalize_t is not None:
                age = (rospy.Time.now() - self.relocalize_t).to_sec()
                self.spread = 0.05 if age > self.converge_time else 3.0
            x, y, yaw = self.pose
            spread = self.spread
        now = rospy.Time.now()
        cloud = PoseArray()
        cloud.header.stamp, cloud.header.frame_id = now, 'map'
        for _ in range(100):
            p = Pose()
            p.position.x = x + self.rng.gauss(0, spread)
            p.position.y = y + self.rng.gauss(0, spread)
            q = quat_of(yaw + self.rng.gauss(0, min(spread, 1.0) * 0.5))
            p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = q
            cloud.poses.append(p)
        self.pub_cloud.publish(cloud)
        m = PoseWithCovarianceStamped()
        m.header = cloud.header
        m.pose.pose.position.x, m.pose.pose.position.y = x, y
        o = m.pose.pose.orientation
        o.x, o.y, o.z, o.w = quat_of(yaw)
        self.pub_pose.publish(m)
        gt = Odometry()
        gt.header.stamp, gt.header.frame_id, gt.child_frame_id = now, 'world', 'base_link'
        gt.pose.pose = m.pose.pose
        self.pub_gt.publish(gt)

    def execute(self, goal):
        g = goal.target_pose.pose
        gx, gy, gyaw = g.position.x, g.position.y, yaw_of(g.orientation)
        for u in self.unreachable:
            if math.hypot(gx - u[0], gy - u[1]) < self.unreachable_radius:
                rospy.sleep(0.2)
                self.server.set_aborted(MoveBaseResult(), 'goal unreachable')
                return
        rate, dt = rospy.Rate(20), 0.05
        while not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                self.server.set_preempted()
                return
            with self.lock:
                x, y, yaw = self.pose
                d = math.hypot(gx - x, gy - y)
                if d > 1e-3:
                    step = min(d, self.speed * dt)
                    x, y = x + step * (gx - x) / d, y + step * (gy - y) / d
                else:
                    dyaw = wrap(gyaw - yaw)
                    if abs(dyaw) < 1e-3:
                        self.pose = [x, y, gyaw]
                        break
                    yaw = wrap(yaw + max(-self.turn * dt, min(self.turn * dt, dyaw)))
                self.pose = [x, y, yaw]
            rate.sleep()
        self.server.set_succeeded(MoveBaseResult(), 'reached')
