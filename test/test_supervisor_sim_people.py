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


if __name__ == '__main__':
    unittest.main()
