#!/usr/bin/python3
"""rostest check for messenger_observations.test: publish one behaviour output under a running
action, read the node's next `messenger/observation` (1 Hz) and check the variable."""
import json
import threading
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseWithCovarianceStamped
from move_base_msgs.msg import MoveBaseActionResult
from std_msgs.msg import Float32, String

from sigma_robot.msg import FaceDetection, FaceDetections


class ObservationNodeCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('messenger_observations_check')
        cls.obs, cls.cv = [], threading.Condition()

        def on_obs(m):
            with cls.cv:
                cls.obs.append(json.loads(m.data))
                cls.cv.notify_all()
        rospy.Subscriber('messenger/observation', String, on_obs, queue_size=10)
        cls.pub = dict(
            action=rospy.Publisher('messenger/action', String, queue_size=2, latch=True),
            answer=rospy.Publisher('screen/answer', String, queue_size=5),
            result=rospy.Publisher('move_base/result', MoveBaseActionResult, queue_size=2),
            goal=rospy.Publisher('messenger/goal', String, queue_size=2),
            faces=rospy.Publisher('faces', FaceDetections, queue_size=2),
            battery=rospy.Publisher('battery/level', Float32, queue_size=2),
            pose=rospy.Publisher('amcl_pose', PoseWithCovarianceStamped, queue_size=2))
        deadline = time.time() + 30
        while not cls.obs and time.time() < deadline:
            time.sleep(0.1)
        assert cls.obs, 'no messenger/observation within 30 s'
        for p in cls.pub.values():             # every subscriber connected
            while p.get_num_connections() == 0 and time.time() < deadline:
                time.sleep(0.1)

    def next_obs(self, n=1):
        """The observation messages of the next n seconds (after the current one)."""
        with self.cv:
            k = len(self.obs)
            self.cv.wait_for(lambda: len(self.obs) >= k + n, 5.0)
            return self.obs[k:]

    def under(self, action, publish):
        """Sets the running action, waits a second, publishes, returns the next 2 seconds."""
        self.pub['action'].publish(String(action))
        self.next_obs(1)
        publish()
        return self.next_obs(2)

    def seen(self, obs, key, var, value):
        return any(o[key][var] == value for o in obs)

    def answer(self, qid, kind, value):
        return lambda: self.pub['answer'].publish(String(json.dumps(
            {'id': qid, 'kind': kind, 'value': value})))

    def test_names_message_and_yes_no(self):
        o = self.under('ASN', self.answer('q1_sender_name', 'name', 'dave'))
        self.assertTrue(self.seen(o, 'pomdp', 'sn', 'name'), o)
        self.assertTrue(self.seen(o, 'pomdp', 'rsp', 'other'), o)
        self.assertTrue(self.seen(o, 'msmdp', 'sender_name', 'p4'), o)      # dave: 4th
        o = self.under('ARN', self.answer('q2_receiver_name', 'name', 'carol'))
        self.assertTrue(self.seen(o, 'pomdp', 'rn', 'name'), o)
        self.assertFalse(self.seen(o, 'pomdp', 'sn', 'name'), o)
        self.assertTrue(self.seen(o, 'msmdp', 'receiver_name', 'p3'), o)
        o = self.under('AM', self.answer('q3_message', 'message', 'Meeting at 3.'))
        self.assertTrue(self.seen(o, 'pomdp', 'omsg', 'true'), o)
        self.assertTrue(self.seen(o, 'msmdp', 'has_message', 'yes'), o)
        o = self.under('C', self.answer('q4_yes_no', 'yes_no', 'no'))
        self.assertTrue(self.seen(o, 'pomdp', 'rsp', 'no'), o)
        o = self.under('C', self.answer('q5_yes_no', 'yes_no', 'yes'))
        self.assertTrue(self.seen(o, 'pomdp', 'rsp', 'yes'), o)
        self.assertTrue(self.seen(o, 'msmdp', 'yes_no', 'yes'), o)
        # an empty (missing) answer is no name, only a response of another kind
        o = self.under('ASN', self.answer('q6_sender_name', 'name', ''))
        self.assertFalse(self.seen(o, 'pomdp', 'sn', 'name'), o)
        self.assertTrue(self.seen(o, 'pomdp', 'rsp', 'other'), o)
        # a name typed while navigating is no sn (N's behaviour does not produce it)
        o = self.under('N', self.answer('q7_sender_name', 'name', 'bob'))
        self.assertFalse(self.seen(o, 'pomdp', 'sn', 'name'), o)
        self.assertTrue(all(x['pomdp']['rsp'] == 'none' for x in o), o)

    def result(self, status):
        def pub():
            m = MoveBaseActionResult()
            m.status.status = status
            m.status.text = 'test'
            self.pub['result'].publish(m)
        return pub

    def test_navigation_result(self):
        o = self.under('N', self.result(GoalStatus.SUCCEEDED))
        self.assertTrue(self.seen(o, 'pomdp', 'oal', 'true'), o)
        self.assertFalse(self.seen(o, 'pomdp', 'olu', 'true'), o)
        self.assertTrue(self.seen(o, 'msmdp', 'at_location', 'true'), o)
        o = self.under('N', self.result(GoalStatus.ABORTED))
        self.assertTrue(self.seen(o, 'pomdp', 'olu', 'true'), o)
        self.assertTrue(self.seen(o, 'msmdp', 'location_unreachable', 'true'), o)
        o = self.under('N', self.result(GoalStatus.PREEMPTED))   # cancelled: neither
        self.assertFalse(self.seen(o, 'pomdp', 'oal', 'true') or
                         self.seen(o, 'pomdp', 'olu', 'true'), o)
        o = self.under('W', self.result(GoalStatus.SUCCEEDED))   # not under N: no oal
        self.assertFalse(self.seen(o, 'pomdp', 'oal', 'true'), o)

    def test_location_generator(self):
        o = self.under('GNG', lambda: self.pub['goal'].publish(String('val')))
        self.assertTrue(self.seen(o, 'pomdp', 'loc', 'val'), o)
        self.assertTrue(self.seen(o, 'msmdp', 'has_location', 'true'), o)
        o = self.under('GNG', lambda: self.pub['goal'].publish(String('nomore')))
        self.assertTrue(self.seen(o, 'pomdp', 'loc', 'nomore'), o)
        self.assertFalse(self.seen(o, 'pomdp', 'loc', 'val'), o)

    def test_face_battery_pose(self):
        def face():
            m = FaceDetections()
            m.faces.append(FaceDetection(score=0.9))
            self.pub['faces'].publish(m)
        o = self.under('W', face)
        self.assertTrue(self.seen(o, 'pomdp', 'fv', 'true'), o)
        self.assertTrue(self.seen(o, 'outputs', 'face', True), o)
        o = self.next_obs(2)                       # no face message: false again
        self.assertEqual(o[-1]['pomdp']['fv'], 'false', o)
        self.pub['faces'].publish(FaceDetections())   # an empty detection list: no face
        o = self.next_obs(1)
        self.assertEqual(o[-1]['pomdp']['fv'], 'false', o)

        def low():
            self.pub['battery'].publish(Float32(0.1))
            m = PoseWithCovarianceStamped()
            m.pose.covariance[0] = m.pose.covariance[7] = 0.5     # spread 1 m
            self.pub['pose'].publish(m)
        o = self.under('W', low)
        self.assertTrue(self.seen(o, 'msmdp', 'battery_low', 'true'), o)
        self.assertTrue(self.seen(o, 'msmdp', 'uncertain_location', 'true'), o)
        self.assertTrue(self.seen(o, 'outputs', 'battery', 0.10000000149011612) or
                        any(abs((x['outputs']['battery'] or 0) - 0.1) < 1e-6 for x in o), o)


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'messenger_observations_check', ObservationNodeCheck)
