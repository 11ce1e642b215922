cmake_minimum_required(VERSION 3.16)
project(ftncfm_bringup)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS ftncfm_core ftncfm_msgs ftncfm_ros ftncfm_ingest
  ftncfm_models ftncfm_sim roscpp actionlib sensor_msgs visualization_msgs)
find_package(nlohmann_json 3 REQUIRED)
find_package(mujoco REQUIRED)  # ftncfm_sim's imported MuJoCo target (not exported by catkin)
find_package(Torch REQUIRED)
catkin_package(INCLUDE_DIRS include LIBRARIES ftncfm_pipeline ftncfm_pipeline_ros)

# The pipeline orchestrator (docs/pipeline.md): stage records, plan and results table ROS-free;
# the runner (actionlib clients of every stage node) and the evaluation (library evaluator,
# LibTorch policies) in ftncfm_pipeline_ros; pipeline_node on top.
add_library(ftncfm_pipeline src/stage_record.cpp src/pipeline_plan.cpp src/results_table.cpp)
target_include_directories(ftncfm_pipeline PUBLIC include)
target_include_directories(ftncfm_pipeline SYSTEM PUBLIC ${ftncfm_core_INCLUDE_DIRS})
target_link_libraries(ftncfm_pipeline PUBLIC ${ftncfm_core_LIBRARIES}
  PRIVATE nlohmann_json::nlohmann_json)
add_library(ftncfm_pipeline_ros src/pipeline_runner.cpp src/pipeline_params.cpp
  src/pipeline_evaluation.cpp)
