<?xml version="1.0"?>
<package format="3">
  <name>sigma_robot</name>
  <version>0.1.0</version>
  <description>
    A decision-theoretic, vision-driven mobile robot after Elinas (UBC 2007): stereo SIFT
    front end, visual odometry, sigma-SLAM (Rao-Blackwellised particle filter) and sigma-MCL,
    a POMDP navigator, perception, a Python supervisor on a POMDP/MDP toolkit, and a headless
    stereo simulator.
  </description>
  <maintainer email="dev@sigma-robot.invalid">sigma_robot developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>tf2_eigen</depend>
  <depend>image_transport</depend>
  <depend>camera_info_manager</depend>
  <depend>cv_bridge</depend>
  <depend>message_filters</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>rosbag</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>octomap</depend>
  <build_depend>libceres-dev</build_depend>
  <build_depend>pybind11-dev</build_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
