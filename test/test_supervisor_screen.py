"""The robot's web page in a real browser (headless Chromium via Selenium): the page shows the
face, state, utterance and FSA pushed by the supervisor, and its buttons/forms reach it."""
import json
import time
import unittest
import urllib.request

from sigma_robot.supervisor.browser import headless_chromium
from sigma_robot.supervisor.screen import Screen

FSA = {'states': ['a', 'b'], 'edges': [['a', 'b', 'go']]}


def wait_for(cond, timeout=10.0):
    t = time.time() + timeout
    while time.time() < t:
        v = cond()
        if v:
            return v
        time.sleep(0.05)
    return cond()


class ScreenTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.screen = Screen(port=0, fsa=FSA).start()
        cls.browser = headless_chromium()
        cls.browser.get(cls.screen.url)
        cls.by = __import__('selenium.webdriver.common.by', fromlist=['By']).By

    @classmethod
    def tearDownClass(cls):
        cls.browser.quit()
        cls.screen.stop()

    def el(self, id_):
        return self.browser.find_element(self.by.ID, id_)

    def test_1_face_and_state(self):
        self.assertTrue(wait_for(lambda: self.el('connection').text == 'connected'))
        self.screen.update(robot_state='b', utterance='Hello there', expression='happy')
        self.assertTrue(wait_for(lambda: self.el('utterance').text == 'Hello there'))
        self.assertEqual(self.el('robot-state').text, 'state: b')
        img = self.el('face')
        self.assertTrue(wait_for(lambda: img.get_attribute('data-expression') == 'happy'))
        self.assertTrue(wait_for(lambda: self.browser.execute_script(
            'const i = arguments[0]; return i.complete && i.naturalWidth;', img) == 320))
        cur = self.browser.find_elements(self.by.CSS_SELECTOR, '#fsa g.current')
        self.assertEqual([c.get_attribute('data-state') for c in cur], ['b'])

    def test_2_yes_no(self):
        self.screen.answers()
        self.assertFalse(self.el('yes').is_displayed())       # no question: no buttons
        self.screen.ask('q1', 'Would you like an appetizer?')
        self.assertTrue(wait_for(lambda: self.el('yes').is_displayed()))
        self.assertEqual(self.el('question-text').text, 'Would you like an appetizer?')
        self.el('yes').click()
        got = wait_for(lambda: self.screen.answers())
        self.assertEqual([(a['id'], a['kind'], a['value']) for a in got], [('q1', 'yes_no', 'yes')])
        self.el('no').click()
        got = wait_for(lambda: self.screen.answers())
        self.assertEqual(got[0]['value'], 'no')

    def test_3_forms(self):
        self.screen.ask('q2', 'What is your name?', kind='name')
        self.assertTrue(wait_for(lambda: self.el('name-input').is_displayed()))
        self.assertFalse(self.el('yes').is_displayed())
        self.el('name-input').send_keys('Pantelis')
        self.el('name-submit').click()
        got = wait_for(lambda: self.screen.answers())
        self.assertEqual([(a['id'], a['kind'], a['value']) for a in got], [('q2', 'name', 'Pantelis')])
        self.screen.ask('q3', 'Your message?', kind='message')
        self.assertTrue(wait_for(lambda: self.el('message-input').is_displayed()))
        self.el('message-input').send_keys('Lunch at noon')
        self.el('message-submit').click()
        got = wait_for(lambda: self.screen.answers())
        self.assertEqual(got[0]['value'], 'Lunch at noon')

    def test_4_http_and_bad_input(self):
        st = json.loads(urllib.request.urlopen(self.screen.url + 'state').read())
        self.assertEqual(st['fsa'], FSA)
        with self.assertRaises(urllib.error.HTTPError) as c:
            urllib.request.urlopen(self.screen.url + 'face.png?e=confused')
        self.assertEqual(c.exception.code, 400)
        self.screen.press('{"type": "answer", "kind": "yes_no", "value": "maybe"}')
        self.assertIn('maybe', self.screen.errors[-1])
        self.assertEqual(self.screen.answers(), [])
        self.assertRaises(ValueError, self.screen.ask, 'q', 'x', kind='colour')


if __name__ == '__main__':
    unittest.main()
