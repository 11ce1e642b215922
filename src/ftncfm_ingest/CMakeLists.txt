cmake_minimum_required(VERSION 3.16)
project(ftncfm_ingest)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS ftncfm_core ftncfm_msgs ftncfm_ros actionlib roscpp rosbag sensor_msgs std_msgs
  geometry_msgs tf2 tf2_msgs topic_tools std_srvs)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)

# ftncfm_ingest: bags -> ftncfm::Dataset (a ROS-free interface, rosbag inside), the recorded-layout
# writer the tests and benches fake bags with, and the writer of samples as a recorded-layout bag
# (the coreset export). ftncfm_ingest_ros: parameters from ROS and the node.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ftncfm_ingest ftncfm_ingest_ros
  CATKIN_DEPENDS ftncfm_core ftncfm_msgs ftncfm_ros actionlib roscpp rosbag sensor_msgs std_msgs geometry_msgs tf2 tf2_msgs
    topic_tools std_srvs
  DEPENDS OpenCV)

add_library(ftncfm_ingest
  src/bag_ingest.cpp
  src/bag_paths.cpp
  src/rosbag_messages.cpp
  src/serialized_bounds.cpp
  src/message_definition.cpp
  src/numeric_field_reader.cpp
  src/decode_fuzz.cpp
  src/fuzz_seeds.cpp
  src/episode_assembly.cpp
  src/object_pose_buffer.cpp
  src/image_decode.cpp
  src/ingest_params.cpp
  src/stream_sync.cpp
  src/task_resolver.cpp
  src/validation_split.cpp
  src/synthetic_bag.cpp
  src/sample_bag_writer.cpp)
target_include_directories(ftncfm_ingest PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(ftncfm_ingest SYSTEM PUBLIC ${catkin_INCLUDE_DIRS}
  PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ftncfm_ingest PUBLIC ${catkin_LIBRARIES}
  PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
add_dependencies(ftncfm_ingest ${catkin_EXPORTED_TARGETS})

add_library(ftncfm_ingest_ros src/ingest_params_ros.cpp src/ingest_node.cpp
  src/live_recorder.cpp)
target_link_libraries(ftncfm_ingest_ros PUBLIC ftncfm_ingest ${catkin_LIBRARIES})

add_executable(ingest_node src/nodes/ingest_node_main.cpp)
target_link_libraries(ingest_node ftncfm_ingest_ros)

# The same library for scripts, without a ROS master; and throughput and peak memory at several bag
# sizes (docs/results/ingest_bench.json).
add_executable(ftncfm_ingest_cli src/tools/ingest_cli.cpp)
set_target_properties(ftncfm_ingest_cli PROPERTIES OUTPUT_NAME ftncfm_ingest)
target_link_libraries(ftncfm_ingest_cli ftncfm_ingest)
add_executable(ingest_bench src/tools/ingest_bench.cpp)
target_link_libraries(ingest_bench ftncfm_ingest)
# The seed inputs of the decode fuzzers (scripts/fuzz-ingest.sh).
add_executable(ingest_fuzz_seeds src/tools/ingest_fuzz_seeds.cpp)
target_include_directories(ingest_fuzz_seeds PRIVATE src)
target_link_libraries(ingest_fuzz_seeds ftncfm_ingest)

install(TARGETS ftncfm_ingest ftncfm_ingest_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS ingest_node ingest_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS ftncfm_ingest_cli RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  foreach(test_name test_ingest_parts test_bag_ingest test_sample_bag_writer
      test_serialized_bounds test_numeric_field_reader test_decode_fuzz)
    catkin_add_gtest(${test_name} test/${test_name}.cpp)
    # The tests encode images themselves (cv::imencode) to feed the decoder.
    target_include_directories(${test_name} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_link_libraries(${test_name} ftncfm_ingest ${OpenCV_LIBS} gtest_main)
  endforeach()
  target_include_directories(test_serialized_bounds PRIVATE src)  # an internal header
  target_include_directories(test_numeric_field_reader PRIVATE src)  # serializedBytes
  # The bounded fuzz run: seeded mutations and the libFuzzer corpus of `make fuzz`.
  target_include_directories(test_decode_fuzz PRIVATE src)
  target_compile_definitions(test_decode_fuzz PRIVATE
                             FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz_corpus")

  # The command's faults (unwritable output, a file-size limit, SIGKILL midway and again) and
  # ingest_node's job refusing an unwritable cache_path.
  catkin_add_gtest(test_ingest_cli test/test_ingest_cli.cpp)
  target_link_libraries(test_ingest_cli ftncfm_ingest_ros gtest_main)
  target_compile_definitions(test_ingest_cli PRIVATE INGEST_CLI="$<TARGET_FILE:ftncfm_ingest_cli>"
                             INGEST_BENCH="$<TARGET_FILE:ingest_bench>")
  add_dependencies(test_ingest_cli ftncfm_ingest_cli ingest_bench)
  # The ROS master restarted under an idle ingest_node: its own master and node (own_master.h).
  catkin_add_gtest(test_ingest_master_restart test/test_ingest_master_restart.cpp)
  target_link_libraries(test_ingest_master_restart ftncfm_ingest_ros)
  target_compile_definitions(test_ingest_master_restart PRIVATE
    INGEST_NODE_BIN="$<TARGET_FILE:ingest_node>")
  add_dependencies(test_ingest_master_restart ingest_node)

  # ingest_node cancelled, killed and under a restarted master mid-goal: its own master.
  catkin_add_gtest(test_ingest_node_faults test/test_ingest_node_faults.cpp)
  target_link_libraries(test_ingest_node_faults ftncfm_ingest_ros)
  target_compile_definitions(test_ingest_node_faults PRIVATE INGEST_NODE_BIN="$<TARGET_FILE:ingest_node>")
  add_dependencies(test_ingest_node_faults ingest_node)

  find_package(rostest REQUIRED)
  add_rostest_gtest(test_ingest_defaults test/ingest_defaults.test test/test_ingest_defaults.cpp)
  target_link_libraries(test_ingest_defaults ftncfm_ingest_ros)
  target_compile_definitions(test_ingest_defaults PRIVATE
                             INGEST_CLI="$<TARGET_FILE:ftncfm_ingest_cli>")
  add_dependencies(test_ingest_defaults ftncfm_ingest_cli)

  # Live mode: rosbag play --clock into the node equals the file ingest (idle timeout, service).
  add_rostest_gtest(test_live_replay test/live_replay.test test/test_live_replay.cpp)
  target_link_libraries(test_live_replay ftncfm_ingest_ros)
  add_rostest(test/live_replay_finish.test DEPENDENCIES test_live_replay)
endif()
