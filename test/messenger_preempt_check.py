#!/usr/bin/python3
"""rostest check for messenger_preempt.test: the sender (dave) gives the names (receiver carol)
and the message on the page, HOMER drives to carol's first location; 12 s into the route the
receiver's face is seen: the navigation is cancelled before the goal is reached (move_base
preempted), HOMER asks yes/no, carol answers yes, the message is given there."""
import json
import math
import threading
import time
import unittest
import urllib.request

import rospy
import rostest
from sigma_robot.supervisor.geometry import yaw_of
from geometry_msgs.msg import Point
from nav_msgs.msg import Odometry
from std_msgs.msg import String

from sigma_robot.msg import FaceDetection, FaceDetections, PersonClusters

GOAL = (14.0, 7.5)        # carol's first location (worlds/office_people.yaml)


class PreemptCheck(unittest.TestCase):
    def test_receiver_met_on_the_way(self):
        rospy.init_node('messenger_preempt_check')
        ev, res, st = [], [], {'url': None, 'pose': None}
        lock = threading.Lock()

        def on_event(m):
            with lock:
                ev.append(json.loads(m.data))
        rospy.Subscriber('messenger/event', String, on_event, queue_size=50)
        rospy.Subscriber('messenger/result', String, lambda m: res.append(json.loads(m.data)))
        rospy.Subscriber('screen/url', String, lambda m: st.update(url=m.data))
        rospy.Subscriber('/ground_truth/odom', Odometry, lambda m: st.update(
            pose=(m.pose.pose.position.x, m.pose.pose.position.y, yaw_of(m.pose.pose.orientation))),
            queue_size=1)
        truth = rospy.Publisher('/sim/people', PersonClusters, queue_size=2)
        faces = rospy.Publisher('faces', FaceDetections, queue_size=2)
        press = rospy.Publisher('screen/press', String, queue_size=5)
        answers = {'sender_name': 'dave', 'receiver_name': 'carol',
                   'message': 'Meeting moved to 3 pm.', 'yes_no': 'yes'}
        answered, t_nav, t_met = set(), None, None
        deadline = time.time() + 200         # the first run solves the policy (~10-40 s)
        while not res and time.time() < deadline:
            kinds = [e['kind'] for e in list(ev)]
            if t_nav is None and 'navigate' in kinds:
                t_nav = time.time()
            if t_nav is not None and t_met is None and time.time() - t_nav > 12:
                t_met = time.time()
                # the receiver 0.8 m in front of the robot (mock_stack slides to the goal
                # keeping its heading: ~1 m more before the cancel)
                p = st['pose']
                met_at = Point(p[0] + 0.8 * math.cos(p[2]), p[1] + 0.8 * math.sin(p[2]), 0.0)
            if t_met is not None:     # the simulator's truth, for judging the delivery
                truth.publish(PersonClusters(positions=[met_at], weights=[1.0]))
            # the face: the sender at home until the route starts, the receiver once met
            if t_nav is None or t_met is not None:
                m = FaceDetections()
                m.faces.append(FaceDetection(score=0.9))
                faces.publish(m)
            else:
                faces.publish(FaceDetections())
            q = None
            if st['url']:
                try:
                    q = json.loads(urllib.request.urlopen(st['url'] + 'state', timeout=1)
                                   .read()).get('question')
                except (OSError, ValueError):
                    q = None
            if q and q['id'] not in answered:
                kind = q['id'].split('_', 1)[1]
                if kind != 'yes_no' or t_met is not None:
                    answered.add(q['id'])
                    press.publish(String(json.dumps({'id': q['id'], 'kind': q['kind'],
                                                     'value': answers[kind]})))
            time.sleep(0.2)
        self.assertTrue(res, 'no messenger/result within 200 s; events %s' % ev)
        kinds = [e['kind'] for e in ev]
        self.assertIsNotNone(t_met, kinds)
        self.assertIn('nav_cancel', kinds)
        i_nav, i_cancel = kinds.index('navigate'), kinds.index('nav_cancel')
        self.assertEqual(ev[i_nav]['goal'][:2], list(GOAL))
        self.assertLess(i_nav, i_cancel)
        asks = [e['question'] for e in ev[i_cancel:] if e['kind'] == 'ask']
        self.assertEqual(asks[:1], ['yes_no'], ev[i_cancel:])
        self.assertIn('give_message', kinds[i_cancel:])
        # cancelled on the way: the robot stopped well before carol's location
        self.assertGreater(math.hypot(st['pose'][0] - GOAL[0], st['pose'][1] - GOAL[1]), 1.5,
                           st['pose'])
        self.assertNotIn('nav_result', [k for k in kinds[i_nav:i_cancel]])
        self.assertEqual(res[0]['locations_tried'], 1)
        self.assertEqual(res[0]['questions'], 4, res[0])
        self.assertTrue(res[0]['right_person'], (res[0], st['pose'], met_at))


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'messenger_preempt', PreemptCheck)
