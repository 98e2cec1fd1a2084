cmake_minimum_required(VERSION 3.0.2)
project(follower_nav)

find_package(catkin REQUIRED)

# Installs src/follower_nav (see setup.py).
catkin_python_setup()

catkin_package()

# Every executable in nodes/ is a rospy node: map_server, localizer, move_base, cmd_vel_mux.
file(GLOB NODE_SCRIPTS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/nodes/*)
catkin_install_python(PROGRAMS ${NODE_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB ROSTEST_FILES RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/test/ros/*.test)
  foreach(test_file ${ROSTEST_FILES})
    add_rostest(${test_file})
  endforeach()
endif()
