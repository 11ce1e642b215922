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
target_link_libraries(ftncfm_ingest ftncfm_image ${catkin_LIBRARIES} ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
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

# ---------------------------------------------------------------------------------------------
# Stage 1 as a distributed job: policy adapter, job/scheduler/results (ROS-free, ftncfm_influence_job),
# and the influence_coordinator / influence_worker nodes (docs/influence.md, "Nodes").
# ---------------------------------------------------------------------------------------------
# Only policy_problem.cpp includes <torch/torch.h> (via policy_net.h); influence_engine.cpp uses ATen.
add_library(ftncfm_influence_job
  src/policy_problem.cpp
  src/influence_engine.cpp
  src/influence_scheduler.cpp
  src/influence_results.cpp
  src/influence_blob.cpp
  src/influence_job.cpp)
target_include_directories(ftncfm_influence_job PUBLIC include)
target_link_libraries(ftncfm_influence_job ftncfm_lissa ftncfm_models nlohmann_json::nlohmann_json)

add_library(ftncfm_influence_nodes
  src/nodes/influence_coordinator.cpp
  src/nodes/influence_worker.cpp)
target_link_libraries(ftncfm_influence_nodes ftncfm_influence_job ${catkin_LIBRARIES})
add_dependencies(ftncfm_influence_nodes ${catkin_EXPORTED_TARGETS})

add_executable(influence_coordinator src/nodes/influence_coordinator_main.cpp)
target_link_libraries(influence_coordinator ftncfm_influence_nodes)
add_executable(influence_worker src/nodes/influence_worker_main.cpp)
target_link_libraries(influence_worker ftncfm_influence_nodes)
foreach(ros_target ftncfm_influence_nodes influence_coordinator influence_worker)
  target_include_directories(${ros_target} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
endforeach()

install(TARGETS ftncfm_influence_job ftncfm_influence_nodes
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS influence_coordinator influence_worker
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Measuring Stage 1 on the default guide model (docs/influence.md): guide training and the export
# for the Python port (policy_export.cpp is this library's one torch TU), influence_validation
# (docs/results/influence_validation.json) and influence_bench (docs/results/influence_bench.json,
# with bench/influence_bench.py and bench/policy_net.py on the Python side).
add_library(ftncfm_guide_tools src/guide_model.cpp src/policy_export.cpp)
target_include_directories(ftncfm_guide_tools PUBLIC include)
target_link_libraries(ftncfm_guide_tools ftncfm_influence_job nlohmann_json::nlohmann_json)
add_executable(influence_validation src/influence_validation_main.cpp)
target_link_libraries(influence_validation ftncfm_guide_tools)
add_executable(influence_bench bench/influence_bench.cpp)
target_link_libraries(influence_bench ftncfm_guide_tools)
install(TARGETS ftncfm_guide_tools
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS influence_validation influence_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS bench/influence_bench.py bench/policy_net.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # A tiny data set cache and a freshly initialized policy checkpoint, made by the tests themselves.
  add_library(ftncfm_influence_test_data test/influence_test_data.cpp)
  target_link_libraries(ftncfm_influence_test_data ftncfm_influence_job)
  add_executable(make_influence_fixture test/make_influence_fixture.cpp)
  target_link_libraries(make_influence_fixture ftncfm_influence_test_data)
  install(TARGETS ftncfm_influence_test_data make_influence_fixture
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

  catkin_add_gtest(test_influence_job test/test_influence_job.cpp)
  target_link_libraries(test_influence_job ftncfm_influence_test_data gtest_main)
  catkin_add_gtest(test_policy_problem test/test_policy_problem.cpp)
  target_link_libraries(test_policy_problem ftncfm_influence_test_data gtest_main)

  # The nodes end to end; the same test with K = 1, 2, 3 workers, then worker death and cancel.
  add_rostest_gtest(test_influence_nodes test/influence_nodes.test test/test_influence_nodes.cpp)
  target_link_libraries(test_influence_nodes ftncfm_influence_test_data ${catkin_LIBRARIES})
  add_dependencies(test_influence_nodes ${catkin_EXPORTED_TARGETS} influence_coordinator
    influence_worker)
  add_rostest(test/influence_nodes.test ARGS workers:=2 DEPENDENCIES test_influence_nodes)
  add_rostest(test/influence_nodes.test ARGS workers:=3 DEPENDENCIES test_influence_nodes)
  add_rostest_gtest(test_influence_faults test/influence_faults.test
    test/test_influence_faults.cpp)
  target_link_libraries(test_influence_faults ftncfm_influence_test_data ${catkin_LIBRARIES})
  add_dependencies(test_influence_faults ${catkin_EXPORTED_TARGETS} influence_coordinator
    influence_worker)
  foreach(ros_test test_influence_nodes test_influence_faults)
    target_include_directories(${ros_test} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  endforeach()

  # bench/policy_net.py (Python port of PolicyNet's forward) against the C++ forward.
  catkin_add_gtest(test_python_port test/test_python_port.cpp)
  target_link_libraries(test_python_port ftncfm_guide_tools gtest_main)
  target_compile_definitions(test_python_port PRIVATE
    FTNCFM_POLICY_NET_PY="${PROJECT_SOURCE_DIR}/bench/policy_net.py")

  # Two hosts as network namespaces (needs root; reports SKIPPED with the reason otherwise).
  set(two_hosts_result ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/netns-two_hosts_netns.xml)
  catkin_run_tests_target(netns two_hosts_netns netns-two_hosts_netns.xml
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/run_two_hosts_netns.py ${two_hosts_result} ${CATKIN_DEVEL_PREFIX}"
    DEPENDENCIES influence_coordinator influence_worker make_influence_fixture)
endif()

# ---------------------------------------------------------------------------------------------
# Training and features as nodes: ROS-free jobs (ftncfm_model_jobs: training_job, feature_job) and
# train_node / feature_node (docs/models.md "Training node", docs/interfaces.md). No torch TU here.
# ---------------------------------------------------------------------------------------------
add_library(ftncfm_model_jobs src/training_job.cpp src/feature_job.cpp)
target_include_directories(ftncfm_model_jobs PUBLIC include)
# ftncfm_influence_job for fileChecksum (the model id the influence coordinator uses too).
target_link_libraries(ftncfm_model_jobs ftncfm_influence_job ftncfm_models)

add_library(ftncfm_model_nodes src/nodes/train_node.cpp src/nodes/feature_node.cpp)
target_link_libraries(ftncfm_model_nodes ftncfm_model_jobs ${catkin_LIBRARIES})
add_dependencies(ftncfm_model_nodes ${catkin_EXPORTED_TARGETS})
add_executable(train_node src/nodes/train_node_main.cpp)
target_link_libraries(train_node ftncfm_model_nodes)
add_executable(feature_node src/nodes/feature_node_main.cpp)
target_link_libraries(feature_node ftncfm_model_nodes)
foreach(ros_target ftncfm_model_nodes train_node feature_node)
  target_include_directories(${ros_target} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
endforeach()

install(TARGETS ftncfm_model_jobs ftncfm_model_nodes
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS train_node feature_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The jobs without ROS, on the influence tests' tiny fixture (test/influence_test_data.h).
  catkin_add_gtest(test_model_jobs test/test_model_jobs.cpp)
  target_link_libraries(test_model_jobs ftncfm_model_jobs ftncfm_influence_test_data gtest_main)

  add_rostest_gtest(test_train_node test/train_node.test test/test_train_node.cpp)
  target_link_libraries(test_train_node ftncfm_model_jobs ftncfm_influence_test_data
    ${catkin_LIBRARIES})
  add_dependencies(test_train_node ${catkin_EXPORTED_TARGETS} train_node)
  add_rostest_gtest(test_feature_node test/feature_node.test test/test_feature_node.cpp)
  target_link_libraries(test_feature_node ftncfm_model_jobs ftncfm_influence_test_data
    ${catkin_LIBRARIES})
  add_dependencies(test_feature_node ${catkin_EXPORTED_TARGETS} feature_node)
  foreach(ros_test test_train_node test_feature_node)
    target_include_directories(${ros_test} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  endforeach()
endif()
