<!-- One library per capability; each class also runs as a node (<name>_node). -->
<library path="lib/libsigma_sim_ros">
  <class name="sigma_robot/SimNodelet" type="sigma_robot::SimNodelet" base_class_type="nodelet::Nodelet">
    <description>Headless stereo simulator: differential-drive base, pan-tilt stereo head, people.</description>
  </class>
</library>
<library path="lib/libsigma_camera_ros">
  <class name="sigma_robot/StereoCaptureNodelet" type="sigma_robot::StereoCaptureNodelet" base_class_type="nodelet::Nodelet">
    <description>Synchronized stereo capture from V4L2 devices or a folder of image pairs.</description>
  </class>
</library>
<library path="lib/libsigma_features_ros">
  <class name="sigma_robot/SiftStereoNodelet" type="sigma_robot::SiftStereoNodelet" base_class_type="nodelet::Nodelet">
    <description>SIFT stereo matching: 3D landmarks with covariance on stereo/features.</description>
  </class>
</library>
<library path="lib/libsigma_odometry_ros">
  <class name="sigma_robot/VisualOdometryNodelet" type="sigma_robot::VisualOdometryNodelet" base_class_type="nodelet::Nodelet">
    <description>Stereo SIFT visual odometry publishing vo/odom with covariance.</description>
  </class>
</library>
<library path="lib/libsigma_slam_ros">
  <class name="sigma_robot/SigmaSlamNodelet" type="sigma_robot::SigmaSlamNodelet" base_class_type="nodelet::Nodelet">
    <description>sigma-SLAM: Rao-Blackwellised particle filter with a mixture proposal.</description>
  </class>
</library>
<library path="lib/libsigma_mcl_ros">
  <class name="sigma_robot/SigmaMclNodelet" type="sigma_robot::SigmaMclNodelet" base_class_type="nodelet::Nodelet">
    <description>sigma-MCL: 6-DoF Monte-Carlo localization in a 3D SIFT landmark map.</description>
  </class>
</library>
<library path="lib/libsigma_perception_ros">
  <class name="sigma_robot/FaceDetectorNodelet" type="sigma_robot::FaceDetectorNodelet" base_class_type="nodelet::Nodelet">
    <description>Skin-colour (Appendix A) or Haar/LBP cascade face detector with stereo depth: faces.</description>
  </class>
  <class name="sigma_robot/TrayMonitorNodelet" type="sigma_robot::TrayMonitorNodelet" base_class_type="nodelet::Nodelet">
    <description>Food-tray monitor: non-black share, 10 s minimum, tray/level and tray/event.</description>
  </class>
  <class name="sigma_robot/PeopleMapNodelet" type="sigma_robot::PeopleMapNodelet" base_class_type="nodelet::Nodelet">
    <description>People map P_p(x,t) from skin pixels, stereo depth and the static map: people_map, people.</description>
  </class>
</library>
<library path="lib/libsigma_nav_ros">
  <class name="sigma_robot/NavigatorNodelet" type="sigma_robot::NavigatorNodelet" base_class_type="nodelet::Nodelet">
    <description>Navigator with move_base's interface: costmap, bfs/astar/ompl planners, floor detection, path-following POMDP.</description>
  </class>
</library>
