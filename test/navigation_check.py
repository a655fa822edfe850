#!/usr/bin/python3
"""rostest node for test/navigation.test (see there)."""
import math
import threading
import unittest

import actionlib
import dynamic_reconfigure.client
import rospy
import rostest
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from nav_msgs.srv import GetMap, GetPlan
from std_srvs.srv import Empty

from sigma_robot.testing import CollectingTest, ros_wait


def pose(frame, x, y, yaw=0.0):
    p = PoseStamped()
    p.header.frame_id = frame
    p.pose.position.x, p.pose.position.y = x, y
    p.pose.orientation.z, p.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return p


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class Navigation(CollectingTest, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('navigation_check')
        cls.lock = threading.Lock()
        cls.gt, cls.feedback, cls.plans, cls.costmaps = [], [], [], []
        rospy.Subscriber('/ground_truth/odom', Odometry, lambda m: cls._add(cls.gt, m), queue_size=20)
        rospy.Subscriber('/navigator/plan', Path, lambda m: cls._add(cls.plans, m), queue_size=5)
        rospy.Subscriber('/navigator/costmap', OccupancyGrid, lambda m: cls._add(cls.costmaps, m), queue_size=2)
        cls.tf = tf2_ros.Buffer()
        cls.tfl = tf2_ros.TransformListener(cls.tf)
        cls.client = actionlib.SimpleActionClient('move_base', MoveBaseAction)
        assert cls.client.wait_for_server(rospy.Duration(60)), 'no move_base action server'
        rospy.wait_for_service('/navigator/make_plan', 30)
        assert cls.wait(lambda: cls.gt and cls.costmaps, 30), 'no ground truth / costmap'
        # Ready when the navigator itself sees the robot in map (its tf buffer, not ours): a
        # plan from the robot's pose (empty start) exists. On a loaded machine this takes seconds.
        mp = rospy.ServiceProxy('/navigator/make_plan', GetPlan)
        assert ros_wait(lambda: len(mp(start=PoseStamped(), goal=pose('map', 9.0, 6.0),
                                       tolerance=0.0).plan.poses) > 0, 60), \
            'the navigator never localized (no map -> base_link in its tf buffer within 60 s)'

    def gt_pose(self):
        with self.lock:
            p = self.gt[-1].pose.pose
        return p.position.x, p.position.y, yaw_of(p.orientation)

    def send(self, target, timeout):
        g = MoveBaseGoal()
        g.target_pose = target
        fb = []
        self.client.send_goal(g, feedback_cb=fb.append)
        self.client.wait_for_result(rospy.Duration(timeout))
        return self.client.get_state(), self.client.get_goal_status_text(), fb

    def test_1_tf_and_map(self):
        t = self.tf.lookup_transform('map', 'base_link', rospy.Time(0), rospy.Duration(10))
        x, y, _ = self.gt_pose()
        self.assertLess(math.hypot(t.transform.translation.x - x, t.transform.translation.y - y), 0.05)
        m = rospy.ServiceProxy('/static_map', GetMap)().map
        self.assertEqual(m.header.frame_id, 'map')
        self.assertGreater(m.info.width, 100)
        with self.lock:
            c = self.costmaps[-1]
        self.assertEqual((c.info.width, c.info.height), (m.info.width, m.info.height))
        self.assertIn(100, c.data)  # walls
        self.assertIn(99, c.data)   # inscribed zone around them

    def test_2_make_plan_and_clear(self):
        mp = rospy.ServiceProxy('/navigator/make_plan', GetPlan)
        # Room A (y < 10) to room B through the door at (8, 10).
        r = mp(start=pose('map', 6.0, 6.0), goal=pose('map', 8.0, 14.0), tolerance=0.0)
        self.assertGreater(len(r.plan.poses), 20)
        first, last = r.plan.poses[0].pose.position, r.plan.poses[-1].pose.position
        self.assertAlmostEqual(first.x, 6.0, 3)
        self.assertAlmostEqual(last.y, 14.0, 3)
        through_door = [p for p in r.plan.poses if abs(p.pose.position.y - 10.0) < 0.1]
        self.assertTrue(through_door and all(abs(p.pose.position.x - 8.0) < 0.5 for p in through_door))
        # A goal inside a wall has no plan.
        self.assertEqual(len(mp(start=pose('map', 6.0, 6.0), goal=pose('map', 8.0, 0.0), tolerance=0.0).plan.poses), 0)
        # Empty start frame = the robot's pose.
        r = mp(start=PoseStamped(), goal=pose('map', 9.0, 6.0), tolerance=0.0)
        x, y, _ = self.gt_pose()
        self.assertLess(math.hypot(r.plan.poses[0].pose.position.x - x, r.plan.poses[0].pose.position.y - y), 0.05)
        rospy.ServiceProxy('/navigator/clear_costmaps', Empty)()

    def test_3_abort_reasons(self):
        state, text, _ = self.send(pose('map', 8.0, 0.0), 10)  # the bottom wall
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn('goal in an obstacle', text)
        state, text, _ = self.send(pose('map', 50.0, 5.0), 10)
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn('off the map', text)
        state, text, _ = self.send(pose('no_such_frame', 1.0, 0.0), 10)
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertIn('no_such_frame', text)

    def test_4_preempt(self):
        g = MoveBaseGoal()
        g.target_pose = pose('map', 14.0, 8.0)
        self.client.send_goal(g)
        rospy.sleep(3.0)
        self.client.cancel_goal()
        self.client.wait_for_result(rospy.Duration(10))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)

    def reach(self, follower):
        dynamic_reconfigure.client.Client('/navigator', timeout=10).update_configuration({'follower': follower})
        x0, y0, yaw0 = self.gt_pose()
        # 1.5 m ahead and 0.5 m to the left of the robot, given in base_link.
        state, text, fb = self.send(pose('base_link', 1.5, 0.5, 0.5), 150)
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        gx = x0 + 1.5 * math.cos(yaw0) - 0.5 * math.sin(yaw0)
        gy = y0 + 1.5 * math.sin(yaw0) + 0.5 * math.cos(yaw0)
        x, y, yaw = self.gt_pose()
        err = math.hypot(x - gx, y - gy)
        yaw_err = abs(math.remainder(yaw - (yaw0 + 0.5), 2 * math.pi))
        print('%s: reached with %.3f m, %.1f deg error (ground truth), %d feedback messages'
              % (follower, err, math.degrees(yaw_err), len(fb)))
        self.assertLess(err, 0.15)
        self.assertLess(yaw_err, math.radians(8))
        self.assertGreater(len(fb), 3)
        self.assertEqual(fb[-1].base_position.header.frame_id, 'map')

    def test_5_reach_pure_pursuit(self):
        self.reach('pure_pursuit')

    def test_6_reach_pomdp(self):
        self.reach('pomdp')


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'navigation', Navigation)
