<!-- The vision pipeline in one nodelet manager (zero-copy between nodelets):
       stereo/left|right/image_raw + camera_info
         -> sigma_robot/SiftStereoNodelet     (sift_stereo)   -> stereo/features
         -> sigma_robot/VisualOdometryNodelet (visual_odometry) -> vo/odom
         -> sigma_robot/SigmaSlamNodelet      (sigma_slam, slam:=true; saves into map_dir)
         -> sigma_robot/SigmaMclNodelet       (sigma_mcl,  mcl:=true;  loads map_dir)
     Included by bringup.launch (real robot) and sim.launch (simulator); topics are relative, so
     the whole pipeline can be pushed into a namespace with <group ns=...>.
     Each stage has its own switch: features and vo are on by default; slam and mcl are off
     (mcl needs a saved map in map_dir). -->
<launch>
  <!-- name of the nodelet manager the stages are loaded into -->
  <arg name="manager" default="sigma_manager"/>
  <!-- start that manager here (false when the includer already runs one) -->
  <arg name="start_manager" default="true"/>
  <!-- stages -->
  <arg name="features" default="true"/>
  <arg name="vo" default="true"/>
  <arg name="slam" default="false"/>
  <arg name="mcl" default="false"/>
  <!-- map folder (maps/<name>/): sigma_slam saves into it, sigma_mcl loads it -->
  <arg name="map_dir" default="$(find sigma_robot)/maps/office"/>
  <!-- prefix for node output -->
  <arg name="output" default="log"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)"
        args="manager" output="$(arg output)">
    <param name="num_worker_threads" value="4"/>
  </node>

  <node if="$(arg features)" pkg="nodelet" type="nodelet" name="sift_stereo"
        args="load sigma_robot/SiftStereoNodelet $(arg manager)" output="$(arg output)">
  </node>

  <node if="$(arg vo)" pkg="nodelet" type="nodelet" name="visual_odometry"
        args="load sigma_robot/VisualOdometryNodelet $(arg manager)" output="$(arg output)">
  </node>

  <node if="$(arg slam)" pkg="nodelet" type="nodelet" name="sigma_slam"
        args="load sigma_robot/SigmaSlamNodelet $(arg manager)" output="$(arg output)">
    <param name="map_dir" value="$(arg map_dir)"/>
  </node>

  <node if="$(arg mcl)" pkg="nodelet" type="nodelet" name="sigma_mcl"
        args="load sigma_robot/SigmaMclNodelet $(arg manager)" output="$(arg output)">
    <param name="map_dir" value="$(arg map_dir)"/>
  </node>
</launch>
