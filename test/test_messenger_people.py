"""The messenger's people database and location generator (issue 15 item 1)."""
import math
import os
import tempfile
import unittest

from sigma_robot.messenger_people import (LikelyPlaces, LocationGenerator, PeopleDatabase,
                                          PeopleError)

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OFFICE = os.path.join(REPO, 'worlds', 'office_people.yaml')


class PeopleTest(unittest.TestCase):
    def setUp(self):
        self.db = PeopleDatabase.load(OFFICE)

    def test_office_table(self):
        self.assertEqual(self.db.names(), ['alice', 'bob', 'carol', 'dave'])
        for p in self.db.people:
            self.assertEqual(len(p.locations), 2)
            for x, y, _ in p.locations:           # inside the office's 18.4 x 20 m
                self.assertTrue(0.5 < x < 18.0 and 0.5 < y < 19.5, (p.name, x, y))
            self.assertIn('shirt', p.appearance)
        self.assertEqual(self.db.symbol('carol'), 'p3')
        self.assertEqual(self.db.symbol(None), 'none')
        self.assertAlmostEqual(self.db.home[2], math.pi)

    def test_next_goal_then_no_more(self):
        gen = LocationGenerator(self.db)
        gen.start('bob')
        self.assertEqual(gen.next_goal()[:2], (12.0, 3.0))
        gen.navigation_ended(True)
        self.assertEqual(gen.next_goal()[:2], (4.0, 17.0))
        gen.navigation_ended(True)
        self.assertIsNone(gen.next_goal())          # "no more": both reached
        self.assertIsNone(gen.next_goal())
        self.assertEqual(gen.tried, [0, 1])
        gen.start('bob')                            # a new message: all untried again
        self.assertEqual(gen.next_goal()[:2], (12.0, 3.0))

    def test_unreached_location_retried_after_the_others(self):
        gen = LocationGenerator(self.db, attempts=2)
        gen.start('bob')
        self.assertEqual(gen.next_goal()[:2], (12.0, 3.0))
        gen.navigation_ended(False)                 # aborted: someone on the stop pose
        self.assertEqual(gen.next_goal()[:2], (4.0, 17.0))   # untried first
        gen.navigation_ended(True)
        self.assertEqual(gen.next_goal()[:2], (12.0, 3.0))   # then the unreached one, once
        gen.navigation_ended(False)
        self.assertIsNone(gen.next_goal())          # 2 attempts used: no more
        self.assertEqual(gen.tried, [0, 1])         # locations, not navigations
        gen = LocationGenerator(self.db, attempts=1)          # the old rule: each once
        gen.start('bob')
        gen.next_goal()
        gen.navigation_ended(False)
        gen.next_goal()
        self.assertIsNone(gen.next_goal())
        with self.assertRaisesRegex(PeopleError, 'attempts must be >= 1'):
            LocationGenerator(self.db, attempts=0)

    def test_sightings_reorder(self):
        gen = LocationGenerator(self.db)
        gen.sighting('bob', 4.2, 16.8)              # bob seen three times near his second place
        gen.sighting('bob', 3.9, 17.3)
        gen.sighting('bob', 4.4, 16.1)              # the same cell as the first
        gen.sighting('alice', 12.0, 3.0)            # somebody else's sighting does not count
        self.assertEqual(gen.places.near('bob', 4.0, 17.0), 3)
        gen.start('bob')
        self.assertEqual(gen.next_goal()[:2], (4.0, 17.0))
        gen.navigation_ended(True)
        self.assertEqual(gen.next_goal()[:2], (12.0, 3.0))
        gen.navigation_ended(True)
        self.assertIsNone(gen.next_goal())
        self.assertEqual(gen.places.most_likely('bob'), (4.5, 16.5))
        self.assertIsNone(LikelyPlaces().most_likely('bob'))

    def test_errors_name_the_file(self):
        gen = LocationGenerator(self.db)
        with self.assertRaisesRegex(PeopleError, 'no receiver'):
            gen.next_goal()
        with self.assertRaisesRegex(PeopleError, "unknown person 'eve'"):
            gen.start('eve')
        d = tempfile.mkdtemp()
        bad = os.path.join(d, 'bad.yaml')
        with open(bad, 'w') as f:
            f.write('home: [0, 0, 0]\npeople:\n  - {name: x, locations: [[1, 2, 0]]}\n')
        with self.assertRaisesRegex(PeopleError, 'bad.yaml: x needs exactly two'):
            PeopleDatabase.load(bad)
        with self.assertRaisesRegex(PeopleError, 'cannot read'):
            PeopleDatabase.load(os.path.join(d, 'missing.yaml'))


if __name__ == '__main__':
    unittest.main()
