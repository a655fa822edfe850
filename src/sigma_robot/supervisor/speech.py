"""Speech out: text -> espeak-ng -> a WAV file per utterance in a folder, played with `aplay`
when the machine has a sound device (ROS-free; speech_node wraps it in the `say` action).

Files: <dir>/NNNN.wav and <dir>/NNNN.txt (the utterance's text), NNNN counting on from the
files already there, so a restarted node does not overwrite earlier utterances."""
import glob
import os
import re
import shutil
import subprocess
import wave


def sound_device_present():
    """True when aplay exists and ALSA lists at least one playback card."""
    if shutil.which('aplay') is None or not os.path.isdir('/dev/snd'):
        return False
    try:
        out = subprocess.run(['aplay', '-l'], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                             universal_newlines=True, timeout=5).stdout
    except (OSError, subprocess.SubprocessError):
        return False
    return re.search(r'^card \d+:', out, re.M) is not None


def wav_duration(path):
    """Length [s] of a WAV file."""
    with wave.open(path, 'rb') as w:
        return w.getnframes() / float(w.getframerate())


class Speaker(object):
    """say(text) writes the utterance's WAV (+ .txt) and, when play is true, plays it; returns
    (wav_path, duration). play=None decides by sound_device_present(); keep_wav=False removes the
    WAV after playing (only when played). cancel() stops a running synthesis/playback."""

    def __init__(self, out_dir, voice='en', speed=150, play=None, keep_wav=True,
                 espeak='espeak-ng'):
        if shutil.which(espeak) is None:
            raise RuntimeError('speech: %s not found (install the Debian package espeak-ng)'
                               % espeak)
        self.out_dir = os.path.abspath(os.path.expanduser(out_dir))
        os.makedirs(self.out_dir, exist_ok=True)
        self.voice, self.speed, self.espeak = voice, int(speed), espeak
        self.play = sound_device_present() if play is None else bool(play)
        self.keep_wav = keep_wav
        nums = [int(m.group(1)) for m in
                (re.match(r'(\d+)\.wav$', os.path.basename(f))
                 for f in glob.glob(os.path.join(self.out_dir, '*.wav'))) if m]
        self.count = max(nums) + 1 if nums else 0
        self._proc = None
        self.cancelled = False

    def _run(self, args):
        self._proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                      universal_newlines=True)
        _, err = self._proc.communicate()
        rc, self._proc = self._proc.returncode, None
        if rc != 0 and not self.cancelled:
            raise RuntimeError('speech: %s failed (%d): %s' % (args[0], rc, err.strip()[-300:]))

    def say(self, text):
        text = ' '.join(str(text).split())
        if not text:
            raise ValueError('speech: empty utterance')
        self.cancelled = False
        base = os.path.join(self.out_dir, '%04d' % self.count)
        self.count += 1
        with open(base + '.txt', 'w') as f:
            f.write(text + '\n')
        tmp = base + '.tmp.wav'
        self._run([self.espeak, '-v', self.voice, '-s', str(self.speed), '-w', tmp, '--', text])
        if self.cancelled:
            if os.path.exists(tmp):
                os.remove(tmp)
            return '', 0.0
        os.replace(tmp, base + '.wav')
        duration = wav_duration(base + '.wav')
        if self.play:
            self._run(['aplay', '-q', base + '.wav'])
            if not self.keep_wav:
                os.remove(base + '.wav')
                return '', duration
        return base + '.wav', duration

    def cancel(self):
        self.cancelled = True
        p = self._proc
        if p is not None and p.poll() is None:
            p.terminate()
