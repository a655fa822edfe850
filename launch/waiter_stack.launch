<!-- What the waiter needs besides the simulator, for run_task (docs/supervisor.md): the
     navigation (navigation.launch: /map from the world's true grid, localization, the navigator's
     move_base) and the perception (people, tray; perception_launch, or people_from_truth: the
     simulator's true people grouped, a perfect stand-in). In the simulator the tray
     is simulated by sim_people_node (waiter.launch sim:=true) unless the perception has one.
       rosrun sigma_robot run_task waiter (world reception, seed N, out DIR; this file is its
       default stack) -->
<launch>
  <arg name="world" default="reception" doc="simulator world (its true grid is the map)"/>
  <arg name="localization" default="ground_truth" doc="mcl | ground_truth (navigation.launch)"/>
  <arg name="map_dir" default="" doc="sigma-MCL map directory, for localization:=mcl"/>
  <arg name="people" default="world" doc="world: the world file's standing people grouped into `people` | truth: the same from /sim/people | perception: perception_launch does"/>
  <arg name="perception_launch" default="" doc="launch file starting the perception (people clusters)"/>
  <include file="$(find sigma_robot)/launch/navigation.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="localization" value="$(arg localization)"/>
    <arg name="map_dir" value="$(arg map_dir)"/>
  </include>
  <node if="$(eval people == 'truth')" pkg="sigma_robot" type="people_from_truth" name="people_from_truth"/>
  <node if="$(eval people == 'world')" pkg="sigma_robot" type="people_from_truth" name="people_from_truth">
    <param name="world" value="$(arg world)"/>
  </node>
  <include if="$(eval perception_launch != '')" file="$(arg perception_launch)"/>
</launch>
