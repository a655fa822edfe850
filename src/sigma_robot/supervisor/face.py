"""José's cartoon face (thesis Fig 2.6), drawn with OpenCV: neutral, happy, sad, angry, with the
mouth opening and closing while talking. ROS-free; face_node publishes it as an image and the
web page shows the same drawing."""
import math

import cv2
import numpy as np

EXPRESSIONS = ('neutral', 'happy', 'sad', 'angry', 'talking')

# per expression: mouth curvature (+ smiles), brow tilt (+ inner ends down = angry),
# brow height offset, eye openness
_STYLE = {
    'neutral': dict(curve=0.0, brow=0.0, brow_dy=0.0, eye=1.0),
    'talking': dict(curve=0.15, brow=0.0, brow_dy=-0.02, eye=1.0),
    'happy': dict(curve=1.0, brow=-0.1, brow_dy=-0.04, eye=0.9),
    'sad': dict(curve=-0.8, brow=-0.6, brow_dy=0.0, eye=0.7),
    'angry': dict(curve=-0.35, brow=0.8, brow_dy=0.03, eye=0.8),
}

SKIN = (250, 214, 120)      # RGB
INK = (40, 30, 30)
BACKGROUND = (30, 60, 110)


def mouth_opening(t, rate_hz=4.0):
    """How open the mouth is (0-1) at time t [s] while talking: a syllable-rate wobble."""
    return 0.5 + 0.5 * math.sin(2.0 * math.pi * rate_hz * t) * math.cos(2.3 * t)


def render(expression='neutral', mouth=0.0, width=320, height=240):
    """The face as an RGB uint8 array (height, width, 3). mouth 0-1 opens the mouth (talking).
    Unknown expressions raise ValueError naming the known ones."""
    if expression not in _STYLE:
        raise ValueError('face: unknown expression %r (known: %s)'
                         % (expression, ', '.join(EXPRESSIONS)))
    st = _STYLE[expression]
    img = np.empty((height, width, 3), np.uint8)
    img[:] = BACKGROUND
    s = min(width, height) / 240.0          # drawing scale
    cx, cy = width // 2, height // 2

    def P(x, y):                            # face coordinates (units of 100 px at 240) -> pixels
        return (int(round(cx + x * 100 * s)), int(round(cy + y * 100 * s)))

    cv2.ellipse(img, P(0, 0), (int(105 * s), int(112 * s)), 0, 0, 360, SKIN, -1, cv2.LINE_AA)
    th = max(2, int(round(5 * s)))
    for side in (-1, 1):
        ex, ey = 0.38 * side, -0.25
        cv2.ellipse(img, P(ex, ey), (int(20 * s), max(2, int(24 * s * st['eye']))), 0, 0, 360,
                    (255, 255, 255), -1, cv2.LINE_AA)
        cv2.circle(img, P(ex, ey + 0.03), max(2, int(9 * s)), INK, -1, cv2.LINE_AA)
        # brow: inner end (towards the nose) moves down by brow * 0.12
        by = -0.55 + st['brow_dy']
        inner = (0.16 * side, by + 0.12 * st['brow'])
        outer = (0.58 * side, by - 0.12 * st['brow'])
        cv2.line(img, P(*inner), P(*outer), INK, th + 1, cv2.LINE_AA)
    # mouth: a parabola y = y0 - curve * k * (1 - (x/w)^2), opened by `mouth`
    w, y0 = 0.42, 0.45
    xs = np.linspace(-w, w, 41)
    upper = [(x, y0 - 0.18 * st["curve"] * ((x / w) ** 2 - 1.0) - 0.09 * st["curve"])
             for x in xs]
    if mouth > 0.02:
        lower = [(x, y + 0.22 * mouth * (1.0 - (x / w) ** 2)) for x, y in upper]
        poly = np.array([P(*p) for p in upper + lower[::-1]], np.int32)
        cv2.fillPoly(img, [poly], (120, 20, 30), cv2.LINE_AA)
        cv2.polylines(img, [poly], True, INK, th, cv2.LINE_AA)
    else:
        cv2.polylines(img, [np.array([P(*p) for p in upper], np.int32)], False, INK, th,
                      cv2.LINE_AA)
    return img


def mouth_rows(img, width=320, height=240):
    """(mean dark-pixel row at the mouth's centre, at its corners) of a rendered face: a smile
    has its centre lower (larger row) than its corners. For tests and the page's self-check."""
    s = min(width, height) / 240.0
    cx, cy = width // 2, height // 2
    dark = img.astype(int).sum(axis=2) < 200
    top, bottom = int(cy + 0.15 * 100 * s), int(cy + 0.85 * 100 * s)

    def mean_row(x0, x1):
        rows, _ = np.nonzero(dark[top:bottom, x0:x1])
        return top + rows.mean() if rows.size else float('nan')
    half = int(0.42 * 100 * s)
    return (mean_row(cx - 4, cx + 4), mean_row(cx - half, cx - half + 8))
