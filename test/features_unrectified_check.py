#!/usr/bin/python3
"""Checks for test/features_unrectified.test: sift_stereo on a raw (distorted, unrectified)
stereo pair with the camera_info a camera_calibration user has.

The OpenCV chessboard pairs (left01..14 / right01..14.jpg, Debian's opencv-doc) are calibrated
here (cv2.calibrateCamera + stereoCalibrate), the camera_info pair is what camera_calibration
writes (K, D raw; R, P of cv2.stereoRectify, alpha 0), and left01/right01 are published raw.
The StereoFeatures must be in the left camera_info frame, equal `stereo_match --calib` on the
same pair (same matches; points rotated by R1^T into the raw left optical frame), and the
board's features must lie on the board plane solvePnP finds in the raw left frame. An
unsupported distortion_model gives an error naming the topic and model and no features."""
import json
import os
import tempfile
import threading
import unittest

import cv2
import numpy as np
import rospy
import rostest
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import CameraInfo, Image

from sigma_robot.msg import StereoFeatures
from sigma_robot.testing import CollectingTest, exe, run

DATA = '/usr/share/doc/opencv-doc/examples/data/'
PATTERN = (9, 6)
SQUARE = 0.025  # [m], nominal
MAX_DISPARITY = 200  # the board is at ~0.4 m: ~110 px disparity (launch file sets the same)


def board_points():
    obj = np.zeros((PATTERN[0] * PATTERN[1], 3), np.float32)
    obj[:, :2] = np.mgrid[0:PATTERN[0], 0:PATTERN[1]].T.reshape(-1, 2) * SQUARE
    return obj


def corners(img):
    ok, c = cv2.findChessboardCorners(
        img, PATTERN, flags=cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE)
    if not ok:
        return None
    crit = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 50, 1e-3)
    return cv2.cornerSubPix(img, c, (7, 7), (-1, -1), crit)


def calibrate():
    obj, pl, pr = [], [], []
    for i in range(1, 15):
        a = cv2.imread(DATA + 'left%02d.jpg' % i, cv2.IMREAD_GRAYSCALE)
        b = cv2.imread(DATA + 'right%02d.jpg' % i, cv2.IMREAD_GRAYSCALE)
        if a is None or b is None:
            continue  # left10/right10 are not shipped
        ca, cb = corners(a), corners(b)
        if ca is None or cb is None:
            continue
        obj.append(board_points())
        pl.append(ca)
        pr.append(cb)
    assert len(obj) >= 10, 'OpenCV chessboard pairs missing in ' + DATA
    size = (640, 480)
    _, K1, D1, _, _ = cv2.calibrateCamera(obj, pl, size, None, None)
    _, K2, D2, _, _ = cv2.calibrateCamera(obj, pr, size, None, None)
    rms, K1, D1, K2, D2, R, T, _, _ = cv2.stereoCalibrate(
        obj, pl, pr, K1, D1, K2, D2, size, flags=cv2.CALIB_USE_INTRINSIC_GUESS,
        criteria=(cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 100, 1e-6))
    return rms, size, K1, D1.reshape(-1), K2, D2.reshape(-1), R, T.reshape(3)


def camera_infos(size, K1, D1, K2, D2, R, T):
    """The camera_info pair camera_calibration writes for a raw stereo camera."""
    R1, R2, P1, P2, _, _, _ = cv2.stereoRectify(K1, D1, K2, D2, size, R, T,
                                                flags=cv2.CALIB_ZERO_DISPARITY, alpha=0)
    infos = []
    for frame, K, D, Rr, P in (('left_optical', K1, D1, R1, P1),
                               ('right_optical', K2, D2, R2, P2)):
        m = CameraInfo()
        m.header.frame_id = frame
        m.width, m.height = size
        m.distortion_model = 'plumb_bob'
        m.D = [float(x) for x in D]
        m.K = [float(x) for x in K.reshape(-1)]
        m.R = [float(x) for x in Rr.reshape(-1)]
        m.P = [float(x) for x in P.reshape(-1)]
        infos.append(m)
    return infos, R1, P1


def image_msg(img, frame):
    m = Image()
    m.header.frame_id = frame
    m.height, m.width = img.shape
    m.encoding = 'mono8'
    m.step = m.width
    m.data = img.tobytes()
    return m


