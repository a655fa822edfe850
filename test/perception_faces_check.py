#!/usr/bin/python3
"""rostest check of perception_faces.test: detected faces against the simulator's truth."""
import math
import threading
import unittest

import rospy
import rostest
from sigma_robot.msg import FaceDetections

from sigma_robot.testing import CollectingTest


class FacesCheck(CollectingTest, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('perception_faces_check')
        cls.lock = threading.Lock()
        cls.faces, cls.truth = [], []
        rospy.Subscriber('faces', FaceDetections, lambda m: cls._add(cls.faces, m))
        rospy.Subscriber('/sim/faces', FaceDetections, lambda m: cls._add(cls.truth, m))

    def test_faces_match_the_truth(self):
        self.assertTrue(self.wait(lambda: len(self.faces) >= 10, 40),
                        'fewer than 10 faces messages in 40 s')
        with self.lock:
            faces, truth = list(self.faces), {m.header.stamp: m for m in self.truth}
        paired = [(f, truth[f.header.stamp]) for f in faces if f.header.stamp in truth]
        self.assertGreater(len(paired), 5)
        for det, tru in paired:
            self.assertEqual(det.header.frame_id, tru.header.frame_id)
            self.assertEqual(len(tru.faces), 2, 'two faces are visible, the third is turned away')
            self.assertEqual(len(det.faces), 2, 'detected %s, true %s' % (det.faces, tru.faces))
            for d in det.faces:
                err = min(math.dist((d.position.x, d.position.y, d.position.z),
                                    (t.position.x, t.position.y, t.position.z)) for t in tru.faces)
                self.assertLess(err, 0.15)
                self.assertGreater(d.score, 0.5)
                self.assertGreater(d.box.width, 5)


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'perception_faces_check', FacesCheck)
