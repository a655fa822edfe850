<!-- The vision pipeline in one nodelet manager (zero-copy between nodelets):
       stereo/left|right/image_raw + camera_info
         -> sigma_robot/SiftStereoNodelet     (sift_stereo)   -> stereo/features
         -> sigma_robot/VisualOdometryNodelet (visual_odometry) -> vo/odom
         -> sigma_robot/SigmaSlamNodelet      (sigma_slam, slam:=true; saves into map_dir)
         -> sigma_robot/SigmaMclNodelet       (sigma_mcl,  mcl:=true;  loads map_dir)
     Included by bringup.launch (real robot), sim.launch (simulator), slam.launch, mcl.launch
     and slam_bag.launch; topics are relative, so the whole pipeline can be pushed into a
     namespace with <group ns=...>. Parameters: params/<node>.yaml (one file per capability,
     the same files the offline tools take with their params flag), then the optional platform file
     `params` (e.g. params/kitti.yaml), then the args below. -->
<launch>
  <arg name="manager" default="sigma_manager" doc="name of the nodelet manager the stages are loaded into"/>
  <arg name="start_manager" default="true" doc="start that manager here (false when the includer already runs one)"/>
  <arg name="features" default="true" doc="run sift_stereo (stereo images -> stereo/features)"/>
  <arg name="vo" default="true" doc="run visual_odometry (stereo/features -> vo/odom)"/>
  <arg name="slam" default="false" doc="run sigma_slam (mapping: map->odom, /map, ~save_map into map_dir)"/>
  <arg name="mcl" default="false" doc="run sigma_mcl (localization in the saved map map_dir: map->odom, amcl_pose, /map)"/>
  <arg name="map" default="office" doc="map name: the folder $ROS_HOME/maps/NAME (default map_dir)"/>
  <arg name="map_dir" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/maps/' + arg('map'))"
       doc="map folder (landmarks.bin, grid.yaml, ...): sigma_slam saves into it, sigma_mcl loads it; default $ROS_HOME/maps/MAP, never the source tree"/>
  <arg name="particles" default="500" doc="particle count of sigma_slam and (at the start) sigma_mcl"/>
  <arg name="params" default="" doc="optional platform parameter file with node sections (e.g. $(find sigma_robot)/params/kitti.yaml), loaded after params/*.yaml"/>
  <arg name="output" default="log" doc="output of the nodes: log or screen"/>

  <rosparam command="load" file="$(find sigma_robot)/params/sift_stereo.yaml"/>
  <rosparam command="load" file="$(find sigma_robot)/params/visual_odometry.yaml"/>
  <rosparam command="load" file="$(find sigma_robot)/params/wheel_odometry.yaml"/>
  <rosparam if="$(eval params != '')" command="load" file="$(arg params)"/>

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
    <param name="particles" value="$(arg particles)"/>
  </node>

  <node if="$(arg mcl)" pkg="nodelet" type="nodelet" name="sigma_mcl"
        args="load sigma_robot/SigmaMclNodelet $(arg manager)" output="$(arg output)">
    <param name="map_dir" value="$(arg map_dir)"/>
    <param name="particles" value="$(arg particles)"/>
  </node>
</launch>