class FeaturesUnrectified(CollectingTest, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('features_unrectified_check')
        cls.rms, cls.size, cls.K1, cls.D1, cls.K2, cls.D2, cls.R, cls.T = calibrate()
        (cls.left_info, cls.right_info), cls.R1, cls.P1 = camera_infos(
            cls.size, cls.K1, cls.D1, cls.K2, cls.D2, cls.R, cls.T)
        cls.left = cv2.imread(DATA + 'left01.jpg', cv2.IMREAD_GRAYSCALE)
        cls.right = cv2.imread(DATA + 'right01.jpg', cv2.IMREAD_GRAYSCALE)
        cls.lock = threading.Lock()
        cls.features, cls.debug, cls.logs = [], [], []
        rospy.Subscriber('/stereo/features', StereoFeatures, lambda m: cls._add(cls.features, m),
                         queue_size=20)
        rospy.Subscriber('/stereo/features_image', Image, lambda m: cls._add(cls.debug, m),
                         queue_size=2)
        rospy.Subscriber('/rosout', Log, lambda m: cls._add(cls.logs, m), queue_size=100)
        cls.pubs = [rospy.Publisher(t, c, queue_size=2) for t, c in (
            ('/stereo/left/image_raw', Image), ('/stereo/right/image_raw', Image),
            ('/stereo/left/camera_info', CameraInfo), ('/stereo/right/camera_info', CameraInfo))]
        cls.infos = (cls.left_info, cls.right_info)
        cls.stop = False
        cls.thread = threading.Thread(target=cls._publish)
        cls.thread.daemon = True
        cls.thread.start()
        assert cls.wait(lambda: len(cls.features) >= 2, 60), 'no stereo/features'

    @classmethod
    def tearDownClass(cls):
        cls.stop = True

    @classmethod
    def _publish(cls):
        rate = rospy.Rate(2)
        while not rospy.is_shutdown() and not cls.stop:
            stamp = rospy.Time.now()
            li, ri = cls.infos
            msgs = [image_msg(cls.left, li.header.frame_id),
                    image_msg(cls.right, ri.header.frame_id), li, ri]
            for p, m in zip(cls.pubs, msgs):
                m.header.stamp = stamp
                p.publish(m)
            rate.sleep()

    def latest(self):
        with self.lock:
            return self.features[-1]

    def test_1_matches_equal_stereo_match_in_raw_left_frame(self):
        self.assertLess(self.rms, 1.0)
        m = self.latest()
        self.assertEqual(m.header.frame_id, 'left_optical')
        tmp = tempfile.mkdtemp(prefix='features_unrectified_')
        calib, out = os.path.join(tmp, 'stereo.yaml'), os.path.join(tmp, 'match.json')
        fs = cv2.FileStorage(calib, cv2.FILE_STORAGE_WRITE)
        fs.write('image_width', self.size[0])
        fs.write('image_height', self.size[1])
        for k, v in (('K1', self.K1), ('D1', self.D1.reshape(1, -1)), ('K2', self.K2),
                     ('D2', self.D2.reshape(1, -1)), ('R', self.R), ('T', self.T.reshape(3, 1))):
            fs.write(k, v)
        fs.release()
        run([exe('stereo_match'), DATA + 'left01.jpg', DATA + 'right01.jpg', '--calib', calib,
             '--json', out, '--max-disparity', str(MAX_DISPARITY), '--uniqueness', '0'])
        with open(out) as f:
            tool = json.load(f)
        tool_uv = np.array([[t['ul'], t['vl']] for t in tool['features']])
        rospy.loginfo('raw pair: %d/%d keypoints, %d features (stereo_match: %d)',
                      m.left_keypoints, m.right_keypoints, len(m.features), tool['matches'])
        self.assertGreater(len(m.features), 100)
        self.assertEqual(len(m.features), tool['matches'])
        self.assertEqual(m.left_keypoints, tool['left_keypoints'])
        worst_px, worst_m, rotated_gap = 0.0, 0.0, 0.0
        for f in m.features:
            k = int(np.argmin(np.abs(tool_uv - [f.u_left, f.v_left]).sum(axis=1)))
            t = tool['features'][k]
            worst_px = max(worst_px, abs(f.u_left - t['ul']), abs(f.v_left - t['vl']),
                           abs(f.u_right - t['ur']), abs(f.v_right - t['vr']))
            p = np.array([f.point.x, f.point.y, f.point.z])
            q = np.array([t['x'], t['y'], t['z']])  # rectified left frame
            worst_m = max(worst_m, np.linalg.norm(p - self.R1.T @ q))
            rotated_gap = max(rotated_gap, np.linalg.norm(p - q))
            c = np.array(f.covariance).reshape(3, 3)
            self.assertLess(np.abs(c - c.T).max(), 1e-12)
            self.assertGreater(np.linalg.eigvalsh(c).min(), 0)
            # The depth direction (the ray) is the least certain one.
            ray = p / np.linalg.norm(p)
            self.assertGreater(ray @ c @ ray, 0.9 * np.linalg.eigvalsh(c).max())
        rospy.loginfo('vs stereo_match: max pixel diff %.4f, max point diff %.2e m (%.2e m '
                      'without the R1 rotation)', worst_px, worst_m, rotated_gap)
        self.assertLess(worst_px, 2e-3)
        self.assertLess(worst_m, 1e-4)
        self.assertGreater(rotated_gap, 1e-3)  # the rotation matters at this size

    def test_2_board_plane_in_raw_left_frame(self):
        m = self.latest()
        c = corners(self.left)
        self.assertIsNotNone(c)
        ok, rvec, tvec = cv2.solvePnP(board_points(), c, self.K1, self.D1)
        self.assertTrue(ok)
        n = cv2.Rodrigues(rvec)[0][:, 2]
        t = tvec.reshape(3)
        # The board outline in rectified pixels (the features' pixels).
        rc = cv2.undistortPoints(c, self.K1, self.D1, R=self.R1, P=self.P1).reshape(-1, 2)
        hull = cv2.convexHull(rc.astype(np.float32))
        pts = np.array([[f.point.x, f.point.y, f.point.z] for f in m.features
                        if cv2.pointPolygonTest(hull, (f.u_left, f.v_left), True) >= 5])
        dist = (pts - t) @ n
        # The repetitive board also gives matches two squares off (far behind it).
        inl = pts[np.abs(dist) < 0.01]
        self.assertGreaterEqual(len(inl), 12)
        self.assertGreaterEqual(len(inl), len(pts) // 2)
        rms_pnp = float(np.sqrt(np.mean(((inl - t) @ n) ** 2)))
        # Least-squares plane of the inliers: flat, at the solvePnP board's distance.
        centre = inl.mean(axis=0)
        normal = np.linalg.svd(inl - centre)[2][2]
        rms_fit = float(np.sqrt(np.mean(((inl - centre) @ normal) ** 2)))
        angle = float(np.degrees(np.arccos(min(1.0, abs(normal @ n)))))
        plane_d, pnp_d = abs(centre @ normal), abs(t @ n)
        rospy.loginfo('board: %d features inside, %d within 1 cm of the solvePnP plane: RMS '
                      '%.2f mm; fitted plane RMS %.2f mm, %.3f m from the camera (solvePnP '
                      '%.3f m), normals %.2f deg apart', len(pts), len(inl), 1e3 * rms_pnp,
                      1e3 * rms_fit, plane_d, pnp_d, angle)
        self.assertLess(rms_pnp, 0.002)
        self.assertLess(rms_fit, 0.002)
        self.assertLess(abs(plane_d - pnp_d), 0.005)
        self.assertLess(angle, 3.0)
        self.assertGreater(pnp_d, 0.3)

    def test_3_debug_image_is_rectified_pair(self):
        self.assertTrue(self.wait(lambda: len(self.debug) > 0, 20), 'no stereo/features_image')
        with self.lock:
            img = self.debug[-1]
        self.assertEqual((img.encoding, img.width, img.height), ('bgr8', 1280, 480))

    def test_4_unsupported_model_publishes_nothing(self):
        bad = [CameraInfo(), CameraInfo()]
        for b, good in zip(bad, (self.left_info, self.right_info)):
            b.deserialize(_serialize(good))
        bad[0].distortion_model = 'equidistant'
        bad[0].D = bad[0].D[:4]
        type(self).infos = tuple(bad)
        rospy.sleep(1.5)  # pairs already on their way
        with self.lock:
            n0 = len(self.features)
        error = lambda l: (l.level >= Log.ERROR and 'equidistant' in l.msg and
                           '/stereo/left/camera_info' in l.msg)
        self.assertTrue(self.wait(lambda: any(error(l) for l in self.logs), 20),
                        'no error naming the topic and the distortion model')
        rospy.sleep(2.0)
        with self.lock:
            self.assertEqual(len(self.features), n0)
            msg = [l.msg for l in self.logs if error(l)][0]
        rospy.loginfo('unsupported model: %s', msg)
        # Back to the good calibration: the rectification is rebuilt, features come again.
        type(self).infos = (self.left_info, self.right_info)
        self.assertTrue(self.wait(lambda: len(self.features) >= n0 + 2, 20))


def _serialize(msg):
    import io
    b = io.BytesIO()
    msg.serialize(b)
    return b.getvalue()


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'features_unrectified', FeaturesUnrectified)
