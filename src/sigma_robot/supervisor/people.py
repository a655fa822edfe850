"""Find-people behaviour: the perception's person clusters (sigma_robot/PersonClusters on
`people`: positions in the map frame with weights) and people map (nav_msgs/OccupancyGrid
`people_map`, 0-100), and optionally the people one by one (PersonClusters with one point per
person on `persons_topic`: the simulator's /sim/people, or a person tracker), for the walkway
memory of the waiter."""
import numpy as np


def grid_to_array(msg):
    """OccupancyGrid -> (float array [rows = y, cols = x] of values/100 with unknown (-1) as 0,
    resolution, origin x, origin y)."""
    info = msg.info
    a = np.asarray(msg.data, dtype=np.float32).reshape(info.height, info.width)
    a = np.where(a < 0, 0.0, a / 100.0)
    return a, info.resolution, info.origin.position.x, info.origin.position.y


def clusters_of(msg):
    """[(x, y, weight)] of a PersonClusters message (weights default to 1 when absent)."""
    w = list(msg.weights) + [1.0] * (len(msg.positions) - len(msg.weights))
    return [(p.x, p.y, float(wi)) for p, wi in zip(msg.positions, w)]


class FindPeople(object):
    """clusters(): the latest clusters no older than max_age s ([] when none or stale);
    people_map(): the latest people map as grid_to_array() gives it, or None;
    persons(): the latest one-point-per-person positions, or None without persons_topic."""

    def __init__(self, topic='people', map_topic='people_map', max_age=5.0, persons_topic=''):
        import rospy
        from nav_msgs.msg import OccupancyGrid
        try:
            from sigma_robot.msg import PersonClusters
        except ImportError as e:
            raise RuntimeError('find_people: message sigma_robot/PersonClusters is not built (it '
                               'comes with the perception capability): %s' % e)
        self.max_age = max_age
        self._clusters, self._stamp, self._map = [], None, None
        rospy.Subscriber(topic, PersonClusters, self._on_clusters, queue_size=2)
        rospy.Subscriber(map_topic, OccupancyGrid, self._on_map, queue_size=1)
        self._persons, self._persons_stamp = None, None
        if persons_topic:
            rospy.Subscriber(persons_topic, PersonClusters, self._on_persons, queue_size=2)

    def _on_clusters(self, msg):
        import rospy
        self._clusters, self._stamp = clusters_of(msg), rospy.Time.now()

    def _on_persons(self, msg):
        import rospy
        self._persons, self._persons_stamp = clusters_of(msg), rospy.Time.now()

    def _on_map(self, msg):
        self._map = grid_to_array(msg)

    def _fresh(self, stamp):
        import rospy
        return stamp is not None and (rospy.Time.now() - stamp).to_sec() <= self.max_age

    def clusters(self):
        return list(self._clusters) if self._fresh(self._stamp) else []

    def persons(self):
        return list(self._persons) if self._fresh(self._persons_stamp) else None

    def people_map(self):
        return self._map
