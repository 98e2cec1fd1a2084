<!-- The paper's Node 1: person detection + tracking, target identification and map positions.
     roslaunch person_follower perception.launch backend:=ssd
     Include it from sim.launch / vision.launch. sim.launch lays config/sim_world.yaml over its
     parameters (surface_to_axis_m 0.2 for the simulator's people); a launch file including this one
     after sim.launch passes surface_to_axis_m:=0.2 itself (its parameter comes later and wins). -->
<launch>
  <arg name="backend" default="ssd" doc="detector backend: ssd, caffe, hog or ground_truth"/>
  <arg name="image_topic" default="/camera/rgb/image_raw" doc="colour image"/>
  <arg name="depth_topic" default="/camera/depth_registered/image_raw" doc="registered depth (32FC1 m or 16UC1 mm)"/>
  <arg name="camera_info_topic" default="/camera/rgb/camera_info" doc="colour camera intrinsics"/>
  <arg name="ground_truth_topic" default="/sim/ground_truth/boxes" doc="simulator boxes (backend ground_truth)"/>
  <arg name="follower_state_topic" default="/follower_controller/state" doc="controller state for the gates"/>
  <arg name="map_frame" default="map" doc="frame of the published positions"/>
  <arg name="learn_colour_at_start" default="false" doc="INIT: learn the target HSV range at start"/>
  <arg name="init_max_distance_m" default="" doc="INIT: learn the person centred nearer than this, m ('': the config's)"/>
  <arg name="identity_model" default="" doc="appearance or hsv ('': the config's, appearance; hsv is the paper's)"/>
  <arg name="surface_to_axis_m" default="0.15" doc="clothes surface to body axis, m (simulator people: 0.2)"/>
  <arg name="caffe_prototxt" default="" doc="MobileNet-SSD prototxt (backend caffe)"/>
  <arg name="caffe_model" default="" doc="MobileNet-SSD caffemodel (backend caffe)"/>
  <arg name="gt_miss_rate" default="0.0" doc="ground_truth backend: probability of missing a person"/>
  <arg name="gt_jitter_px" default="0.0" doc="ground_truth backend: box edge noise, px"/>
  <arg name="required" default="false" doc="stop the launch when a perception node dies (not with respawn)"/>
  <arg name="respawn" default="false" doc="restart a node that dies (follow.launch and sim.launch set true)"/>
  <arg name="respawn_delay" default="1.0" doc="wait this long before restarting a dead node, s"/>

  <node pkg="person_follower" type="person_detector" name="person_detector" output="screen" required="$(arg required)"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <rosparam file="$(find person_follower)/config/person_detector.yaml" command="load"/>
    <param name="backend" value="$(arg backend)"/>
    <param name="image_topic" value="$(arg image_topic)"/>
    <param name="ground_truth_topic" value="$(arg ground_truth_topic)"/>
    <param name="caffe_prototxt" value="$(arg caffe_prototxt)"/>
    <param name="caffe_model" value="$(arg caffe_model)"/>
    <param name="gt_miss_rate" value="$(arg gt_miss_rate)"/>
    <param name="gt_jitter_px" value="$(arg gt_jitter_px)"/>
  </node>

  <node pkg="person_follower" type="target_identifier" name="target_identifier" output="screen" required="$(arg required)"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <rosparam file="$(find person_follower)/config/target_identifier.yaml" command="load"/>
    <param name="detections_topic" value="person_detector/detections"/>
    <param name="image_topic" value="$(arg image_topic)"/>
    <param name="depth_topic" value="$(arg depth_topic)"/>
    <param name="camera_info_topic" value="$(arg camera_info_topic)"/>
    <param name="follower_state_topic" value="$(arg follower_state_topic)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="learn_colour_at_start" value="$(arg learn_colour_at_start)"/>
    <param name="surface_to_axis_m" value="$(arg surface_to_axis_m)"/>
    <param if="$(eval arg('identity_model') != '')" name="identity_model" value="$(arg identity_model)"/>
    <param if="$(eval arg('init_max_distance_m') != '')" name="init_max_distance_m" type="double"
           value="$(arg init_max_distance_m)"/>
  </node>
</launch>
