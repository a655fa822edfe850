<!-- The perception nodes (docs/perception.md): face detector, people map, tray monitor.
     roslaunch sigma_robot perception.launch [faces:=true] [people_map:=true] [tray:=false]
     With the simulator: roslaunch sigma_robot sim.launch world:=reception, sim_node with
     ~publish_color and ~publish_depth true, and a static map on `map` (map_server
     worlds/reception_grid.yaml, or sigma_mcl). -->
<launch>
  <arg name="faces" default="true" doc="start face_detector_node (faces, ~debug_image)"/>
  <arg name="method" default="skin" doc="face detector: skin (Appendix A) or cascade (OpenCV Haar)"/>
  <arg name="skin_model" default="" doc="face_train YAML of the skin colour model (empty: thesis defaults)"/>
  <arg name="floor_frame" default="base_link" doc="z-up frame on the floor for the face height prior (empty: off)"/>
  <arg name="people_map" default="true" doc="start people_map_node (people_map, people)"/>
  <arg name="tray" default="false" doc="start tray_monitor_node on tray/image_raw (tray/level, tray/event)"/>
  <arg name="tray_sim" default="false" doc="also start the simulated tray camera (sim_tray)"/>
  <arg name="tray_scene" default="thesis" doc="sim_tray scene: worlds/tray_NAME.yaml or a path"/>
  <arg name="image" default="stereo/left/image_color" doc="colour image topic"/>
  <arg name="depth" default="stereo/left/depth" doc="registered depth topic (32FC1 m or 16UC1 mm)"/>
  <arg name="camera_info" default="stereo/left/camera_info" doc="camera_info of the colour image"/>

  <node if="$(arg faces)" pkg="sigma_robot" type="face_detector_node" name="face_detector" output="screen">
    <param name="method" value="$(arg method)"/>
    <param name="skin_model" value="$(arg skin_model)"/>
    <param name="floor_frame" value="$(arg floor_frame)"/>
    <remap from="stereo/left/image_color" to="$(arg image)"/>
    <remap from="stereo/left/depth" to="$(arg depth)"/>
    <remap from="stereo/left/camera_info" to="$(arg camera_info)"/>
  </node>
  <node if="$(arg people_map)" pkg="sigma_robot" type="people_map_node" name="people_map" output="screen">
    <param name="skin_model" value="$(arg skin_model)"/>
    <remap from="stereo/left/image_color" to="$(arg image)"/>
    <remap from="stereo/left/depth" to="$(arg depth)"/>
    <remap from="stereo/left/camera_info" to="$(arg camera_info)"/>
  </node>
  <node if="$(arg tray)" pkg="sigma_robot" type="tray_monitor_node" name="tray_monitor" output="screen"/>
  <node if="$(arg tray_sim)" pkg="sigma_robot" type="sim_tray" name="sim_tray">
    <param name="scene" value="$(arg tray_scene)"/>
  </node>
</launch>
