<!-- José the waiter (thesis Ch. 2): the supervisor (FSA + desirability goal planner + the robot's
     web page), speech and face; in the simulator also the simulated people.
       roslaunch sigma_robot waiter.launch [sim:=true] [world:=reception] [port:=8080]
     The navigator (move_base), sigma-MCL (amcl_pose, particlecloud, global_localization), /map
     and the perception (people, tray/level, tray/event) must run too (sim.launch + their
     launch files; on the robot bringup.launch supervisor:=true supervisor_launch:=this file).
     Topics and parameters: docs/supervisor.md. -->
<launch>
  <arg name="sim" default="false" doc="true: also start the simulated people (sim_people_node)"/>
  <arg name="world" default="reception" doc="simulator world (its home_base is the base)"/>
  <arg name="base" default="" doc="home base [x, y, yaw_deg] in the map; empty: the world's home_base"/>
  <arg name="port" default="8080" doc="the robot screen's web port (0 = any free port)"/>
  <arg name="seed" default="0" doc="seed of the simulated people"/>
  <arg name="max_trips" default="0" doc="trips after which the waiter stops (0 = keep serving)"/>
  <arg name="state_file" default="$(optenv ROS_HOME ~/.ros)/waiter_state.json"
       doc="where the supervisor keeps what it needs to resume after a restart"/>
  <arg name="resume" default="true" doc="resume from state_file when it exists"/>
  <arg name="timeline_file" default="" doc="write the run's timeline JSON here"/>
  <arg name="wav_dir" default="$(optenv ROS_HOME ~/.ros)/speech" doc="one WAV per utterance (no sound device)"/>
  <arg name="play" default="auto" doc="auto | true | false: play the speech with aplay"/>
  <arg name="persons_topic" default="$(eval '/sim/people' if sim else '')"
       doc="people one by one (PersonClusters), for the walkway memory (serving poses off the lines people walk); empty: from the people clusters"/>

  <node pkg="sigma_robot" type="speech_node" name="speech" respawn="true">
    <param name="wav_dir" value="$(arg wav_dir)"/>
    <param name="play" value="$(arg play)"/>
  </node>
  <node pkg="sigma_robot" type="face_node" name="face" respawn="true"/>
  <node pkg="sigma_robot" type="waiter_node" name="waiter" respawn="true" output="screen">
    <param name="world" value="$(arg world)"/>
    <rosparam if="$(eval base != '')" param="base" subst_value="true">$(arg base)</rosparam>
    <param name="port" value="$(arg port)"/>
    <param name="max_trips" value="$(arg max_trips)"/>
    <param name="state_file" value="$(arg state_file)"/>
    <param name="resume" value="$(arg resume)"/>
    <param name="timeline_file" value="$(arg timeline_file)"/>
    <param name="persons_topic" value="$(arg persons_topic)"/>
  </node>
  <node if="$(arg sim)" pkg="sigma_robot" type="sim_people_node" name="sim_people">
    <param name="seed" value="$(arg seed)"/>
    <param name="world" value="$(arg world)"/>
  </node>
</launch>
