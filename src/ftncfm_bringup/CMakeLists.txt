cmake_minimum_required(VERSION 3.16)
project(ftncfm_bringup)

find_package(catkin REQUIRED)
catkin_package()

install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  # Every launch file parses and names only existing packages and nodes.
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)
endif()
