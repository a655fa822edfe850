<!-- rviz with the sigma_robot view (rviz/sigma.rviz): fixed frame odom, tf, both camera
     images, wheel odometry, visual odometry, the ground-truth path (simulator) and the map. -->
<launch>
  <arg name="config" default="$(find sigma_robot)/rviz/sigma.rviz"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)" required="false"/>
</launch>
