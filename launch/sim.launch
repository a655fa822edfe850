<!-- The simulated robot (headless by default) plus the processing pipeline.
     roslaunch sigma_robot sim.launch world:=office headless:=true [pipeline:=true]
     Topics, frames and parameters: docs/sim.md and src/sim/ros/sim_nodelet.cc. -->
<launch>
  <arg name="world" default="office"/>          <!-- worlds/NAME.yaml or a path to a .yaml -->
  <arg name="headless" default="true"/>         <!-- false: also start rviz (launch/rviz.launch) -->
  <arg name="pipeline" default="false"/>        <!-- true: include launch/pipeline.launch -->
  <arg name="rate" default="15"/>               <!-- stereo frame rate [Hz] -->
  <arg name="resolution" default="320x240"/>    <!-- image size WxH -->
  <arg name="seed" default="0"/>                <!-- pixel and odometry noise seed -->
  <arg name="pixel_noise" default="2.0"/>       <!-- grey levels -->
  <arg name="exposure" default="0.0"/>          <!-- motion blur exposure [s] -->
  <arg name="publish_depth" default="false"/>   <!-- true depth on stereo/left/depth -->
  <arg name="publish_clock" default="false"/>   <!-- publish /clock (set use_sim_time too) -->
  <arg name="realtime_factor" default="1.0"/>   <!-- simulated seconds per wall second -->
  <arg name="manager" default=""/>              <!-- load into this nodelet manager instead of sim_node -->
  <arg name="nav" default="false" doc="true: include launch/navigation.launch (map loader, localization, navigator)"/>
  <arg name="nav_localization" default="ground_truth" doc="navigation.launch localization: mcl | ground_truth | none"/>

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
  </node>
  <node unless="$(eval manager == '')" pkg="nodelet" type="nodelet" name="sim" output="screen"
        args="load sigma_robot/SimNodelet $(arg manager)">
    <param name="world" value="$(arg world)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="resolution" value="$(arg resolution)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="pixel_noise" value="$(arg pixel_noise)"/>
    <param name="exposure" value="$(arg exposure)"/>
    <param name="publish_depth" value="$(arg publish_depth)"/>
    <param name="publish_clock" value="$(arg publish_clock)"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
  </node>

  <include if="$(arg pipeline)" file="$(find sigma_robot)/launch/pipeline.launch"/>
  <include if="$(arg nav)" file="$(find sigma_robot)/launch/navigation.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="localization" value="$(arg nav_localization)"/>
  </include>
  <include unless="$(arg headless)" file="$(find sigma_robot)/launch/rviz.launch"/>
</launch>
