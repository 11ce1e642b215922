cmake_minimum_required(VERSION 3.16)
project(ftncfm_influence)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS
  ftncfm_core ftncfm_msgs ftncfm_ros ftncfm_models roscpp actionlib std_msgs)
find_package(Torch REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Torch for packages that use this one: its include dirs and plain library names (TORCH_LIBRARIES
# holds generator expressions, which catkin's pkg-config export cannot carry).
set(torch_export_INCLUDE_DIRS ${TORCH_INCLUDE_DIRS})
set(torch_export_LIBRARIES torch c10)

# ftncfm_lissa: LiSSA and the exact reference solvers (lissa/, ROS-free, tensors only).
# ftncfm_influence: Stage 1 as a job on the policy (ROS-free): policy adapter, scoring job with its
# shard layout, results, blobs. ftncfm_influence_ros: influence_coordinator and influence_worker.
catkin_package(
  INCLUDE_DIRS include lissa/include
  LIBRARIES ftncfm_lissa ftncfm_influence ftncfm_influence_ros
  CATKIN_DEPENDS ftncfm_core ftncfm_msgs ftncfm_ros ftncfm_models roscpp actionlib std_msgs
  DEPENDS torch_export)

include(lissa/CMakeLists.txt)

# Only policy_problem.cpp includes <torch/torch.h> (via policy_net.h); influence_engine.cpp uses ATen.
add_library(ftncfm_influence
  src/policy_problem.cpp
  src/influence_engine.cpp
  src/influence_results.cpp
  src/influence_job.cpp
  src/influence_journal.cpp
  src/influence_options.cpp)
target_include_directories(ftncfm_influence PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(ftncfm_influence SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(ftncfm_influence PUBLIC ftncfm_lissa ${ftncfm_models_LIBRARIES}
  ${ftncfm_core_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json)

add_library(ftncfm_influence_ros src/influence_coordinator.cpp src/influence_worker.cpp
  src/record_conversions.cpp)
target_link_libraries(ftncfm_influence_ros PUBLIC ftncfm_influence ${catkin_LIBRARIES})
add_dependencies(ftncfm_influence_ros ${catkin_EXPORTED_TARGETS})

add_executable(influence_coordinator src/nodes/influence_coordinator_main.cpp)
target_link_libraries(influence_coordinator ftncfm_influence_ros)
add_executable(influence_worker src/nodes/influence_worker_main.cpp)
target_link_libraries(influence_worker ftncfm_influence_ros)

# Measuring Stage 1 on the default guide model (docs/influence.md): influence_validation
# (docs/results/influence_validation.json) and influence_bench (docs/results/influence_bench.json,
# with src/tools/influence_bench.py and ftncfm_models' policy_net.py on the Python side).
add_executable(ftncfm_influence_cli src/tools/influence_main.cpp)
set_target_properties(ftncfm_influence_cli PROPERTIES OUTPUT_NAME ftncfm_influence)
target_link_libraries(ftncfm_influence_cli ftncfm_influence)
install(TARGETS ftncfm_influence_cli RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
add_executable(influence_validation src/tools/influence_validation.cpp)
target_link_libraries(influence_validation ftncfm_influence nlohmann_json::nlohmann_json)
add_executable(influence_bench src/tools/influence_bench.cpp)
target_link_libraries(influence_bench ftncfm_influence nlohmann_json::nlohmann_json)

install(TARGETS ftncfm_influence ftncfm_influence_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS influence_coordinator influence_worker influence_validation influence_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS src/tools/influence_bench.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # The fixture files for scripts that test the nodes outside gtest (test/two_hosts_netns.sh).
  add_executable(make_influence_fixture test/make_influence_fixture.cpp)
  target_link_libraries(make_influence_fixture ftncfm_influence)

  foreach(test_name test_influence_job test_policy_problem test_influence_cli)
    catkin_add_gtest(${test_name} test/${test_name}.cpp)
    target_link_libraries(${test_name} ftncfm_influence gtest_main)
  endforeach()
  target_compile_definitions(test_influence_cli PRIVATE
                             INFLUENCE_CLI="$<TARGET_FILE:ftncfm_influence_cli>")
  add_dependencies(test_influence_cli ftncfm_influence_cli)

  # The nodes end to end; the same test with K = 1, 2, 3 workers, then worker death and cancel.
  add_rostest_gtest(test_influence_nodes test/influence_nodes.test test/test_influence_nodes.cpp)
  add_rostest(test/influence_nodes.test ARGS workers:=2 DEPENDENCIES test_influence_nodes)
  add_rostest(test/influence_nodes.test ARGS workers:=3 DEPENDENCIES test_influence_nodes)
  add_rostest(test/influence_nodes.test ARGS workers:=2 scoring_method:=central_difference
              DEPENDENCIES test_influence_nodes)
  add_rostest_gtest(test_influence_faults test/influence_faults.test
    test/test_influence_faults.cpp)
  # The ROS master restarted mid-job: the test runs its own master, coordinator and worker.
  catkin_add_gtest(test_influence_master_restart test/test_influence_master_restart.cpp)
  target_compile_definitions(test_influence_master_restart PRIVATE
    COORDINATOR_BIN="$<TARGET_FILE:influence_coordinator>" WORKER_BIN="$<TARGET_FILE:influence_worker>")
  # The coordinator killed mid-job and launched again: it resumes from its journal.
  catkin_add_gtest(test_influence_coordinator_kill test/test_influence_coordinator_kill.cpp)
  target_compile_definitions(test_influence_coordinator_kill PRIVATE
    COORDINATOR_BIN="$<TARGET_FILE:influence_coordinator>" WORKER_BIN="$<TARGET_FILE:influence_worker>")
  # Both nodes under a file-size limit (prlimit): the goal aborted naming the file, the worker alive.
  catkin_add_gtest(test_influence_file_size_limit test/test_influence_file_size_limit.cpp)
  target_compile_definitions(test_influence_file_size_limit PRIVATE
    COORDINATOR_BIN="$<TARGET_FILE:influence_coordinator>" WORKER_BIN="$<TARGET_FILE:influence_worker>")
  foreach(ros_test test_influence_nodes test_influence_faults test_influence_master_restart
          test_influence_coordinator_kill test_influence_file_size_limit)
    target_link_libraries(${ros_test} ftncfm_influence ${catkin_LIBRARIES})
    add_dependencies(${ros_test} ${catkin_EXPORTED_TARGETS} influence_coordinator influence_worker)
  endforeach()

  # Two hosts as network namespaces (needs root; reports SKIPPED with the reason otherwise), run by
  # the workspace's one namespace-test runner (scripts/run_netns_test.py).
  set(two_hosts_result ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/netns-two_hosts_netns.xml)
  catkin_run_tests_target(netns two_hosts_netns netns-two_hosts_netns.xml
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/../../scripts/run_netns_test.py --script ${PROJECT_SOURCE_DIR}/test/two_hosts_netns.sh --tag ftncfm --name ${PROJECT_NAME}.two_hosts_netns.worker_in_other_namespace_fetches_over_ros ${two_hosts_result} ${CATKIN_DEVEL_PREFIX}"
    DEPENDENCIES influence_coordinator influence_worker make_influence_fixture)
endif()
