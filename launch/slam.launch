<!-- sigma_slam on live stereo topics (a robot from bringup.launch, or a simulator started
     alone): the vision pipeline with sigma_slam in one nodelet manager.
       roslaunch sigma_robot slam.launch map:=lab particles:=300
       rosservice call /sigma_slam/save_map "{name: ''}"   (writes map_dir, returns its path)
     Live-tunable: rosrun rqt_reconfigure rqt_reconfigure (sigma_slam: cfg/SigmaSlam.cfg). -->
<launch>
  <arg name="map" default="map" doc="map name: saves into $ROS_HOME/maps/NAME"/>
  <arg name="map_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/maps/' + arg('map'))" doc="map folder ~save_map writes (default $ROS_HOME/maps/MAP)"/>
  <arg name="particles" default="500" doc="sigma_slam particles (fixed for a run)"/>
  <arg name="params" default="" doc="optional platform parameter file (e.g. $(find sigma_robot)/params/kitti.yaml)"/>
  <arg name="output" default="screen" doc="node output: screen or log"/>
  <include file="$(find sigma_robot)/launch/pipeline.launch">
    <arg name="slam" value="true"/>
    <arg name="map_dir" value="$(arg map_dir)"/>
    <arg name="particles" value="$(arg particles)"/>
    <arg name="params" value="$(arg params)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
</launch>
