#!/usr/bin/python3
"""rostest check of perception_people_map.test: the people map node's clusters after the robot
turned twice on the spot in the middle of reception."""
import math
import os
import threading
import unittest

import cv2
import numpy as np
import rospy
import rostest
import yaml
from geometry_msgs.msg import Twist
from nav_msgs.msg import OccupancyGrid
from sigma_robot.msg import PersonClusters

from sigma_robot.testing import CollectingTest


def load_grid(path):
    """map_server YAML + PGM -> (OccupancyGrid, cells[y][x] from the lower left)."""
    meta = yaml.safe_load(open(path))
    img = cv2.imread(os.path.join(os.path.dirname(path), meta['image']), cv2.IMREAD_GRAYSCALE)
    cells = np.where(img == 0, 100, np.where(img >= 250, 0, -1)).astype(np.int8)[::-1]
    g = OccupancyGrid()
    g.header.frame_id = 'map'
    g.info.resolution = meta['resolution']
    g.info.width, g.info.height = img.shape[1], img.shape[0]
    g.info.origin.position.x, g.info.origin.position.y = meta['origin'][0], meta['origin'][1]
    g.info.origin.orientation.w = 1.0
    g.data = cells.flatten().tolist()
    return g, cells


class PeopleMapCheck(CollectingTest, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('perception_people_map_check')
        cls.lock = threading.Lock()
        cls.people, cls.maps, cls.truth = [], [], []
        cls.grid, cls.cells = load_grid(rospy.get_param('~grid'))
        cls.map_pub = rospy.Publisher('map', OccupancyGrid, queue_size=1, latch=True)
        cls.map_pub.publish(cls.grid)
        cls.cmd = rospy.Publisher('cmd_vel', Twist, queue_size=1)
        rospy.Subscriber('people', PersonClusters, lambda m: cls._add(cls.people, m))
        rospy.Subscriber('people_map', OccupancyGrid, lambda m: cls._add(cls.maps, m))
        rospy.Subscriber('/sim/people', PersonClusters, lambda m: cls._add(cls.truth, m))

    def on_obstacle(self, x, y):
        g = self.grid.info
        for dx in (-0.15, 0, 0.15):
            for dy in (-0.15, 0, 0.15):
                cx = int((x + dx - g.origin.position.x) / g.resolution)
                cy = int((y + dy - g.origin.position.y) / g.resolution)
                if not (0 <= cx < g.width and 0 <= cy < g.height) or self.cells[cy][cx] != 0:
                    return True
        return False

    def test_clusters_after_two_turns(self):
        self.assertTrue(self.wait(lambda: self.truth, 20), 'no /sim/people')
        t = Twist()
        t.angular.z = 0.6
        end = rospy.Time.now() + rospy.Duration(2 * 2 * math.pi / 0.6)
        rate = rospy.Rate(10)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            self.cmd.publish(t)
            rate.sleep()
        self.cmd.publish(Twist())
        n = len(self.people)
        self.assertTrue(self.wait(lambda: len(self.people) > n + 1, 10), 'no people clusters')
        with self.lock:
            clusters, grid = self.people[-1], self.maps[-1]
        self.assertEqual(clusters.header.frame_id, 'map')
        pos = [(p.x, p.y) for p in clusters.positions]
        self.assertGreater(len(pos), 1)
        for x, y in pos:
            self.assertFalse(self.on_obstacle(x, y), 'cluster on an obstacle at (%.2f, %.2f)' % (x, y))
        # Every group (mean of its members) has a cluster: within 0.7 m from this one station
        # (the members nearest to the robot hide the others; the 9-station tour of
        # perception_sim_test gets all within 0.5 m).
        for gx, gy in ((8.98, 8.01), (5.04, 3.06), (10.99, 3.42), (4.50, 8.90)):
            d = min(math.hypot(x - gx, y - gy) for x, y in pos)
            self.assertLess(d, 0.7, 'group at (%.2f, %.2f): nearest cluster %.2f m, clusters %s'
                            % (gx, gy, d, pos))
        # people_map: -1 on the walls, some people mass somewhere.
        self.assertEqual(grid.info.width, self.grid.info.width)
        data = np.array(grid.data, np.int8).reshape(grid.info.height, grid.info.width)
        self.assertTrue(np.all(data[self.cells == 100] == -1))
        self.assertGreater(data.max(), 50)


if __name__ == '__main__':
    rostest.rosrun('sigma_robot', 'perception_people_map_check', PeopleMapCheck)
