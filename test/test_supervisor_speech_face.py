"""Speech (espeak-ng -> one WAV per utterance, checked with the wave module and sox) and the
face renderer (expressions differ where they should), without ROS."""
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

from sigma_robot.supervisor import face
from sigma_robot.supervisor.speech import Speaker, wav_duration


class SpeakerTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix='speech_test_')

    def tearDown(self):
        shutil.rmtree(self.dir)

    def test_one_wav_per_utterance(self):
        sp = Speaker(self.dir, play=False)
        short, d1 = sp.say('Hello!')
        long_, d2 = sp.say('Would you like an appetizer? I have some delicious food on my tray.')
        self.assertEqual(os.path.basename(short), '0000.wav')
        self.assertEqual(os.path.basename(long_), '0001.wav')
        with open(os.path.join(self.dir, '0001.txt')) as f:
            self.assertEqual(f.read().strip(),
                             'Would you like an appetizer? I have some delicious food on my tray.')
        self.assertGreater(d1, 0.2)
        self.assertGreater(d2, 2.5 * d1)           # 13 words take longer than one
        self.assertAlmostEqual(wav_duration(long_), d2)
        # sox agrees on the length and finds real audio (not silence)
        out = subprocess.run(['sox', long_, '-n', 'stat'], stderr=subprocess.PIPE,
                             universal_newlines=True).stderr
        stats = dict((k.strip(), v.strip()) for k, v in
                     (l.split(':', 1) for l in out.splitlines() if ':' in l))
        self.assertAlmostEqual(float(stats['Length (seconds)']), d2, places=2)
        self.assertGreater(float(stats['RMS     amplitude']), 0.02)
        self.assertEqual(sorted(os.listdir(self.dir)), ['0000.txt', '0000.wav', '0001.txt',
                                                        '0001.wav'])

    def test_restart_continues_numbering(self):
        Speaker(self.dir, play=False).say('one')
        path, _ = Speaker(self.dir, play=False).say('two')
        self.assertEqual(os.path.basename(path), '0001.wav')

    def test_errors(self):
        sp = Speaker(self.dir, play=False)
        self.assertRaises(ValueError, sp.say, '   ')
        with self.assertRaises(RuntimeError) as c:
            Speaker(self.dir, espeak='no-such-espeak')
        self.assertIn('espeak-ng', str(c.exception))


class FaceTest(unittest.TestCase):
    def test_expressions_differ(self):
        imgs = {e: face.render(e).astype(int) for e in face.EXPRESSIONS}
        for a in face.EXPRESSIONS:
            self.assertEqual(imgs[a].shape, (240, 320, 3))
            for b in face.EXPRESSIONS:
                if a < b:
                    diff = (np.abs(imgs[a] - imgs[b]).sum(axis=2) > 60).sum()
                    self.assertGreater(diff, 150, '%s vs %s differ in %d px' % (a, b, diff))

    def test_mouth_shapes(self):
        c, k = face.mouth_rows(face.render('happy'))
        self.assertGreater(c, k + 8)          # smile: centre lower than the corners
        c, k = face.mouth_rows(face.render('sad'))
        self.assertLess(c, k - 8)             # frown
        c, k = face.mouth_rows(face.render('neutral'))
        self.assertAlmostEqual(c, k, delta=2)

    def test_talking_opens_the_mouth(self):
        closed, opened = face.render('neutral', 0.0), face.render('neutral', 1.0)
        red = lambda im: ((im[..., 0] > 100) & (im[..., 1] < 40)).sum()
        self.assertEqual(red(closed), 0)
        self.assertGreater(red(opened), 300)
        ts = np.arange(0, 2, 0.1)
        m = [face.mouth_opening(t) for t in ts]
        self.assertGreater(max(m) - min(m), 0.5)

    def test_unknown_expression(self):
        with self.assertRaises(ValueError) as c:
            face.render('confused')
        self.assertIn('happy', str(c.exception))


if __name__ == '__main__':
    unittest.main()
