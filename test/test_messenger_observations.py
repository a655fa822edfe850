"""The messenger's 1-Hz observation mapping (issue 15 item 2): each POMDP observation variable
and each MS-MDP state variable from the behaviours' outputs."""
import os
import unittest

from sigma_robot.messenger_observations import DEFAULT, MsmdpState, Outputs, pomdp_observation
from sigma_robot.messenger_people import PeopleDatabase
from sigma_robot.supervisor.navigate import NavResult

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REACHED = NavResult(True, 'reached', '', 30.0)
ABORTED = NavResult(False, 'aborted', 'no path', 5.0)
TIMEOUT = NavResult(False, 'timeout', '', 120.0)


def changed(action, **kw):
    z = pomdp_observation(action, Outputs(**kw))
    return dict((k, v) for k, v in z.items() if DEFAULT[k] != v)


class PomdpObservationTest(unittest.TestCase):
    def test_fv_always(self):
        self.assertEqual(changed('W', face_visible=True), {'fv': 'true'})
        self.assertEqual(changed('N', face_visible=True), {'fv': 'true'})
        self.assertEqual(changed('W'), {})

    def test_names_and_message(self):
        self.assertEqual(changed('ASN', answers=[('sender_name', 'dave')]),
                         {'sn': 'name', 'rsp': 'other'})
        self.assertEqual(changed('ARN', answers=[('receiver_name', 'alice')]),
                         {'rn': 'name', 'rsp': 'other'})
        self.assertEqual(changed('AM', answers=[('message', 'lunch at 1')]),
                         {'omsg': 'true', 'rsp': 'other'})
        # a missing (empty) answer is a response, but no name
        self.assertEqual(changed('ASN', answers=[('sender_name', '')]), {'rsp': 'other'})
        # the wrong field for the question: no name either
        self.assertEqual(changed('ARN', answers=[('sender_name', 'dave')]), {'rsp': 'other'})
        # only the running action's behaviour reports: a name typed while navigating is not sn
        self.assertEqual(changed('N', answers=[('sender_name', 'dave')]), {})

    def test_rsp_yes_no(self):
        self.assertEqual(changed('C', answers=[('yes_no', 'yes')]), {'rsp': 'yes'})
        self.assertEqual(changed('C', answers=[('yes_no', 'no')]), {'rsp': 'no'})
        self.assertEqual(changed('C', answers=[('message', 'x')]), {'rsp': 'other'})
        self.assertEqual(changed('C'), {})
        self.assertEqual(changed('W', answers=[('yes_no', 'yes')]), {})

    def test_navigator_flags(self):
        self.assertEqual(changed('N', nav=REACHED), {'oal': 'true'})
        self.assertEqual(changed('N', nav=ABORTED), {'olu': 'true'})
        self.assertEqual(changed('N', nav=TIMEOUT), {})     # neither: points to `lost`
        self.assertEqual(changed('N'), {})                  # still running
        self.assertEqual(changed('L', nav=REACHED), {})

    def test_location(self):
        self.assertEqual(changed('GNG', goal='val'), {'loc': 'val'})
        self.assertEqual(changed('GNG', goal='nomore'), {'loc': 'nomore'})
        self.assertEqual(changed('N', goal='val'), {})

    def test_bad_input(self):
        with self.assertRaisesRegex(ValueError, 'unknown answer kind'):
            Outputs(answers=[('colour', 'red')])
        with self.assertRaisesRegex(ValueError, 'goal must be'):
            Outputs(goal='loc1')


class MsmdpStateTest(unittest.TestCase):
    def setUp(self):
        self.m = MsmdpState(PeopleDatabase.load(os.path.join(REPO, 'worlds',
                                                             'office_people.yaml')))

    def test_person_close_is_filtered(self):
        # Bayes filter: predict p*0.9 + (1-p)*0.2, face likelihoods 0.9 / 0.05
        s = self.m.update(Outputs(face_visible=True))
        self.assertAlmostEqual(self.m.p_close, 0.2 * 0.9 / (0.2 * 0.9 + 0.8 * 0.05))  # 0.818
        self.assertEqual(s['person_close'], 'true')
        s = self.m.update(Outputs(face_visible=True))
        self.assertGreater(self.m.p_close, 0.98)
        p = self.m.p_close * 0.9 + (1 - self.m.p_close) * 0.2
        s = self.m.update(Outputs())                 # a miss weighs 0.1 against 0.95
        self.assertAlmostEqual(self.m.p_close, p * 0.1 / (p * 0.1 + (1 - p) * 0.95))
        self.assertEqual(s['person_close'], 'false')
        s = self.m.update(Outputs())
        self.assertLess(self.m.p_close, 0.11)

    def test_dialogue_variables(self):
        s = self.m.update(Outputs(answers=[('receiver_name', 'alice')]))
        self.assertEqual(s['receiver_name'], 'none')            # the form's order
        self.assertEqual(s['voice_heard'], 'true')
        s = self.m.update(Outputs(answers=[('sender_name', 'dave')]))
        self.assertEqual(s['sender_name'], 'p4')
        s = self.m.update(Outputs(answers=[('receiver_name', 'alice')]))
        self.assertEqual(s['receiver_name'], 'p1')
        s = self.m.update(Outputs(answers=[('message', 'hi')], called=True))
        self.assertEqual((s['has_message'], s['called_homer']), ('yes', 'true'))
        s = self.m.update(Outputs())
        self.assertEqual((s['voice_heard'], s['called_homer']), ('false', 'false'))
        self.m.delivered()
        self.assertEqual(self.m.s['has_message'], 'given')
        s = self.m.update(Outputs())
        self.assertEqual((s['has_message'], s['sender_name']), ('no', 'none'))

    def test_navigation_variables(self):
        s = self.m.update(Outputs(goal='val'))
        self.assertEqual(s['has_location'], 'true')
        s = self.m.update(Outputs(), driving=True)
        self.assertEqual(s['at_location'], 'false')
        s = self.m.update(Outputs(nav=REACHED))
        self.assertEqual(s['at_location'], 'true')
        s = self.m.update(Outputs(answers=[('yes_no', 'no')]))
        self.assertEqual((s['yes_no'], s['receiver_unreachable']), ('no', 'true'))
        self.assertEqual((s['has_location'], s['at_location']), ('false', 'false'))
        s = self.m.update(Outputs(goal='val'))                  # the next location
        self.assertEqual((s['yes_no'], s['receiver_unreachable'], s['at_location']),
                         ('none', 'false', 'false'))
        s = self.m.update(Outputs(nav=ABORTED))
        self.assertEqual((s['location_unreachable'], s['at_location']), ('true', 'false'))
        s = self.m.update(Outputs(goal='nomore'))
        self.assertEqual((s['has_location'], s['location_unreachable']), ('false', 'false'))

    def test_battery_and_pose(self):
        s = self.m.update(Outputs(battery=0.15, std_xy=0.9))
        self.assertEqual((s['battery_low'], s['uncertain_location']), ('true', 'true'))
        s = self.m.update(Outputs())                            # no news: unchanged
        self.assertEqual((s['battery_low'], s['uncertain_location']), ('true', 'true'))
        s = self.m.update(Outputs(battery=0.8, std_xy=0.1))
        self.assertEqual((s['battery_low'], s['uncertain_location']), ('false', 'false'))
        self.assertEqual(len(s), 13)


if __name__ == '__main__':
    unittest.main()
