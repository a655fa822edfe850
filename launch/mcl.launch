<!-- sigma_mcl on live stereo topics in a saved map (amcl's role): the vision pipeline with
     sigma_mcl in one nodelet manager; sigma_mcl also publishes the map's grid on latched /map.
       roslaunch sigma_robot mcl.launch map:=office [initial_pose_x:=8 initial_pose_y:=5]
     Without an initial pose the filter localizes globally; rviz's "2D Pose Estimate"
     (initialpose) resets it. Live-tunable: cfg/SigmaMcl.cfg (rqt_reconfigure, dynparam). -->
<launch>
  <arg name="map" default="office" doc="map name: loads $ROS_HOME/maps/NAME"/>
  <arg name="map_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/maps/' + arg('map'))" doc="map folder to load (default $ROS_HOME/maps/MAP)"/>
  <arg name="particles" default="500" doc="particles at the start (global localization)"/>
  <arg name="min_particles" default="0" doc="KLD-sampling lower bound (0 = particles: fixed count)"/>
  <arg name="max_particles" default="0" doc="KLD-sampling upper bound (0 = particles: fixed count)"/>
  <arg name="initial_pose_x" default="nan" doc="initial base x in the map [m] (nan: global localization)"/>
  <arg name="initial_pose_y" default="nan" doc="initial base y in the map [m]"/>
  <arg name="initial_pose_a" default="0.0" doc="initial base yaw in the map [rad]"/>
  <arg name="params" default="" doc="optional platform parameter file"/>
  <arg name="output" default="screen" doc="node output: screen or log"/>
  <include file="$(find sigma_robot)/launch/pipeline.launch">
    <arg name="mcl" value="true"/>
    <arg name="map_dir" value="$(arg map_dir)"/>
    <arg name="particles" value="$(arg particles)"/>
    <arg name="params" value="$(arg params)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <group ns="sigma_mcl">
    <param name="min_particles" value="$(arg min_particles)"/>
    <param name="max_particles" value="$(arg max_particles)"/>
    <param name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <param name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <param name="initial_pose_a" value="$(arg initial_pose_a)"/>
  </group>
</launch>