target_include_directories(ftncfm_pipeline_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(ftncfm_pipeline_ros PUBLIC ftncfm_pipeline ${catkin_LIBRARIES}
  mujoco::mujoco ${TORCH_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(ftncfm_pipeline_ros ${catkin_EXPORTED_TARGETS})
add_executable(pipeline_node src/nodes/pipeline_node_main.cpp)
target_link_libraries(pipeline_node ftncfm_pipeline_ros)
install(TARGETS ftncfm_pipeline ftncfm_pipeline_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS pipeline_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# The feature embedding for rviz (docs/rviz.md): PCA and scene ROS-free (Eigen), the messages and
# embedding_node on top; neither needs LibTorch (features arrive as FeatureChunk messages).
find_package(Eigen3 REQUIRED)
add_library(ftncfm_embedding src/embedding_pca.cpp src/embedding_scene.cpp)
target_include_directories(ftncfm_embedding PUBLIC include)
target_include_directories(ftncfm_embedding SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS})
add_library(ftncfm_embedding_ros src/embedding_messages.cpp src/embedding_node.cpp)
target_include_directories(ftncfm_embedding_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(ftncfm_embedding_ros PUBLIC ftncfm_embedding ${ftncfm_ros_LIBRARIES}
  ${roscpp_LIBRARIES})
add_dependencies(ftncfm_embedding_ros ${catkin_EXPORTED_TARGETS})
add_executable(embedding_node src/nodes/embedding_node_main.cpp)
target_link_libraries(embedding_node ftncfm_embedding_ros)
install(TARGETS ftncfm_embedding ftncfm_embedding_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS embedding_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/embedding_demo_scene.py scripts/machines_args.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# machines.launch's env-loader default: $(dirname)/../scripts/env_loader.sh
install(PROGRAMS scripts/env_loader.sh DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts)

# Launches that wire nodes of several packages (single-node launches live with their nodes).
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  # Every launch file parses and names only existing packages and nodes.
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)

  # Several machines (docs/machines.md): config/machines.yaml equals machines.launch's defaults;
  # machines.launch across network namespaces A and B, B's nodes started over SSH (root and sshd,
  # else SKIPPED; catkin test target run_tests_ftncfm_bringup_netns).
  set(machines_yaml_result ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/machines-machines_yaml.xml)
  catkin_run_tests_target(machines machines_yaml machines-machines_yaml.xml
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/check_machines_yaml.py ${machines_yaml_result}")
  set(machines_netns_result ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/netns-machines_netns.xml)
  catkin_run_tests_target(netns machines_netns netns-machines_netns.xml
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/../../scripts/run_netns_test.py --script ${PROJECT_SOURCE_DIR}/test/machines_netns.sh --tag ftmach --name ${PROJECT_NAME}.machines_netns.nodes_on_other_host_over_ssh --needs /usr/sbin/sshd ${machines_netns_result} ${CATKIN_DEVEL_PREFIX} 120")

  # The pipeline: stage records and plan (gtest); the whole pipeline over ROS on a tiny recorded
  # set, with distill_node killed mid-run and the rerun resuming (rostest, test/pipeline.test).
  catkin_add_gtest(test_pipeline_plan test/test_pipeline_plan.cpp)
  target_link_libraries(test_pipeline_plan ftncfm_pipeline gtest_main)
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_pipeline test/pipeline.test test/test_pipeline.cpp)
  target_link_libraries(test_pipeline ftncfm_pipeline_ros)

  # The embedding: PCA, scene and messages (gtest); the node's clouds, bars and summary over ROS,
  # and the rqt_plot field paths by `rostopic echo -p` (rostests).
  catkin_add_gtest(test_embedding test/test_embedding.cpp)
  target_link_libraries(test_embedding ftncfm_embedding_ros gtest_main)
  add_rostest_gtest(test_embedding_node test/embedding.test test/test_embedding_node.cpp)
  target_link_libraries(test_embedding_node ftncfm_embedding_ros)
  add_rostest(test/plotting.test)

  # A check in scripts/ that `make test` runs: TYPE NAME SCRIPT [ARGS...]; the script gets the path
  # of its JUnit result last and writes it (scripts/junit.py).
  function(ftncfm_script_check type name script)
    string(REPLACE ";" " " args "${ARGN}")
    set(result ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/${type}-${name}.xml)
    catkin_run_tests_target(${type} ${name} ${type}-${name}.xml
      COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/../../scripts/${script} ${args} ${result}")
  endfunction()

  # The workspace's layering: every package depends only on packages above it (no cycles).
  ftncfm_script_check(layers package_layers check_package_layers.py ${PROJECT_SOURCE_DIR}/..)

  # The training node's YAML defaults equal the recipe of record (docs/results/full_data.json).
  ftncfm_script_check(recipe node_defaults check_recipe.py
    ${PROJECT_SOURCE_DIR}/../../docs/results/full_data.json
    ${PROJECT_SOURCE_DIR}/../ftncfm_models/config/train.yaml)

  # The baseline's summary keeps every counted episode (docs/results/full_data.json, issue 10).
  ftncfm_script_check(baseline full_data_results test_full_data_results.py)

  # The tables' statistics (paired t-test, McNemar) against independently computed values (issue 14).
  ftncfm_script_check(tables table_stats test_table_stats.py)
  ftncfm_script_check(tables tables_report test_tables_report.py)
  ftncfm_script_check(tables tables_rows test_tables_rows.py)
  # A lab row whose data/ is gone is tested from its kept episodes (scripts/lab_rows_report.py).
  ftncfm_script_check(tables lab_rows_report test_lab_rows_report.py)
  # The lab's screen table (scripts/screen_report.py, lab log entry 15).
  ftncfm_script_check(tables screen_report test_screen_report.py)
  # Importance weights 1 / (n p) of a coreset for ftncfm_train --sample-weights (lab log entry 7).
  ftncfm_script_check(tables importance_weights test_importance_weights.py)
  # Phase-balanced weights of the lab's coreset attempts (docs/lab-log.md entry 5).
  ftncfm_script_check(tables phase_balance test_phase_balance.py)

  # The end-to-end time budget's accounting from the stage records (issue 16, make pipeline-time).
  ftncfm_script_check(speed pipeline_time test_pipeline_time.py)
  # Benchmarks' JSON gain the commit and command that produced them (scripts/bench.sh).
  ftncfm_script_check(speed stamp_commit test_stamp_commit.py)
  # Each stage's growth with the data and the projection to 1 M samples (issue 16, make scaling).
  ftncfm_script_check(speed scaling test_scaling.py)
  # The guide-model influence keys over several guide seeds (issue 16 item 5).
  ftncfm_script_check(speed influence_validation_seeds test_influence_validation_seeds.py)

  # Issue 15 item 7: a master started through scripts/with-ros.sh listens on loopback only.
  ftncfm_script_check(network loopback_master check_loopback_master.py ${PROJECT_SOURCE_DIR}/../..)
  # No library, node or tool source calls a shell: child processes get an argument vector.
  ftncfm_script_check(network no_shell check_no_shell.py ${PROJECT_SOURCE_DIR}/..)

  # Every tool of the workspace answers --help with its usage, exit 0, and writes nothing (issue 16).
  ftncfm_script_check(tools tool_help check_tool_help.py ${CATKIN_DEVEL_PREFIX}/lib ${PROJECT_SOURCE_DIR}/..)
endif()
