<!-- Navigation: map loader (/map, /map_metadata, static_map) + localization + the navigator
     (move_base interface; docs/navigation.md). Include it beside a robot or the simulator:
       roslaunch sigma_robot sim.launch world:=office nav:=true        (sigma-MCL in maps/office)
       roslaunch sigma_robot sim.launch world:=office nav:=true nav_localization:=ground_truth
       roslaunch sigma_robot navigation.launch map_dir:=/path/to/map localization:=mcl
     localization:=mcl runs the vision pipeline (features, VO) with sigma_mcl in map_dir (the
     shipped sigma-SLAM map of the world, `make maps`); the static layer is then that map's grid.
     sigma_mcl's own copy of the grid goes to mcl_map, so /map has one publisher (map_loader). -->
<launch>
  <arg name="world" default="office" doc="simulator world whose true grid is the default map"/>
  <arg name="localization" default="mcl" doc="mcl (sigma-MCL in map_dir) | ground_truth (simulator only) | none (another node publishes map -> odom)"/>
  <arg name="map_name" default="$(eval 'office' if world in ('office_walker', 'office_people') else world)"
       doc="shipped map folder maps/NAME of the world (office_walker / office_people: the office's)"/>
  <arg name="map_dir" default="" doc="sigma-MCL map directory (landmarks.bin, grid.yaml), for localization:=mcl; empty: the shipped sigma-SLAM map maps/MAP_NAME"/>
  <arg name="_map_dir" value="$(eval map_dir if map_dir else find('sigma_robot') + '/maps/' + map_name)"/>
  <arg name="map" doc="map_server YAML of the static layer (default: map_dir's sigma-SLAM grid with localization:=mcl, the world's true grid otherwise)"
       default="$(eval (_map_dir + '/grid.yaml') if localization == 'mcl' else (find('sigma_robot') + '/worlds/' + world + '_grid.yaml'))"/>
  <arg name="particles" default="300" doc="sigma-MCL particles"/>
  <arg name="initial_pose_x" default="nan" doc="sigma-MCL initial base x in the map [m] (nan: global localization)"/>
  <arg name="initial_pose_y" default="nan" doc="sigma-MCL initial base y [m]"/>
  <arg name="initial_pose_a" default="0.0" doc="sigma-MCL initial base yaw [rad]"/>
  <arg name="lost_frames" default="30" doc="sigma-MCL: consecutive lost-track frames before re-seeding from the dual proposal (the node default, 10 since 2026-12-15, was 2: it re-seeded ~50 times in 15 min of navigation, some onto wrong poses 8-18 m away)"/>
  <arg name="follower" default="pomdp" doc="pomdp (thesis B.2.2) | pure_pursuit (baseline)"/>
  <arg name="planner" default="astar" doc="bfs | astar | ompl"/>
  <arg name="obstacle_memory" default="true" doc="false reproduces the thesis (obstacles forgotten out of view)"/>
  <arg name="seed" default="1" doc="OMPL seed"/>
  <arg name="floor_model" doc="floor disparity model (nav_train_floor): the reception's stone floor has its own (models/floor_reception.yaml), the other worlds models/floor_sim.yaml"
       default="$(eval find('sigma_robot') + '/models/' + ('floor_reception.yaml' if world == 'reception' else 'floor_sim.yaml'))"/>

  <node pkg="sigma_robot" type="map_loader" name="map_loader" args="$(arg map)" required="true"/>

  <node if="$(eval localization == 'ground_truth')" pkg="sigma_robot" type="ground_truth_localizer.py"
        name="ground_truth_localizer"/>
  <group if="$(eval localization == 'mcl')">
    <remap from="map" to="mcl_map"/>
    <remap from="map_metadata" to="mcl_map_metadata"/>
    <include file="$(find sigma_robot)/launch/pipeline.launch">
      <arg name="manager" value="nav_vision_manager"/>
      <arg name="mcl" value="true"/>
      <arg name="map_dir" value="$(arg _map_dir)"/>
      <arg name="particles" value="$(arg particles)"/>
    </include>
    <group ns="sigma_mcl">
      <param name="initial_pose_x" value="$(arg initial_pose_x)"/>
      <param name="initial_pose_y" value="$(arg initial_pose_y)"/>
      <param name="initial_pose_a" value="$(arg initial_pose_a)"/>
      <param name="lost_frames" value="$(arg lost_frames)"/>
    </group>
  </group>

  <node pkg="sigma_robot" type="navigator_node" name="navigator" output="screen" required="true">
    <param name="follower" value="$(arg follower)"/>
    <param name="planner" value="$(arg planner)"/>
    <param name="obstacle_memory" value="$(arg obstacle_memory)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="floor_model" value="$(arg floor_model)"/>
  </node>
</launch>
