<!-- rviz with the sigma_robot view (rviz/sigma.rviz): fixed frame odom (fixed_frame:=map with
     SLAM/MCL), tf, both camera images, wheel odometry, visual odometry, the ground-truth path
     (simulator), the map and the MCL particles.

     The simulator's ground truth (/ground_truth/odom) is in frame `world`; sim.launch has the
     simulator publish the static tf that places it (sim ~world_tf). For a bag or a simulator
     started without it, world_tf:=true here publishes odom -> world: wheel odometry
     starts at the origin of odom when the robot is at its start pose (start_x, start_y,
     start_yaw_deg: the world's `start`, e.g. office: 8 5 0), so odom -> world is the inverse
     of that pose. world stays a leaf of the tf tree (map -> odom from SLAM/MCL is unaffected). -->
<launch>
  <arg name="config" default="$(find sigma_robot)/rviz/sigma.rviz" doc="rviz configuration file"/>
  <arg name="fixed_frame" default="odom" doc="rviz fixed frame (map when SLAM or MCL run)"/>
  <arg name="world_tf" default="false" doc="publish odom -> world from the start pose (only when nothing else places world)"/>
  <arg name="start_x" default="0" doc="robot start x in the world [m] (world_tf)"/>
  <arg name="start_y" default="0" doc="robot start y in the world [m] (world_tf)"/>
  <arg name="start_yaw_deg" default="0" doc="robot start heading in the world [deg] (world_tf)"/>

  <arg name="_th" value="$(eval float(arg('start_yaw_deg')) * pi / 180)"/>
  <arg name="_x" value="$(eval -(float(arg('start_x')) * cos(float(arg('_th'))) + float(arg('start_y')) * sin(float(arg('_th')))))"/>
  <arg name="_y" value="$(eval -(-float(arg('start_x')) * sin(float(arg('_th'))) + float(arg('start_y')) * cos(float(arg('_th')))))"/>
  <arg name="_yaw" value="$(eval -float(arg('_th')))"/>
  <node if="$(arg world_tf)" pkg="tf2_ros" type="static_transform_publisher" name="odom_world_tf"
        args="$(arg _x) $(arg _y) 0 $(arg _yaw) 0 0 odom world"/>

  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg config) -f $(arg fixed_frame)"/>
</launch>
