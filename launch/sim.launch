<!-- The simulated robot: the stage-free kinematic simulator on sim time, and rviz.
     roslaunch person_follower sim.launch scenario:=paper_two_corners rviz:=true speed:=1.0 -->
<launch>
  <arg name="scenario" default="paper_two_corners" doc="scenario name under scenarios/ or a path to a YAML file"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/follow.rviz"/>
  <arg name="speed" default="1.0" doc="simulated seconds per wall-clock second"/>
  <arg name="camera_rate" default="30.0" doc="simulated RGB-D frame rate, Hz"/>
  <arg name="publish_map_to_odom" default="true" doc="false when a localizer publishes map -> odom"/>
  <arg name="odom_noise" default="0.0" doc="odometry noise, fraction of the motion (translation and rotation)"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="person_follower" type="simulator" name="simulator" output="screen" required="true">
    <rosparam file="$(find person_follower)/config/simulator.yaml" command="load"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param name="speed_factor" value="$(arg speed)"/>
    <param name="camera_rate_hz" value="$(arg camera_rate)"/>
    <param name="publish_map_to_odom" value="$(arg publish_map_to_odom)"/>
    <param name="odom_noise_translation" value="$(arg odom_noise)"/>
    <param name="odom_noise_rotation" value="$(arg odom_noise)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find person_follower)/rviz/follow.rviz"/>
</launch>
