cmake_minimum_required(VERSION 3.16)
project(ftncfm_ros)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS ftncfm_core ftncfm_msgs roscpp actionlib sensor_msgs
  diagnostic_updater diagnostic_msgs)

# test_support/include: header-only node-test fixtures (gtest main with a spinner, an action
# client with a locked feedback log), exported in the devel space only, not installed.
catkin_package(
  INCLUDE_DIRS include test_support/include
  LIBRARIES ftncfm_ros
  CATKIN_DEPENDS ftncfm_core ftncfm_msgs roscpp actionlib sensor_msgs diagnostic_updater
    diagnostic_msgs)

add_library(ftncfm_ros src/conversions.cpp src/status_publisher.cpp src/status_diagnostics.cpp
  src/parameter.cpp src/blob_transfer.cpp src/shard_worker.cpp src/master_watch.cpp)
target_include_directories(ftncfm_ros PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(ftncfm_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(ftncfm_ros ${catkin_LIBRARIES})
add_dependencies(ftncfm_ros ${catkin_EXPORTED_TARGETS})

install(TARGETS ftncfm_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  foreach(test_name test_conversions test_parameter test_status_diagnostics)
    catkin_add_gtest(${test_name} test/${test_name}.cpp)
    target_link_libraries(${test_name} ftncfm_ros gtest_main)
  endforeach()
endif()
