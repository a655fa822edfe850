<!-- The real robot: stereo capture + the vision pipeline (pipeline.launch) in one nodelet
     manager on the robot's computer, the camera mount on tf, and an optional supervisor group
     that can run on another host (the thesis ran the supervisor on a remote PC over wireless).

       roslaunch sigma_robot bringup.launch left_camera_info_url:=file:///path/left.yaml \
           right_camera_info_url:=file:///path/right.yaml device_left:=/dev/video0 \
           device_right:=/dev/video1
       roslaunch sigma_robot bringup.launch folder:=/data/kitti/00 ...   (replay a folder)
       roslaunch sigma_robot bringup.launch supervisor:=true supervisor_address:=laptop \
           supervisor_launch:=/path/to/supervisor.launch

     Machines: nodes run on "robot" (address robot_address) unless they sit in the supervisor
     group, which runs on "supervisor" (supervisor_address). With both addresses localhost
     (default) everything runs locally; remote hosts need ROS installed there and env_loader
     (the workspace's devel/env.sh) at the same path. -->
<launch>
  <!-- machines -->
  <arg name="robot_address" default="localhost" doc="host of the robot computer (capture + pipeline)"/>
  <arg name="supervisor_address" default="localhost" doc="host of the supervisor group"/>
  <arg name="env_loader" default="$(find sigma_robot)/../../devel/env.sh" doc="env loader script for remote machines (the workspace devel/env.sh)"/>
  <arg name="ssh_user" default="$(optenv USER root)" doc="ssh user on remote machines"/>
  <arg name="folder" default="" doc="image folder to replay (left_right, kitti, euroc layout); empty = V4L2 devices"/>
  <arg name="device_left" default="/dev/video0" doc="left camera V4L2 device"/>
  <arg name="device_right" default="/dev/video1" doc="right camera V4L2 device"/>
  <arg name="side_by_side" default="false" doc="one device delivering both images side by side"/>
  <arg name="width" default="0" doc="capture width [px] (0 = device default)"/>
  <arg name="height" default="0" doc="capture height [px] (0 = device default)"/>
  <arg name="rate" default="15.0" doc="capture / replay rate [Hz]"/>
  <arg name="loop" default="false" doc="replay the folder in a loop"/>
  <arg name="left_camera_info_url" default="file://$(env HOME)/.ros/camera_info/left.yaml" doc="left calibration YAML (camera_info_manager URL)"/>
  <arg name="right_camera_info_url" default="file://$(env HOME)/.ros/camera_info/right.yaml" doc="right calibration YAML (camera_info_manager URL)"/>

  <!-- camera mount on the base (base_link -> camera_link, camera_link at the middle of the
       stereo head, as in the simulator), metres / radians -->
  <arg name="camera_x" default="0.10" doc="camera_link x on base_link [m]"/>
  <arg name="camera_y" default="0.0" doc="camera_link y on base_link [m]"/>
  <arg name="camera_z" default="1.00" doc="camera_link height on base_link [m]"/>
  <arg name="camera_tilt" default="0.0" doc="camera pitch [rad], positive looks down"/>
  <arg name="baseline" default="0.12" doc="stereo baseline [m]: optical frames at +/- baseline/2"/>
  <arg name="left_y" value="$(eval 0.5 * float(arg('baseline')))"/>
  <arg name="right_y" value="$(eval -0.5 * float(arg('baseline')))"/>

  <!-- pipeline stages (pipeline.launch) -->
  <arg name="manager" default="sigma_manager" doc="nodelet manager name"/>
  <arg name="features" default="true" doc="run sift_stereo"/>
  <arg name="vo" default="true" doc="run visual_odometry"/>
  <arg name="slam" default="false" doc="run sigma_slam (saves into map_dir)"/>
  <arg name="mcl" default="false" doc="run sigma_mcl (loads map_dir)"/>
  <arg name="map" default="office" doc="map name: the folder $ROS_HOME/maps/NAME"/>
  <arg name="map_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/maps/' + arg('map'))" doc="map folder (default $ROS_HOME/maps/MAP, never the source tree)"/>
  <arg name="params" default="" doc="optional platform parameter file (e.g. params/kitti.yaml)"/>
  <arg name="supervisor" default="false" doc="start the supervisor group on the supervisor machine"/>
  <arg name="supervisor_launch" default="" doc="launch file of the supervisor group"/>

  <machine name="robot" address="$(arg robot_address)" user="$(arg ssh_user)"
           env-loader="$(arg env_loader)" default="true"/>

  <!-- camera mount: base_link -> camera_link -> left/right optical frames (REP 103) -->
  <node pkg="tf2_ros" type="static_transform_publisher" name="camera_link_tf"
        args="$(arg camera_x) $(arg camera_y) $(arg camera_z) 0 $(arg camera_tilt) 0 base_link camera_link"/>
  <node pkg="tf2_ros" type="static_transform_publisher" name="camera_left_optical_tf"
        args="0 $(arg left_y) 0 -1.5707963 0 -1.5707963 camera_link camera_left_optical_frame"/>
  <node pkg="tf2_ros" type="static_transform_publisher" name="camera_right_optical_tf"
        args="0 $(arg right_y) 0 -1.5707963 0 -1.5707963 camera_link camera_right_optical_frame"/>

  <!-- the pipeline, with its manager -->
  <include file="$(find sigma_robot)/launch/pipeline.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="features" value="$(arg features)"/>
    <arg name="vo" value="$(arg vo)"/>
    <arg name="slam" value="$(arg slam)"/>
    <arg name="mcl" value="$(arg mcl)"/>
    <arg name="map_dir" value="$(arg map_dir)"/>
    <arg name="params" value="$(arg params)"/>
  </include>

  <!-- stereo capture in the same manager -->
  <node pkg="nodelet" type="nodelet" name="stereo_capture"
        args="load sigma_robot/StereoCaptureNodelet $(arg manager)" output="screen">
    <param name="folder" value="$(arg folder)"/>
    <param name="device_left" value="$(arg device_left)"/>
    <param name="device_right" value="$(arg device_right)"/>
    <param name="side_by_side" value="$(arg side_by_side)"/>
    <param name="width" value="$(arg width)"/>
    <param name="height" value="$(arg height)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="loop" value="$(arg loop)"/>
    <param name="left_camera_info_url" value="$(arg left_camera_info_url)"/>
    <param name="right_camera_info_url" value="$(arg right_camera_info_url)"/>
  </node>

  <group if="$(arg supervisor)">
    <machine name="supervisor" address="$(arg supervisor_address)" user="$(arg ssh_user)"
             env-loader="$(arg env_loader)" default="true"/>
    <include file="$(arg supervisor_launch)"/>
  </group>
</launch>
