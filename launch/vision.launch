<!-- The paper's Node 1 on a vision workstation: person detection + tracking, identification
     and map positions, sharing the robot's ROS master. From either machine, with
     ROS_MASTER_URI pointing at the robot and both hosts resolvable (ROS_IP/ROS_HOSTNAME set):
       roslaunch person_follower vision.launch vision_host:=workstation.local
     The camera stays on the robot; its images travel over the network as in the paper. -->
<launch>
  <arg name="vision_host" default="localhost" doc="address of the vision workstation"/>
  <arg name="vision_user" default="" doc="ssh user on it ('' = current user)"/>
  <arg name="env_loader" default="$(find person_follower)/.ws/devel/env.sh"
       doc="script on the workstation that sources its person_follower workspace"/>
  <!-- An arg left '' keeps the nodes' config/*.yaml value; one given replaces it. -->
  <arg name="backend" default="" doc="detector: ssd, caffe, hog ('' = the config's, ssd)"/>
  <arg name="rgb_topic" default="" doc="'' = the configs', /camera/rgb/image_raw"/>
  <arg name="depth_topic" default="" doc="'' = the configs', /camera/depth_registered/image_raw"/>
  <arg name="camera_info_topic" default="" doc="'' = the configs', /camera/rgb/camera_info"/>
  <arg name="learn_colour_at_start" default="true"/>
  <arg name="respawn" default="true" doc="restart a stack node that dies, after respawn_delay (the follower resumes by itself)"/>
  <arg name="respawn_delay" default="1.0" doc="wait this long before restarting a dead node, s"/>
  <arg name="nice" default="-5" doc="niceness of the stack's nodes, [-20, 19]: below 0 they get the cores before ordinary background work (spurious watchdog stops on a loaded machine); below 0 needs root or a limits.conf &quot;nice&quot; entry, else nice warns and they run at 0"/>

  <machine name="vision" address="$(arg vision_host)" user="$(arg vision_user)" env-loader="$(arg env_loader)"
           default="true"/>
  <include file="$(find person_follower)/launch/perception.launch">
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    <arg name="nice" value="$(arg nice)"/>
    <arg name="backend" value="$(arg backend)"/>
    <arg name="image_topic" value="$(arg rgb_topic)"/>
    <arg name="depth_topic" value="$(arg depth_topic)"/>
    <arg name="camera_info_topic" value="$(arg camera_info_topic)"/>
    <arg name="learn_colour_at_start" value="$(arg learn_colour_at_start)"/>
  </include>
</launch>
