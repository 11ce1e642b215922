cmake_minimum_required(VERSION 3.16)
project(ftncfm_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

# ftncfm_sim (the simulator library) needs only ftncfm_core; the recorder and nodes below need ROS;
# only ftncfm_evaluate runs trained checkpoints (ftncfm_models, LibTorch).
find_package(catkin REQUIRED COMPONENTS ftncfm_core ftncfm_msgs ftncfm_ros ftncfm_models roscpp
  rosbag actionlib sensor_msgs geometry_msgs std_msgs tf2_msgs rosgraph_msgs)
find_package(mujoco REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Torch REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ftncfm_sim ftncfm_policy_controls ftncfm_recorder ftncfm_sim_ros
  CATKIN_DEPENDS ftncfm_core ftncfm_msgs ftncfm_ros roscpp rosbag actionlib sensor_msgs
    geometry_msgs std_msgs tf2_msgs rosgraph_msgs)
# MuJoCo is not exported through catkin (its CMake config gives an imported target, no variables):
# a package that links ftncfm_sim calls find_package(mujoco) and links mujoco::mujoco too.

# ROS-free simulator library: scenes, tasks, rendering, experts, evaluation.
add_library(ftncfm_sim
  src/scene_spec.cpp
  src/object_catalog.cpp
  src/scene_edit.cpp
  src/seeded_random.cpp
  src/mjcf_builder.cpp
  src/model_loader.cpp
  src/mujoco_errors.cpp
  src/gl_context.cpp
  src/renderer.cpp
  src/sim_env.cpp
  src/success.cpp
  src/task_registry.cpp
  src/scene_layout.cpp
  src/expert_policy.cpp
  src/random_policy.cpp
  src/episode_run.cpp
  src/step_trace.cpp
  src/evaluation.cpp)
target_include_directories(ftncfm_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(ftncfm_sim SYSTEM PUBLIC ${ftncfm_core_INCLUDE_DIRS})
target_link_libraries(ftncfm_sim PUBLIC mujoco::mujoco ${ftncfm_core_LIBRARIES}
  PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# EGL / OSMesa are loaded at run time (see gl_context.cpp); only their headers are needed here.

# Control experiments: Policy decorators (shuffled instruction, blank image, mean action replay).
add_library(ftncfm_policy_controls src/control_policies.cpp)
target_link_libraries(ftncfm_policy_controls PUBLIC ftncfm_sim)

# Commands: closed-loop evaluation, the throughput bench, the documentation pictures.
add_executable(ftncfm_evaluate src/tools/evaluate_main.cpp)
target_include_directories(ftncfm_evaluate SYSTEM PRIVATE ${ftncfm_models_INCLUDE_DIRS})
target_link_libraries(ftncfm_evaluate ftncfm_policy_controls ${ftncfm_models_LIBRARIES}
  nlohmann_json::nlohmann_json)
add_executable(sim_montage src/tools/sim_montage.cpp)
target_include_directories(sim_montage SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(sim_montage ftncfm_sim ${OpenCV_LIBS})

install(TARGETS ftncfm_sim ftncfm_policy_controls
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS ftncfm_evaluate sim_montage
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_sim
    test/test_scene_spec.cpp
    test/test_rendering.cpp
    test/test_tasks.cpp
    test/test_episode_run.cpp)
  target_link_libraries(test_sim ftncfm_sim gtest_main)
  catkin_add_gtest(test_control_policies test/test_control_policies.cpp)
  target_link_libraries(test_control_policies ftncfm_policy_controls gtest_main)
endif()

# --- ROS: the recorder and its node ---
# Demonstration bags: the bag writer and the expert recorder (ROS-free interface, rosbag inside).
# sim_messages.cpp: the topics' messages, shared by the bag writer and sim_node.
add_library(ftncfm_recorder src/sim_messages.cpp src/bag_episode_writer.cpp src/demo_recorder.cpp
  src/demo_datasets.cpp)
target_include_directories(ftncfm_recorder SYSTEM PUBLIC ${catkin_INCLUDE_DIRS}
  PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ftncfm_recorder PUBLIC ftncfm_sim ${catkin_LIBRARIES}
  PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
add_dependencies(ftncfm_recorder ${catkin_EXPORTED_TARGETS})

add_library(ftncfm_sim_ros src/record_demos_server.cpp src/sim_node.cpp)
target_link_libraries(ftncfm_sim_ros PUBLIC ftncfm_recorder)
add_executable(record_demos_node src/nodes/record_demos_node.cpp)
target_link_libraries(record_demos_node ftncfm_sim_ros)
# The simulator as a robot on ROS (closed loop with ftncfm_models' policy_node, docs/closed_loop.md).
add_executable(sim_node src/nodes/sim_node_main.cpp)
target_link_libraries(sim_node ftncfm_sim_ros)
# sim_bench times the recorder's episodes (rollout + bag), so it lives with the recorder.
add_executable(sim_bench src/tools/sim_bench.cpp)
target_link_libraries(sim_bench ftncfm_recorder nlohmann_json::nlohmann_json)
add_executable(ftncfm_record src/tools/record_main.cpp)
target_link_libraries(ftncfm_record ftncfm_recorder)

install(TARGETS ftncfm_recorder ftncfm_sim_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS record_demos_node sim_node ftncfm_record sim_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_recorder test/test_recorder.cpp)
  target_link_libraries(test_recorder ftncfm_recorder gtest_main)
  add_rostest_gtest(test_record_demos_node test/record_demos.test test/test_record_demos_node.cpp)
  target_include_directories(test_record_demos_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_record_demos_node ${catkin_LIBRARIES})
  add_dependencies(test_record_demos_node ${catkin_EXPORTED_TARGETS})
  # Closed loop over ROS against the library evaluator (docs/closed_loop.md); the test starts
  # closed_loop.launch itself, after writing the checkpoint the policy node loads.
  add_rostest_gtest(test_closed_loop test/closed_loop.test test/test_closed_loop.cpp)
  target_include_directories(test_closed_loop SYSTEM PRIVATE ${catkin_INCLUDE_DIRS}
    ${ftncfm_models_INCLUDE_DIRS})
  target_link_libraries(test_closed_loop ftncfm_sim ${ftncfm_models_LIBRARIES} ${catkin_LIBRARIES})
  add_dependencies(test_closed_loop sim_node ${catkin_EXPORTED_TARGETS})
  if(TARGET policy_node)  # one CMake tree (catkin_make); catkin build orders the packages itself
    add_dependencies(test_closed_loop policy_node)
  endif()
endif()
