<?xml version="1.0"?>
<package format="3">
  <name>follower_nav</name>
  <version>0.1.0</version>
  <description>
    A small navigation stack in Python, compatible with the interfaces and file formats of
    map_server, amcl and move_base (which Debian does not package): map io, a layered costmap,
    a global planner, a DWA local planner, recovery behaviours, a particle-filter localizer,
    a move_base-compatible action server and a priority cmd_vel multiplexer. It knows nothing
    of people: person_follower uses it.
  </description>
  <maintainer email="person-follower@example.org">person_follower developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>

  <exec_depend>rospy</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>tf2_py</exec_depend>
  <exec_depend>tf2_geometry_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>diagnostic_updater</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-skimage</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosgraph_msgs</test_depend>   <!-- test/ros/kinematic_base.py publishes /clock -->
  <test_depend>python3-pytest</test_depend>
</package>
