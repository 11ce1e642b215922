cmake_minimum_required(VERSION 3.16)
project(ftncfm_influence)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

# ---------------------------------------------------------------------------------------------
# Dependencies
# ---------------------------------------------------------------------------------------------
find_package(catkin REQUIRED COMPONENTS
  ftncfm_core ftncfm_msgs ftncfm_ros roscpp rosbag sensor_msgs std_msgs)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ftncfm_ingest
  CATKIN_DEPENDS ftncfm_core ftncfm_msgs ftncfm_ros roscpp rosbag sensor_msgs std_msgs
  DEPENDS OpenCV)

# ---------------------------------------------------------------------------------------------
# Ingest: bags -> ftncfm::Dataset (ROS-free interface; rosbag inside), then the data set cache
# ---------------------------------------------------------------------------------------------
add_library(ftncfm_ingest
  src/bag_ingest.cpp
  src/episode_assembly.cpp
  src/image_decode.cpp
  src/ingest_params.cpp
  src/stream_sync.cpp
  src/task_resolver.cpp
  src/validation_split.cpp)
target_include_directories(ftncfm_ingest PUBLIC include)
target_include_directories(ftncfm_ingest SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ftncfm_ingest ${catkin_LIBRARIES} ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
add_dependencies(ftncfm_ingest ${catkin_EXPORTED_TARGETS})

# Node side: IngestParams::loadFromROS and the node, which owns ROS topics and threads.
add_library(ftncfm_ingest_ros src/ingest_params_ros.cpp src/ingest_node.cpp)
target_link_libraries(ftncfm_ingest_ros ftncfm_ingest ${catkin_LIBRARIES})

add_executable(ingest_node src/ingest_node_main.cpp)
target_link_libraries(ingest_node ftncfm_ingest_ros)

# The same library for scripts, without a ROS master.
add_executable(ftncfm_ingest_cli src/ingest_cli.cpp)
set_target_properties(ftncfm_ingest_cli PROPERTIES OUTPUT_NAME ftncfm_ingest)
target_link_libraries(ftncfm_ingest_cli ftncfm_ingest)

# Recordings in the recorder's layout, with fault knobs: for the tests and the bench.
add_library(ftncfm_synthetic_bag src/synthetic_bag.cpp)
target_link_libraries(ftncfm_synthetic_bag ftncfm_ingest)

# Throughput and peak memory at several bag sizes (docs/results/ingest_bench.json); not a test.
add_executable(ingest_bench bench/ingest_bench.cpp)
target_link_libraries(ingest_bench ftncfm_synthetic_bag ftncfm_ingest)

# ---------------------------------------------------------------------------------------------
# Base influence (LiSSA, LibTorch): lissa/CMakeLists.txt, included here by its owner
# ---------------------------------------------------------------------------------------------

# ---------------------------------------------------------------------------------------------
# Install
# ---------------------------------------------------------------------------------------------
install(TARGETS ftncfm_ingest ftncfm_ingest_ros ftncfm_synthetic_bag
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS ingest_node ingest_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS ftncfm_ingest_cli RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---------------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_ingest_parts test/test_ingest_parts.cpp)
  target_link_libraries(test_ingest_parts ftncfm_synthetic_bag ftncfm_ingest gtest_main)
  catkin_add_gtest(test_bag_ingest test/test_bag_ingest.cpp)
  target_link_libraries(test_bag_ingest ftncfm_synthetic_bag ftncfm_ingest gtest_main)
endif()

# Stage 1 base influence (LiSSA), a self-contained ROS-free library: see lissa/CMakeLists.txt.
include(lissa/CMakeLists.txt)
