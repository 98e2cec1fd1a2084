cmake_minimum_required(VERSION 3.0.2)
project(person_follower)

find_package(catkin REQUIRED COMPONENTS
  message_generation
  std_msgs
  geometry_msgs
  sensor_msgs
  nav_msgs
  visualization_msgs
  actionlib_msgs
  move_base_msgs
  dynamic_reconfigure
)

# Installs src/person_follower (see setup.py); src/follower_nav is its own catkin package.
catkin_python_setup()

add_message_files(FILES
  Person.msg
  PersonArray.msg
  FollowerState.msg
  GroundTruthBox.msg
  GroundTruthBoxArray.msg
  TruthBox.msg
  TruthBoxArray.msg
  TruthPerson.msg
  TruthPeople.msg
)
add_service_files(FILES
  PredictTrajectory.srv
)
generate_messages(DEPENDENCIES std_msgs geometry_msgs nav_msgs)

# Live tuning of the controller's gains and limits (defaults from config/follower_controller.yaml).
generate_dynamic_reconfigure_options(cfg/FollowerController.cfg)
# ... and regenerated when the YAML (or the docs parser the cfg uses) changes, not only the cfg.
add_custom_command(OUTPUT ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_INCLUDE_DESTINATION}/FollowerControllerConfig.h
  APPEND DEPENDS ${PROJECT_SOURCE_DIR}/config/follower_controller.yaml ${PROJECT_SOURCE_DIR}/tools/check_config_docs.py)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs sensor_msgs nav_msgs
                              visualization_msgs actionlib_msgs move_base_msgs dynamic_reconfigure)

# Every executable in nodes/ is a rospy node.
file(GLOB NODE_SCRIPTS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/nodes/*)
catkin_install_python(PROGRAMS ${NODE_SCRIPTS} tools/generate_lab_map.py tools/rosdiagnostic
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY config launch maps scenarios rviz urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB ROSTEST_FILES RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/test/ros/*.test)
  foreach(test_file ${ROSTEST_FILES})
    add_rostest(${test_file})
  endforeach()
endif()
