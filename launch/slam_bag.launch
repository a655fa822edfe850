<!-- Tuning sigma_slam on a recorded bag: sets /use_sim_time, plays the bag publishing /clock and
     runs the pipeline with sigma_slam on it (the live nodelets, not the offline runner).
       roslaunch sigma_robot slam_bag.launch bag:=$PWD/out/demo.bag rate:=0.5
     The bag needs the stereo images + camera_info (and /odom, /tf for the wheel odometry).
     A bag that is cut short (no index) makes rosbag play fail: `rosbag reindex BAG` repairs
     it. For the accuracy numbers use the offline runner on the same bag (slam_offline). -->
<launch>
  <arg name="bag" doc="absolute path of the bag to play (required)"/>
  <arg name="rate" default="1.0" doc="playback rate (rosbag play -r); below 1 when the CPU cannot keep up"/>
  <arg name="start" default="0.0" doc="seconds into the bag to start at (rosbag play -s)"/>
  <arg name="map" default="bag_map" doc="map name: ~save_map writes $ROS_HOME/maps/NAME"/>
  <arg name="map_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/maps/' + arg('map'))" doc="map folder ~save_map writes"/>
  <arg name="particles" default="500" doc="sigma_slam particles"/>
  <arg name="params" default="" doc="optional platform parameter file"/>
  <arg name="output" default="screen" doc="node output: screen or log"/>
  <param name="/use_sim_time" value="true"/>
  <include file="$(find sigma_robot)/launch/pipeline.launch">
    <arg name="slam" value="true"/>
    <arg name="map_dir" value="$(arg map_dir)"/>
    <arg name="particles" value="$(arg particles)"/>
    <arg name="params" value="$(arg params)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <!-- delay (-d) so the nodelets subscribe before the first message -->
  <node pkg="rosbag" type="play" name="bag_player" required="true" output="screen"
        args="--clock -d 2 -r $(arg rate) -s $(arg start) $(arg bag)"/>
</launch>
