<!-- The stack on the simulator with inputs that a fault-injection test can cut (included by
     test/ros/fault_*.test and bench/bench_safety.py; not a test itself).
     The simulator runs as in sim.launch (stack:=false). Between it and the stack, topic_tools/mux
     nodes pass the depth image, the scan, the odometry and /tf on to /faulty/...; a test selects
     '__none' on mux_<input>/select to cut one (the camera is cut with the simulator's own
     /sim/camera_enabled). The stack - the nodes sim.launch starts, with respawn and the
     diagnostic aggregator - reads /faulty/... through remaps, and its commands reach the base
     through cmd_vel_mux on /cmd_vel as in sim.launch. With shift:=true the test's time-shift relay
     (test/ros/fault_time_shift.py) republishes every input, /clock and /tf with stamps that can
     jump back (a bag restarting), instead of the muxes. -->
<launch>
  <arg name="scenario" default="$(find person_follower)/test/ros/scenarios/fault_loop.yaml"/>
  <arg name="map" default="atrium"/>
  <arg name="localizer" default="false"/>
  <arg name="respawn" default="true"/>
  <!-- The stack's and the simulator's niceness, as sim.launch's (bench_safety.py's option stack-nice) -->
  <arg name="nice" default="-5"/>
  <arg name="shift" default="false"/>
  <!-- shift:=true: the stack's clock starts this far ahead of the simulator's (s; the relay's
       ~start_ahead_s), so that a test can jump it back at once -->
  <arg name="shift_start_ahead_s" default="0.0"/>
  <arg name="start_x" default="15.0"/>
  <arg name="start_y" default="-4.5"/>
  <arg name="start_yaw" default="0.0"/>
  <arg name="detector" default=""/>   <!-- '' the simulated world's (ground_truth), or ssd -->
  <arg name="identity_model" default=""/>   <!-- '' the config's (appearance), or hsv -->
  <!-- The appearance model learns the target at INIT from the person centred nearer than this
       ('' the config's, 2 m); the loop's target walks off at 2 s and waits 2.5 m ahead. -->
  <arg name="init_max_distance_m" default=""/>
  <!-- A file: person_detector runs the stall sampler (config/stall_sampler.yaml) and appends its
       records there ('' = no sampler; bench_safety.py's option stall-sampler). -->
  <arg name="stall_sampler" default=""/>

  <include file="$(find person_follower)/launch/sim.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="map" value="$(arg map)"/>
    <arg name="stack" value="false"/>
    <!-- The stack below publishes /follower_controller/state: the target stands at its start
         until INIT is done. Without it (stack:=false's default) the target walked off at 2 s
         whether learned or not, and a stack started late on a loaded machine (the identifier up at
         1.4-3 s) never learned it (INIT for ever: fault_kills and bench_safety runs lost). -->
    <arg name="target_waits_for_init" value="true"/>
    <arg name="diagnostics" value="false"/>
    <arg name="localizer" value="$(arg localizer)"/>
    <arg name="nice" value="$(arg nice)"/>
  </include>

  <group unless="$(arg shift)">
    <node pkg="topic_tools" type="mux" name="mux_depth" args="/faulty/camera/depth_registered/image_raw
          /camera/depth_registered/image_raw mux:=mux_depth"/>
    <node pkg="topic_tools" type="mux" name="mux_scan" args="/faulty/scan /scan mux:=mux_scan"/>
    <node pkg="topic_tools" type="mux" name="mux_odom" args="/faulty/odom /odom mux:=mux_odom"/>
    <node pkg="topic_tools" type="mux" name="mux_tf" args="/faulty/tf /tf mux:=mux_tf"/>
  </group>
  <group if="$(arg shift)">
    <node pkg="person_follower" type="fault_time_shift.py" name="time_shift">
      <param name="start_ahead_s" value="$(arg shift_start_ahead_s)"/>
    </node>
  </group>

  <group>
    <remap from="/camera/depth_registered/image_raw" to="/faulty/camera/depth_registered/image_raw"/>
    <remap from="/scan" to="/faulty/scan"/>
    <remap from="/odom" to="/faulty/odom"/>
    <remap from="/tf" to="/faulty/tf"/>
    <remap if="$(arg shift)" from="/camera/rgb/image_raw" to="/faulty/camera/rgb/image_raw"/>
    <remap if="$(arg shift)" from="/camera/rgb/camera_info" to="/faulty/camera/rgb/camera_info"/>
    <remap if="$(arg shift)" from="/sim/ground_truth/boxes" to="/faulty/sim/ground_truth/boxes"/>
    <remap if="$(arg shift)" from="/clock" to="/faulty/clock"/>
    <!-- The stack as sim.launch starts it. -->
    <include file="$(find person_follower)/launch/perception.launch">
      <arg name="world" value="$(find person_follower)/config/sim_world.yaml"/>
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="nice" value="$(arg nice)"/>
      <arg name="backend" value="$(arg detector)"/>
      <arg name="identity_model" value="$(arg identity_model)"/>
      <arg name="init_max_distance_m" value="$(arg init_max_distance_m)"/>
    </include>
    <group if="$(eval arg('stall_sampler') != '')">
      <rosparam file="$(find person_follower)/config/stall_sampler.yaml" command="load" ns="person_detector"/>
      <param name="person_detector/stall_sampler/enabled" value="true"/>
      <param name="person_detector/stall_sampler/output_path" value="$(arg stall_sampler)"/>
    </group>
    <include file="$(find person_follower)/launch/prediction.launch">
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="nice" value="$(arg nice)"/>
    </include>
    <group>
      <remap from="cmd_vel" to="/cmd_vel_mux/navigation"/>
      <include file="$(find follower_nav)/launch/nav.launch">
        <arg name="map_file" value="$(find person_follower)/maps/$(arg map).yaml"/>
        <arg name="use_localizer" value="$(arg localizer)"/>
        <arg name="initial_pose_x" value="$(arg start_x)"/>
        <arg name="initial_pose_y" value="$(arg start_y)"/>
        <arg name="initial_pose_a" value="$(arg start_yaw)"/>
        <arg name="respawn" value="$(arg respawn)"/>
        <arg name="nice" value="$(arg nice)"/>
      </include>
    </group>
    <include file="$(find person_follower)/launch/control_core.launch">
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="nice" value="$(arg nice)"/>
    </include>
    <include file="$(find person_follower)/launch/diagnostics.launch">
      <arg name="simulator" value="true"/>
    </include>
  </group>
</launch>
