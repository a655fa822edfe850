#!/usr/bin/python3
"""rostest check for supervisor_waiter.test."""
import json
import os
import threading
import unittest

import rosnode
import rospy
import rostest
from std_msgs.msg import Float32, String

from sigma_robot.supervisor import waiter_fsa
from sigma_robot.supervisor.browser import headless_chromium
from sigma_robot.testing import CollectingTest

U = waiter_fsa.UTTERANCES


class WaiterCheck(CollectingTest, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('supervisor_waiter_check')
        cls.lock = threading.RLock()
        cls.states, cls.events, cls.answers, cls.urls = [], [], [], []
        rospy.Subscriber('waiter/state', String, lambda m: cls._add(cls.states, m.data))
        rospy.Subscriber('waiter/event', String, lambda m: cls._add(cls.events, json.loads(m.data)))
        rospy.Subscriber('screen/answer', String, lambda m: cls._add(cls.answers, json.loads(m.data)))
        rospy.Subscriber('screen/url', String, lambda m: cls._add(cls.urls, m.data))
        cls.tray = rospy.Publisher('tray/level', Float32, queue_size=2, latch=True)

    def said(self):
        with self.lock:
            return [e['text'] for e in self.events if e['kind'] == 'say']

    def test_task(self):
        from selenium.webdriver.common.by import By
        self.assertTrue(self.wait(lambda: 'start' in self.states, 40), 'waiter never started')
        self.tray.publish(Float32(0.6))
        self.assertTrue(self.wait(lambda: 'serving' in self.states, 30), self.states)
        self.assertIn(U['offer'], self.said())
        goal = [e for e in self.events if e['kind'] == 'goal'][0]
        self.assertTrue(goal['people'])
        self.assertLess(abs(goal['target'][0] - 5.0) + abs(goal['target'][1] - 3.0), 0.6)
        # the page: face shown, the question asked, a click on "yes"
        self.assertTrue(self.wait(lambda: self.urls, 5))
        browser = headless_chromium()
        try:
            browser.get(self.urls[-1])
            el = lambda i: browser.find_element(By.ID, i)
            self.assertTrue(self.wait(lambda: el('yes').is_displayed(), 10))
            self.assertEqual(el('question-text').text, U['offer'])
            self.assertEqual(el('robot-state').text, 'state: serving')
            self.assertEqual(browser.execute_script(
                'const i = document.getElementById("face"); return i.complete && i.naturalWidth;'),
                320)
            self.assertEqual(el('face').get_attribute('data-expression'), 'happy')
            shot = os.path.join(os.environ.get('ROS_HOME', '/tmp'), 'waiter_screen.png')
            browser.save_screenshot(shot)
            el('yes').click()
            self.assertTrue(self.wait(lambda: any(a['value'] == 'yes' for a in self.answers), 10))
            self.assertTrue(self.wait(lambda: U['help_yourself'] in self.said(), 10))
            self.assertTrue(self.wait(lambda: not el('yes').is_displayed(), 10))
        finally:
            browser.quit()
        # the tray empties: go home and dock; kill the supervisor while it docks
        self.tray.publish(Float32(0.0))
        self.assertTrue(self.wait(lambda: 'go_to_base' in self.states, 30), self.states)
        self.assertIn(U['no_food'], self.said())
        n = len(self.states)
        rosnode.kill_nodes(['/waiter'])
        self.assertTrue(self.wait(lambda: len(self.states) > n and
                                  self.states[n] == 'go_to_base', 40),
                        'respawned supervisor did not resume in go_to_base: %s' % self.states[n:])
        self.assertTrue(self.wait(lambda: self.states[-1] == 'start', 60), self.states)
        docks = [e for e in self.events if e['kind'] == 'dock']
        self.assertTrue(docks[-1]['success'], docks)
        self.assertEqual(docks[-1]['stages'], ['approach', 'localize', 'final'])
        self.assertLess(docks[-1]['error_m'], 0.01)


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'supervisor_waiter', WaiterCheck)
