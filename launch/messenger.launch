<!-- HOMER the messenger (issue 15; docs/messenger.md): the executive (POMDP or MS-MDP over the
     real behaviours: move_base, sigma-MCL, the page, speech), the 1-Hz observation node, the face
     detector, speech and, in the simulator, the simulated sender / receiver answering the page.
     The simulator, the map and the navigator must run too (run_task messenger starts them:
       .ws/devel/lib/sigma_robot/run_task messenger - -policy pomdp - -world office - -seed 2 - -out DIR) -->
<launch>
  <arg name="policy" default="pomdp" doc="pomdp (Ch. 4) | msmdp (Ch. 3)"/>
  <arg name="arbiter" default="priority" doc="MS-MDP arbiter: priority (navigator first) | value"/>
  <arg name="policy_file" default="" doc="solved Perseus alpha file (empty: solved once, cached in ROS_HOME/messenger)"/>
  <arg name="people" default="$(find sigma_robot)/worlds/office_people.yaml" doc="people database (names, two locations each, home)"/>
  <arg name="time_limit" default="1200" doc="[sim s] the executive gives up after this"/>
  <arg name="out" default="" doc="directory for executive.json (empty: none)"/>
  <arg name="port" default="0" doc="the page's port (0: any free, published on screen/url)"/>
  <arg name="faces" default="detector" doc="detector: face_detector_node on the colour view | truth: the simulator's /sim/faces"/>
  <arg name="sim" default="true" doc="true: the simulated people answer the page (messenger_sim_people)"/>
  <arg name="sender" default="" doc="simulated sender's name (sim)"/>
  <arg name="receiver" default="" doc="simulated receiver's name (sim)"/>
  <arg name="roles" default="[]" doc="role of each simulator person by index: sender | receiver | someone | walker (sim; judging and answers)"/>
  <arg name="missing_answer" default="false" doc="the sender leaves the receiver's name empty at the first ask (sim)"/>
  <arg name="seed" default="0" doc="reaction-time seed of the simulated people"/>
  <arg name="wav_dir" default="$(optenv ROS_HOME ~/.ros)/speech" doc="one WAV per utterance"/>

  <node pkg="sigma_robot" type="messenger_observations" name="messenger_observations">
    <param name="people" value="$(arg people)"/>
    <remap if="$(eval faces == 'truth')" from="faces" to="/sim/faces"/>
  </node>
  <node pkg="sigma_robot" type="messenger_executive" name="messenger_executive" output="screen">
    <param name="policy" value="$(arg policy)"/>
    <param name="arbiter" value="$(arg arbiter)"/>
    <param name="policy_file" value="$(arg policy_file)"/>
    <param name="people" value="$(arg people)"/>
    <param name="time_limit" value="$(arg time_limit)"/>
    <param name="out" value="$(arg out)"/>
    <param name="port" value="$(arg port)"/>
    <rosparam param="roles" subst_value="true">$(arg roles)</rosparam>
  </node>
  <node pkg="sigma_robot" type="speech_node" name="speech">
    <param name="wav_dir" value="$(arg wav_dir)"/>
    <param name="play" value="false"/>
  </node>
  <node if="$(eval faces == 'detector')" pkg="sigma_robot" type="face_detector_node" name="face_detector">
    <param name="floor_frame" value="base_link"/>
  </node>
  <arg name="battery" default="1.0" doc="simulated battery's initial level (battery_sim, sim only)"/>
  <group if="$(arg sim)">
    <node pkg="sigma_robot" type="battery_sim" name="battery_sim">
      <param name="initial" value="$(arg battery)"/>
    </node>
    <node pkg="sigma_robot" type="messenger_sim_people" name="messenger_sim_people">
      <param name="sender" value="$(arg sender)"/>
      <param name="receiver" value="$(arg receiver)"/>
      <param name="missing_answer" value="$(arg missing_answer)"/>
      <param name="seed" value="$(arg seed)"/>
      <rosparam param="roles" subst_value="true">$(arg roles)</rosparam>
    </node>
  </group>
</launch>
