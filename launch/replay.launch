<!-- Replay a recording (make demo writes results/demo/run.bag) in rviz, on the bag's clock.
       roslaunch person_follower replay.launch bag:=$PWD/results/demo/run.bag
     rosbag play publishes /clock (sim time) and the recorded topics, the throttled camera back
     on /camera/rgb/image_raw; the bag's /tf_static carries the sensor mountings, so only the
     URDF for rviz's RobotModel is loaded (no robot_state_publisher: no second publisher). -->
<launch>
  <arg name="bag" doc="absolute path of the bag to replay"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="start" default="0.0" doc="seconds into the bag to start at"/>
  <arg name="loop" default="false" doc="play the bag again and again"/>
  <arg name="rviz" default="true" doc="start rviz with rviz/follow.rviz"/>
  <arg name="robot_description" default="$(find person_follower)/urdf/sim_robot.urdf"
       doc="the recorded robot's URDF, for the RobotModel display"/>

  <arg name="loop_flag" value="$(eval '-l' if arg('loop') else '')"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(arg robot_description)"/>
  <node pkg="rosbag" type="play" name="player" output="screen"
        args="--clock --quiet -r $(arg rate) -s $(arg start) $(arg loop_flag) $(arg bag)
              /camera/rgb/image_throttled:=/camera/rgb/image_raw"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find person_follower)/rviz/follow.rviz"/>
</launch>
