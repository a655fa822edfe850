"""Small planar-geometry helpers shared by the behaviours and the policies (ROS-free)."""
import math


def wrap(a):
    """Angle wrapped to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def yaw_of(q):
    """Yaw of a geometry_msgs/Quaternion-like object (x, y, z, w)."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def quat_of(yaw):
    """(x, y, z, w) of a rotation by yaw about z."""
    return (0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw))


def pose_error(a, b):
    """(distance [m], |heading difference| [deg]) between two (x, y, yaw) poses."""
    return (math.hypot(a[0] - b[0], a[1] - b[1]),
            abs(math.degrees(wrap(a[2] - b[2]))))


def ahead(pose, distance):
    """The point `distance` metres ahead of pose (x, y, yaw) along its heading."""
    return (pose[0] + distance * math.cos(pose[2]), pose[1] + distance * math.sin(pose[2]))
