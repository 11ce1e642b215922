cmake_minimum_required(VERSION 3.16)
project(ftncfm_models)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS ftncfm_core ftncfm_msgs ftncfm_ros roscpp actionlib
  sensor_msgs std_msgs)
find_package(Torch REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Torch for packages that use this one: its include dirs and plain library names (TORCH_LIBRARIES
# holds generator expressions, which catkin's pkg-config export cannot carry).
set(torch_export_INCLUDE_DIRS ${TORCH_INCLUDE_DIRS})
set(torch_export_LIBRARIES torch c10)

# ftncfm_models: Phi, the policy, training, the guide model and the feature job (LibTorch, ROS-free).
# ftncfm_models_ros: train_node and feature_node. test_support/include: header-only fixtures (a tiny
# model, toy data sets, fixture files) for other packages' tests, exported in the devel space only.
catkin_package(
  INCLUDE_DIRS include test_support/include
  LIBRARIES ftncfm_models ftncfm_models_ros
  CATKIN_DEPENDS ftncfm_core ftncfm_msgs ftncfm_ros roscpp actionlib sensor_msgs std_msgs
  DEPENDS torch_export)

# Only policy_net.cpp, policy_model.cpp, training.cpp, guide_model.cpp and policy_export.cpp
# include torch; the headers other packages include are Torch-free except policy_net.h.
add_library(ftncfm_models
  src/model_config.cpp
  src/vocabulary.cpp
  src/normalizer.cpp
  src/checkpoint_file.cpp
  src/policy_net.cpp
  src/policy_model.cpp
  src/training.cpp
  src/training_options.cpp
  src/torch_policy.cpp
  src/training_job.cpp
  src/feature_job.cpp
  src/guide_model.cpp
  src/policy_export.cpp
  src/observation_assembler.cpp)
target_include_directories(ftncfm_models PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_include_directories(ftncfm_models SYSTEM PUBLIC ${ftncfm_core_INCLUDE_DIRS})
target_link_libraries(ftncfm_models PUBLIC ${ftncfm_core_LIBRARIES} ${TORCH_LIBRARIES}
  PRIVATE nlohmann_json::nlohmann_json)

add_library(ftncfm_models_ros src/train_node.cpp src/feature_node.cpp src/policy_node.cpp)
target_include_directories(ftncfm_models_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(ftncfm_models_ros PUBLIC ftncfm_models ${catkin_LIBRARIES})
add_dependencies(ftncfm_models_ros ${catkin_EXPORTED_TARGETS})

add_executable(train_node src/nodes/train_node_main.cpp)
target_link_libraries(train_node ftncfm_models_ros)
add_executable(feature_node src/nodes/feature_node_main.cpp)
target_link_libraries(feature_node ftncfm_models_ros)
# A checkpoint on live topics (closed loop with ftncfm_sim's sim_node, docs/closed_loop.md).
add_executable(policy_node src/nodes/policy_node_main.cpp)
target_link_libraries(policy_node ftncfm_models_ros)

# Commands: training for scripts, and the training throughput bench (docs/results/train_bench.json).
add_executable(ftncfm_train src/tools/ftncfm_train.cpp)
target_link_libraries(ftncfm_train ftncfm_models)
add_executable(train_bench src/tools/train_bench.cpp)
target_link_libraries(train_bench ftncfm_models)

install(TARGETS ftncfm_models ftncfm_models_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS train_node feature_node policy_node ftncfm_train train_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The Python port of PolicyNet's forward, used by influence_bench (same names as the export).
install(PROGRAMS src/tools/policy_net.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  foreach(test_name test_model_parts test_policy_model test_training test_training_options
      test_model_jobs test_observation_assembler)
    catkin_add_gtest(${test_name} test/${test_name}.cpp)
    target_include_directories(${test_name} PRIVATE test_support/include)
    target_link_libraries(${test_name} ftncfm_models gtest_main)
  endforeach()
  # ftncfm_train's refusals at start and its writes past a file-size limit (issue 15).
  target_compile_definitions(test_model_jobs PRIVATE TRAIN_CLI="$<TARGET_FILE:ftncfm_train>")
  add_dependencies(test_model_jobs ftncfm_train)

  catkin_add_gtest(test_policy_node_image test/test_policy_node_image.cpp)
  target_link_libraries(test_policy_node_image ftncfm_models_ros gtest_main)

  # src/tools/policy_net.py (Python port of PolicyNet's forward) against the C++ forward.
  catkin_add_gtest(test_python_port test/test_python_port.cpp)
  target_link_libraries(test_python_port ftncfm_models gtest_main)
  target_compile_definitions(test_python_port PRIVATE
    FTNCFM_POLICY_NET_PY="${PROJECT_SOURCE_DIR}/src/tools/policy_net.py")

  add_rostest_gtest(test_train_node test/train_node.test test/test_train_node.cpp)
  add_dependencies(test_train_node train_node)
  add_rostest_gtest(test_feature_node test/feature_node.test test/test_feature_node.cpp)
  add_dependencies(test_feature_node feature_node)
  # feature_node killed mid-goal and launched again: its own master, the node as a child.
  catkin_add_gtest(test_feature_node_kill test/test_feature_node_kill.cpp)
  target_compile_definitions(test_feature_node_kill PRIVATE
    FEATURE_NODE_BIN="$<TARGET_FILE:feature_node>")
  add_dependencies(test_feature_node_kill feature_node)
  # train_node killed mid-goal and launched again (resuming from its training state), and under a
  # file-size limit: its own master, the node as a child.
  catkin_add_gtest(test_train_node_faults test/test_train_node_faults.cpp)
  target_compile_definitions(test_train_node_faults PRIVATE
    TRAIN_NODE_BIN="$<TARGET_FILE:train_node>"
    TRAIN_NODE_TEST_YAML="${PROJECT_SOURCE_DIR}/test/train_node_test.yaml")
  add_dependencies(test_train_node_faults train_node)
  foreach(ros_test test_train_node test_feature_node test_feature_node_kill test_train_node_faults)
    target_include_directories(${ros_test} PRIVATE test_support/include)
    target_include_directories(${ros_test} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(${ros_test} ftncfm_models ${catkin_LIBRARIES})
    add_dependencies(${ros_test} ${catkin_EXPORTED_TARGETS})
  endforeach()
endif()
