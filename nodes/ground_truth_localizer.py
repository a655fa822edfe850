#!/usr/bin/python3
"""ground_truth_localizer: a perfect stand-in for sigma-MCL in simulator tests. Publishes tf
map -> odom = T_world_base (ground_truth/odom) * T_odom_base^-1 (the wheel odometry tf), so
map = the simulator's world frame, and amcl_pose (geometry_msgs/PoseWithCovarianceStamped).
Parameters: ~global_frame_id (map) ~odom_frame_id (odom) ~base_frame_id (base_link)."""
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseWithCovarianceStamped, TransformStamped
from nav_msgs.msg import Odometry


def mat(t, q):
    x, y, z, w = q
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = t
    return T


def quat(R):
    """(x, y, z, w) of a rotation matrix; robust for every angle (largest-component branch:
    the trace form alone breaks down at 180 degrees, e.g. a robot starting at yaw 180)."""
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    if tr > 0:
        s = 2 * np.sqrt(1 + tr)
        q = ((R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4)
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2 * np.sqrt(1 + R[0, 0] - R[1, 1] - R[2, 2])
        q = (s / 4, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s, (R[2, 1] - R[1, 2]) / s)
    elif R[1, 1] > R[2, 2]:
        s = 2 * np.sqrt(1 + R[1, 1] - R[0, 0] - R[2, 2])
        q = ((R[0, 1] + R[1, 0]) / s, s / 4, (R[1, 2] + R[2, 1]) / s, (R[0, 2] - R[2, 0]) / s)
    else:
        s = 2 * np.sqrt(1 + R[2, 2] - R[0, 0] - R[1, 1])
        q = ((R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, s / 4, (R[1, 0] - R[0, 1]) / s)
    n = np.sqrt(sum(v * v for v in q))
    return tuple(float(v / n) for v in q)


def main():
    rospy.init_node('ground_truth_localizer')
    gframe = rospy.get_param('~global_frame_id', 'map')
    oframe = rospy.get_param('~odom_frame_id', 'odom')
    bframe = rospy.get_param('~base_frame_id', 'base_link')
    buf = tf2_ros.Buffer()
    tf2_ros.TransformListener(buf)
    br = tf2_ros.TransformBroadcaster()
    pose_pub = rospy.Publisher('amcl_pose', PoseWithCovarianceStamped, queue_size=2)

    def on_gt(m):
        try:
            tr = buf.lookup_transform(oframe, bframe, m.header.stamp, rospy.Duration(0.2))
        except tf2_ros.TransformException:
            return
        p, q = m.pose.pose.position, m.pose.pose.orientation
        T_wb = mat((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))
        t, r = tr.transform.translation, tr.transform.rotation
        T_ob = mat((t.x, t.y, t.z), (r.x, r.y, r.z, r.w))
        T_mo = T_wb @ np.linalg.inv(T_ob)
        o = TransformStamped()
        o.header.stamp = m.header.stamp
        o.header.frame_id = gframe
        o.child_frame_id = oframe
        o.transform.translation.x, o.transform.translation.y, o.transform.translation.z = T_mo[:3, 3]
        (o.transform.rotation.x, o.transform.rotation.y, o.transform.rotation.z,
         o.transform.rotation.w) = quat(T_mo[:3, :3])
        br.sendTransform(o)
        a = PoseWithCovarianceStamped()
        a.header.stamp, a.header.frame_id = m.header.stamp, gframe
        a.pose.pose = m.pose.pose
        pose_pub.publish(a)

    rospy.Subscriber('ground_truth/odom', Odometry, on_gt, queue_size=5)
    rospy.spin()


if __name__ == '__main__':
    main()
