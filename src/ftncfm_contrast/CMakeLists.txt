cmake_minimum_required(VERSION 3.16)
project(ftncfm_contrast)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

# ftncfm_sim (the simulator library) needs only ftncfm_core.
find_package(catkin REQUIRED COMPONENTS ftncfm_core)
find_package(mujoco REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ftncfm_sim
  CATKIN_DEPENDS ftncfm_core)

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
  src/evaluation.cpp)
target_include_directories(ftncfm_sim PUBLIC include)
target_include_directories(ftncfm_sim SYSTEM PUBLIC ${ftncfm_core_INCLUDE_DIRS})
target_link_libraries(ftncfm_sim PUBLIC mujoco::mujoco ${ftncfm_core_LIBRARIES}
  PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# EGL / OSMesa are loaded at run time (see gl_context.cpp); only their headers are needed here.

# Commands: closed-loop evaluation, the throughput bench, the documentation pictures.
add_executable(ftncfm_evaluate src/tools/evaluate_main.cpp)
target_link_libraries(ftncfm_evaluate ftncfm_sim nlohmann_json::nlohmann_json)
add_executable(sim_bench src/tools/sim_bench.cpp)
target_link_libraries(sim_bench ftncfm_sim nlohmann_json::nlohmann_json)
add_executable(sim_montage src/tools/sim_montage.cpp)
target_include_directories(sim_montage SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(sim_montage ftncfm_sim ${OpenCV_LIBS})

install(TARGETS ftncfm_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS ftncfm_evaluate sim_bench sim_montage
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_sim
    test/test_scene_spec.cpp
    test/test_rendering.cpp
    test/test_tasks.cpp)
  target_link_libraries(test_sim ftncfm_sim gtest_main)
endif()

# --- ROS nodes (lead) ---
