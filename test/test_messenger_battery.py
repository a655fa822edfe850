"""HOMER's simulated battery (issue 15 item 3): the drain per second and per metre, charging at
home, bad input; the MS-MDP goes home when the battery runs low mid-route, charges, and then
delivers (in-process mock)."""
import os
import unittest

from sigma_robot.messenger_battery import Battery
from sigma_robot.messenger_executive import MsmdpExecutive
from sigma_robot.messenger_mock import MockMessengerWorld
from sigma_robot.messenger_observations import MsmdpState, Outputs
from sigma_robot.messenger_people import PeopleDatabase
from sigma_robot.messenger_scenario import collapse
from sigma_robot.msmdp import MessengerMsmdp

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class BatteryTest(unittest.TestCase):
    def test_drain_per_second_and_metre(self):
        b = Battery(1.0, drain_per_s=0.01, drain_per_m=0.1)
        self.assertAlmostEqual(b.update(0.0, (0.0, 0.0)), 1.0)
        self.assertAlmostEqual(b.update(10.0, (3.0, 4.0)), 1.0 - 0.1 - 0.5)   # 10 s, 5 m
        self.assertAlmostEqual(b.distance, 5.0)
        self.assertAlmostEqual(b.update(20.0, None), 0.4 - 0.1)                # standing, no pose
        self.assertAlmostEqual(b.update(1000.0, (3.0, 4.0)), 0.0)              # empty, not < 0

    def test_charging_at_home(self):
        b = Battery(0.1, drain_per_s=0.01, drain_per_m=0.1, charge_per_s=0.05)
        b.update(0.0, (1.0, 1.0))
        self.assertAlmostEqual(b.update(4.0, (1.0, 1.0), charging=True), 0.3)
        self.assertAlmostEqual(b.update(100.0, (1.0, 1.0), charging=True), 1.0)  # full, not > 1

    def test_bad_input_named(self):
        with self.assertRaisesRegex(ValueError, 'initial level 1.5'):
            Battery(1.5)
        with self.assertRaisesRegex(ValueError, 'drains must be >= 0'):
            Battery(1.0, drain_per_m=-1)

    def test_battery_low_hysteresis(self):
        m = MsmdpState()
        seq = [(0.5, 'false'), (0.19, 'true'), (0.3, 'true'), (0.49, 'true'), (0.5, 'false'),
               (0.21, 'false')]
        for level, low in seq:
            self.assertEqual(m.update(Outputs(battery=level))['battery_low'], low, level)

    def test_msmdp_goes_home_when_low_then_delivers(self):
        db = PeopleDatabase.load(os.path.join(REPO, 'worlds', 'office_people.yaml'))
        bat = Battery(0.25, drain_per_s=0.001, drain_per_m=0.01)
        w = MockMessengerWorld(db, 'dave', 'carol', seed=1, receiver_at=2, battery=bat)
        ex = MsmdpExecutive(MessengerMsmdp.load(os.path.join(REPO, 'models', 'messenger')), w, db)
        res = ex.run(1200)
        self.assertTrue(res['right_person'], res)
        nav = collapse([e['action'][0] for e in ex.timeline])
        self.assertEqual(nav, ['wait', 'get_new_goal', 'navigate', 'wait', 'get_new_goal',
                               'navigate', 'go_home', 'navigate', 'wait'])
        low = [e['t'] for e in ex.timeline if e['state'].get('battery_low') == 'true']
        first_home = next(e['t'] for e in ex.timeline if e['action'][0] == 'go_home')
        self.assertEqual(first_home, low[0])             # goes home the second it is low
        # it reached home (the charger) and stood there while charging
        at_home = [p for p in w.path if abs(p[1] - db.home[0]) < 0.01 and
                   abs(p[2] - db.home[1]) < 0.01 and low[0] < p[0] <= low[-1] + 1]
        self.assertGreater(len(at_home), 20)
        self.assertGreaterEqual(bat.level, 0.2)
        self.assertGreater(bat.distance, 25.0)           # home -> 1st -> (part of) 2nd -> home -> 2nd


if __name__ == '__main__':
    unittest.main()
