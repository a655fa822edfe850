<!-- The simulated robot (headless by default) plus, optionally, the processing pipeline.
       roslaunch sigma_robot sim.launch world:=office headless:=true [pipeline:=true]
       roslaunch sigma_robot sim.launch slam:=true              (mapping run; then
           rosservice call /sigma_slam/save_map "{name: ''}" saves into map_dir)
       roslaunch sigma_robot sim.launch mcl:=true map:=office   (localize in $ROS_HOME/maps/office)
     slam:=true or mcl:=true include the pipeline. The ground truth (/ground_truth/odom, frame
     world) appears in rviz through a static tf published by the simulator (~world_tf): map ->
     world with slam/mcl, odom -> world otherwise (world is a leaf; odom keeps one parent).
     Topics, frames and parameters: docs/sim.md and src/sim/ros/sim_nodelet.cc. -->
<launch>
  <arg name="world" default="office" doc="world name (worlds/NAME.yaml) or a path to a world .yaml"/>
  <arg name="headless" default="true" doc="false: also start rviz (launch/rviz.launch)"/>
  <arg name="pipeline" default="false" doc="true: include launch/pipeline.launch (features + visual odometry)"/>
  <arg name="slam" default="false" doc="true: the pipeline with sigma_slam (mapping run)"/>
  <arg name="mcl" default="false" doc="true: the pipeline with sigma_mcl in the saved map map_dir"/>
  <arg name="map" default="office" doc="map name: the folder $ROS_HOME/maps/NAME"/>
  <arg name="map_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/maps/' + arg('map'))"
       doc="map folder sigma_slam saves into and sigma_mcl loads (default $ROS_HOME/maps/MAP)"/>
  <arg name="map_anchor" default="$(eval 'start' if arg('slam') else 'world')"
       doc="how the map frame sits in the world, for the ground-truth tf: start (the sigma_slam nodelet's map: origin at the start pose) or world (a map built by slam_offline on a simulator bag)"/>
  <arg name="particles" default="500" doc="particle count of sigma_slam / sigma_mcl"/>
  <arg name="rate" default="15" doc="stereo frame rate [Hz]"/>
  <arg name="resolution" default="320x240" doc="image size WxH"/>
  <arg name="seed" default="0" doc="pixel and odometry noise seed"/>
  <arg name="pixel_noise" default="2.0" doc="image noise std [grey levels]"/>
  <arg name="exposure" default="0.0" doc="motion blur exposure [s]"/>
  <arg name="publish_depth" default="false" doc="true depth image on stereo/left/depth"/>
  <arg name="publish_clock" default="false" doc="publish /clock and set /use_sim_time"/>
  <arg name="realtime_factor" default="1.0" doc="simulated seconds per wall second"/>
  <arg name="start" default="" doc="robot start pose '[x, y, yaw_deg]' (default: the world's start)"/>
  <arg name="manager" default="" doc="load the simulator into this nodelet manager instead of running sim_node"/>

  <arg name="_with_pipeline" value="$(eval arg('pipeline') or arg('slam') or arg('mcl'))"/>
  <arg name="_world_tf" value="$(eval ('map_start' if arg('map_anchor') == 'start' else 'map') if (arg('slam') or arg('mcl')) else 'odom')"/>
  <arg name="nav" default="false" doc="true: include launch/navigation.launch (map loader, localization, navigator)"/>
  <arg name="nav_localization" default="mcl" doc="navigation.launch localization: mcl (sigma-MCL in the shipped sigma-SLAM map maps/WORLD) | ground_truth | none"/>
  <arg name="nav_map_dir" default="" doc="sigma-MCL map directory for nav:=true (empty: maps/WORLD, the shipped map)"/>

  <group if="$(eval publish_clock)">
    <param name="/use_sim_time" value="true"/>
  </group>

  <node if="$(eval manager == '')" pkg="sigma_robot" type="sim_node" name="sim" output="screen"
        required="true">
    <param name="world" value="$(arg world)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="resolution" value="$(arg resolution)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="pixel_noise" value="$(arg pixel_noise)"/>
    <param name="exposure" value="$(arg exposure)"/>
    <param name="publish_depth" value="$(arg publish_depth)"/>
    <param name="publish_clock" value="$(arg publish_clock)"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
    <param name="world_tf" value="$(arg _world_tf)"/>
    <rosparam unless="$(eval start == '')" param="start" subst_value="true">$(arg start)</rosparam>
  </node>
  <node unless="$(eval manager == '')" pkg="nodelet" type="nodelet" name="sim" output="screen"
        args="load sigma_robot/SimNodelet $(arg manager)" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="resolution" value="$(arg resolution)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="pixel_noise" value="$(arg pixel_noise)"/>
    <param name="exposure" value="$(arg exposure)"/>
    <param name="publish_depth" value="$(arg publish_depth)"/>
    <param name="publish_clock" value="$(arg publish_clock)"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
    <param name="world_tf" value="$(arg _world_tf)"/>
    <rosparam unless="$(eval start == '')" param="start" subst_value="true">$(arg start)</rosparam>
  </node>

  <include if="$(arg _with_pipeline)" file="$(find sigma_robot)/launch/pipeline.launch">
    <arg name="slam" value="$(arg slam)"/>
    <arg name="mcl" value="$(arg mcl)"/>
    <arg name="map_dir" value="$(arg map_dir)"/>
    <arg name="particles" value="$(arg particles)"/>
  </include>
  <include if="$(arg nav)" file="$(find sigma_robot)/launch/navigation.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="localization" value="$(arg nav_localization)"/>
    <arg name="map_dir" value="$(arg nav_map_dir)"/>
    <!-- sigma-MCL's initial pose: the start pose when given, else global localization -->
    <arg name="initial_pose_x" value="$(eval float(start.strip('[] ').split(',')[0]) if start else 'nan')"/>
    <arg name="initial_pose_y" value="$(eval float(start.strip('[] ').split(',')[1]) if start else 'nan')"/>
    <arg name="initial_pose_a" value="$(eval float(start.strip('[] ').split(',')[2]) * 3.141592653589793 / 180 if start else 0.0)"/>
  </include>
  <include unless="$(arg headless)" file="$(find sigma_robot)/launch/rviz.launch">
    <arg name="fixed_frame" value="$(eval 'map' if (arg('slam') or arg('mcl')) else 'odom')"/>
  </include>
</launch>
