<!-- Navigation: map loader (/map, /map_metadata, static_map) + localization + the navigator
     (move_base interface; docs/navigation.md). Include it beside a robot or the simulator:
       roslaunch sigma_robot sim.launch world:=office nav:=true
       roslaunch sigma_robot navigation.launch map:=maps/office/grid.yaml localization:=mcl map_dir:=maps/office -->
<launch>
  <arg name="world" default="office" doc="simulator world whose true grid is the default map"/>
  <arg name="map" default="$(find sigma_robot)/worlds/$(arg world)_grid.yaml" doc="map_server YAML of the static layer"/>
  <arg name="localization" default="ground_truth" doc="mcl (sigma-MCL in map_dir) | ground_truth (simulator only) | none (another node publishes map -> odom)"/>
  <arg name="map_dir" default="" doc="sigma-MCL map directory (landmarks.bin ...), for localization:=mcl"/>
  <arg name="follower" default="pomdp" doc="pomdp (thesis B.2.2) | pure_pursuit (baseline)"/>
  <arg name="planner" default="astar" doc="bfs | astar | ompl"/>
  <arg name="obstacle_memory" default="true" doc="false reproduces the thesis (obstacles forgotten out of view)"/>
  <arg name="seed" default="1" doc="OMPL seed"/>

  <node pkg="sigma_robot" type="map_loader" name="map_loader" args="$(arg map)" required="true"/>

  <node if="$(eval localization == 'ground_truth')" pkg="sigma_robot" type="ground_truth_localizer.py"
        name="ground_truth_localizer"/>
  <node if="$(eval localization == 'mcl')" pkg="sigma_robot" type="sigma_mcl_node" name="sigma_mcl">
    <param name="map_dir" value="$(arg map_dir)"/>
    <remap from="sigma_mcl/pose" to="amcl_pose"/>
  </node>

  <node pkg="sigma_robot" type="navigator_node" name="navigator" output="screen" required="true">
    <param name="follower" value="$(arg follower)"/>
    <param name="planner" value="$(arg planner)"/>
    <param name="obstacle_memory" value="$(arg obstacle_memory)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
</launch>
