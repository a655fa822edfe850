"""Simulated people: they answer only when the robot faces them at conversation distance, after
a delay, with seeded yes/no/missing answers, and take food after a yes."""
import math
import unittest

from sigma_robot.supervisor.sim_people import NAMES, SimPeople

Q = {'id': 'offer-1', 'kind': 'yes_no', 'text': 'Would you like an appetizer?'}


def run(sp, robot, people, q, t0=0.0, t1=10.0, serving=True):
    out, t = [], t0
    while t <= t1:
        out += sp.step(t, robot, people, q, serving)
        t += 0.1
    return out


class SimPeopleTest(unittest.TestCase):
    def test_facing(self):
        sp = SimPeople()
        self.assertEqual(sp.facing_person((0, 0, 0), [(3, 0), (1.2, 0.3)]), 1)
        self.assertIsNone(sp.facing_person((0, 0, math.pi), [(1.2, 0.3)]))   # behind it
        self.assertIsNone(sp.facing_person((0, 0, 0), [(2.5, 0)]))           # too far

    def test_answers_only_when_faced(self):
        sp = SimPeople(seed=1, p_missing=0.0, p_yes=1.0, p_take=1.0)
        self.assertEqual(run(sp, (0, 0, math.pi), [(1.0, 0)], Q), [])
        out = run(sp, (0, 0, 0), [(1.0, 0)], Q)
        self.assertEqual(out[0], ('answer', {'id': 'offer-1', 'kind': 'yes_no', 'value': 'yes'}))
        self.assertEqual(out[1], ('take', 0.1))
        self.assertEqual(run(sp, (0, 0, 0), [(1.0, 0)], Q, 10, 20), [])      # answered once

    def test_reaction_delay(self):
        sp = SimPeople(seed=2, p_missing=0.0, reaction=(2.0, 2.0))
        t_answer = None
        t = 0.0
        while t_answer is None and t < 5:
            if sp.step(t, (0, 0, 0), [(1, 0)], Q):
                t_answer = t
            t += 0.1
        self.assertAlmostEqual(t_answer, 2.0, delta=0.11)

    def test_seeded_statistics(self):
        def answers(seed):
            vals = []
            for i in range(400):
                sp = SimPeople(seed=seed * 1000 + i)
                out = run(sp, (0, 0, 0), [(1, 0)], dict(Q, id='q%d' % i), t1=4.0)
                a = [v['value'] for k, v in out if k == 'answer']
                vals.append(a[0] if a else None)
            return vals
        a = answers(1)
        self.assertEqual(a, answers(1))                     # same seed, same people
        self.assertNotEqual(a, answers(2))
        self.assertAlmostEqual(a.count(None) / 400.0, 0.15, delta=0.05)
        self.assertAlmostEqual(a.count('yes') / 400.0, 0.85 * 0.75, delta=0.07)

    def test_names_sometimes_wrong(self):
        wrong = 0
        for i in range(300):
            sp = SimPeople(seed=i, p_missing=0.0)
            out = run(sp, (0, 0, 0), [(5, 5), (1, 0)], {'id': 'n', 'kind': 'name'}, t1=4.0)
            wrong += out[0][1]['value'] != NAMES[1]
        self.assertAlmostEqual(wrong / 300.0, 0.1, delta=0.05)

    def test_stealing_while_driving(self):
        sp = SimPeople(seed=3, steal_rate=0.5)
        out = run(sp, (0, 0, 0), [(1.0, 0.5)], None, t1=20.0, serving=False)
        self.assertGreater(sum(1 for k, _ in out if k == 'take'), 3)
        sp = SimPeople(seed=3, steal_rate=0.5)
        self.assertEqual(run(sp, (0, 0, 0), [(5.0, 5.0)], None, t1=20.0, serving=False), [])

    def test_stepping_in_front(self):
        """A standing person within 3 m ahead of the driving robot walks to 1 m ahead of it."""
        def drive(sp, people, serving=False, t0=0.0, t1=10.0, r=0.5, heading=0.0):
            fired, t = [], t0
            while t <= t1 + 1e-9:     # the robot drives around a circle at 0.5 m/s (r = 0.5 m)
                robot = (r * math.cos(t), r * math.sin(t), heading)
                for kind, value in sp.step(t, robot, people, None, serving):
                    if kind == 'step_in':
                        fired.append((t, robot, value))
                t += 0.1
            return fired
        kw = dict(seed=4, steal_rate=0.0, step_in_rate=2.0, step_in_cooldown=60.0)
        # Driving with a person 2 m ahead-left: fires within a few seconds, 1 m ahead.
        sp = SimPeople(**kw)
        fired = drive(sp, [(2.0, 1.0)])
        self.assertEqual(len(fired), 1)                        # cooldown 60 s: once in 10 s
        t, robot, value = fired[0]
        self.assertLess(t, 3.0)
        self.assertEqual(value['index'], 0)
        self.assertAlmostEqual(value['goals'][0][0], robot[0] + 1.0, places=9)
        self.assertAlmostEqual(value['goals'][0][1], robot[1], places=9)
        self.assertEqual((value['speed'], value['wait']), (0.8, 6.0))
        self.assertEqual(sp.log, [(t, 'step_in', 0)])
        # ... on the robot's heading (heading 90 deg: 1 m along +y).
        sp = SimPeople(**kw)
        t, robot, value = drive(sp, [(-1.0, 2.0)], heading=math.pi / 2)[0]
        self.assertEqual(value['index'], 0)
        self.assertAlmostEqual(value['goals'][0][0], robot[0], places=9)
        self.assertAlmostEqual(value['goals'][0][1], robot[1] + 1.0, places=9)
        # Never while serving, standing still, with the person behind, beyond 3 m or a walker.
        self.assertEqual(drive(SimPeople(**kw), [(2.0, 1.0)], serving=True), [])
        self.assertEqual(drive(SimPeople(**kw), [(2.0, 1.0)], r=0.0), [])
        self.assertEqual(drive(SimPeople(**kw), [(-1.5, 0.5)]), [])
        self.assertEqual(drive(SimPeople(**kw), [(4.0, 0.0)]), [])
        self.assertEqual(drive(SimPeople(standing=[1], **kw), [(2.0, 1.0)]), [])
        self.assertEqual(drive(SimPeople(**dict(kw, step_in_rate=0.0)), [(2.0, 1.0)]), [])
        # The nearest of two; the next one no sooner than the cooldown after it.
        sp = SimPeople(**dict(kw, step_in_cooldown=20.0))
        fired = drive(sp, [(2.5, 0.5), (1.5, -0.5)], t1=45.0)
        self.assertEqual([v['index'] for _, _, v in fired], [1, 1, 1])
        self.assertGreaterEqual(fired[1][0] - fired[0][0], 20.0 - 1e-9)
        self.assertLess(fired[1][0] - fired[0][0], 23.0)
        self.assertGreaterEqual(fired[2][0] - fired[1][0], 20.0 - 1e-9)
        # One at a time: none while a walk is under way (here: the person does not come home).
        sp = SimPeople(**dict(kw, step_in_cooldown=0.0))
        drive(sp, [(2.0, 1.0), (2.0, -1.0)], t1=0.5)
        self.assertIsNotNone(sp.walk)
        who = sp.walk['index']
        away = [(2.0, 1.0), (2.0, -1.0)]
        away[who] = (0.0, 5.0)      # it is out walking
        self.assertEqual(drive(sp, away, t0=0.6, t1=20.0), [])
        # A refused walk (a walker): that person is never chosen again.
        sp = SimPeople(**dict(kw, step_in_cooldown=0.0))
        drive(sp, [(2.0, 1.0)], t1=3.0)
        sp.step_in_result(False, walker=True)
        self.assertIsNone(sp.walk)
        self.assertEqual(drive(sp, [(2.0, 1.0)], t0=3.1, t1=20.0), [])

    def test_step_in_rate_and_seed(self):
        """Fires at ~step_in_rate per second of eligible time (seeded)."""
        def count(seed, rate=0.1, t1=2000.0):
            sp = SimPeople(seed=seed, steal_rate=0.0, step_in_rate=rate, step_in_cooldown=0.0,
                           step_in_wait=0.0, step_in_speed=100.0)
            n, t = 0, 0.0
            while t <= t1:
                robot = (0.5 * math.cos(t), 0.5 * math.sin(t), 0.0)
                n += sum(1 for k, _ in sp.step(t, robot, [(2.0, 0.0)], None, False)
                         if k == 'step_in')
                t += 0.1
            return n
        n = count(5)
        self.assertEqual(n, count(5))
        self.assertAlmostEqual(n / 2000.0, 0.1, delta=0.025)
        self.assertAlmostEqual(count(6, rate=0.02) / 2000.0, 0.02, delta=0.008)

    def test_step_in_leaves_answers_alone(self):
        """The step-in draws do not change the answers' random sequence."""
        a = run(SimPeople(seed=7), (0, 0, 0), [(1, 0)], Q, t1=4.0)
        b = run(SimPeople(seed=7, step_in_rate=5.0), (0, 0, 0), [(1, 0)], Q, t1=4.0)
        self.assertEqual(a, b)


if __name__ == '__main__':
    unittest.main()
