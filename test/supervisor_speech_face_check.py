#!/usr/bin/python3
"""rostest check for supervisor_speech_face.test."""
import os
import threading
import unittest

import actionlib
import numpy as np
import rospy
import rostest
from sensor_msgs.msg import Image
from std_msgs.msg import Bool, String

from sigma_robot.msg import SayAction, SayGoal
from sigma_robot.supervisor.speech import wav_duration
from sigma_robot.testing import CollectingTest


def pixels(m):
    return np.frombuffer(m.data, np.uint8).reshape(m.height, m.width, 3).astype(int)


class SpeechFaceCheck(CollectingTest, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('supervisor_speech_face_check')
        cls.lock = threading.Lock()
        cls.images, cls.utterances, cls.states = [], [], []
        rospy.Subscriber('face/image', Image, lambda m: cls._add(cls.images, m))
        rospy.Subscriber('speech/utterance', String, lambda m: cls._add(cls.utterances, m.data))
        rospy.Subscriber('face/state', String, lambda m: cls._add(cls.states, m.data))
        cls.say = actionlib.SimpleActionClient('say', SayAction)
        assert cls.say.wait_for_server(rospy.Duration(20)), 'no say action server'

    def test_1_one_wav_per_utterance(self):
        texts = ['Would you like an appetizer?', 'I have no food left!']
        for t in texts:
            self.say.send_goal_and_wait(SayGoal(text=t, expression='happy'), rospy.Duration(20))
            r = self.say.get_result()
            self.assertTrue(r.success, r.message)
            self.assertTrue(os.path.exists(r.wav_path))
            self.assertAlmostEqual(wav_duration(r.wav_path), r.duration, places=3)
            self.assertGreater(r.duration, 0.5)
            with open(r.wav_path[:-4] + '.txt') as f:
                self.assertEqual(f.read().strip(), t)
        folder = rospy.get_param('/speech/wav_dir')
        self.assertEqual(sorted(f for f in os.listdir(folder) if f.endswith('.wav')),
                         ['0000.wav', '0001.wav'])
        self.assertTrue(self.wait(lambda: texts[0] in self.utterances and
                                  texts[1] in self.utterances, 5))
        self.assertTrue(self.wait(lambda: 'happy' in self.states, 5))   # goal's expression

    def test_2_face_changes_expression(self):
        pub = rospy.Publisher('face/expression', String, queue_size=2, latch=True)
        frames = {}
        for e in ('sad', 'angry'):
            pub.publish(String(e))
            self.assertTrue(self.wait(lambda: self.states and self.states[-1] == e, 5))
            n = len(self.images)
            self.assertTrue(self.wait(lambda: len(self.images) >= n + 2, 5))
            with self.lock:
                frames[e] = pixels(self.images[-1])
        changed = (np.abs(frames['sad'] - frames['angry']).sum(axis=2) > 60).sum()
        self.assertGreater(changed, 150)

    def test_3_mouth_moves_while_speaking(self):
        busy = rospy.Publisher('speech/speaking', Bool, queue_size=2, latch=True)
        busy.publish(Bool(True))
        rospy.sleep(0.5)
        n = len(self.images)
        self.assertTrue(self.wait(lambda: len(self.images) >= n + 8, 5))
        with self.lock:
            frames = [pixels(m) for m in self.images[n:n + 8]]
        busy.publish(Bool(False))
        diffs = [(np.abs(a - b).sum(axis=2) > 60).sum() for a, b in zip(frames, frames[1:])]
        self.assertGreater(max(diffs), 100)


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'supervisor_speech_face', SpeechFaceCheck)
