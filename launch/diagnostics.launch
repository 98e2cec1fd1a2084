<!-- Health of the follower: diagnostic_aggregator (Debian's libdiagnostic-aggregator-tools) groups
     every node's /diagnostics (diagnostic_updater, follower_nav.ros_health) into /diagnostics_agg
     (Perception, Prediction, Navigation, Control; Simulator with simulator:=true).
       roslaunch person_follower diagnostics.launch      (follow, sim and control launch it)
       rosrun person_follower rosdiagnostic              (Debian's rosdiagnostic: what is wrong)
       rostopic echo /diagnostics_agg -->
<launch>
  <arg name="simulator" default="false" doc="also a group for the simulator's statuses"/>
  <arg name="respawn" default="true" doc="restart the aggregator when it dies"/>
  <node pkg="diagnostic_aggregator" type="aggregator_node" name="diagnostic_aggregator"
        respawn="$(arg respawn)" respawn_delay="1.0">
    <rosparam file="$(find person_follower)/config/diagnostic_aggregator.yaml" command="load"/>
    <rosparam if="$(arg simulator)" file="$(find person_follower)/config/diagnostic_aggregator_simulator.yaml"
              command="load" ns="analyzers"/>
  </node>
</launch>
