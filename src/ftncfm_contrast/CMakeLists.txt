cmake_minimum_required(VERSION 3.16)
project(ftncfm_contrast)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS ftncfm_core ftncfm_sim ftncfm_influence ftncfm_msgs
  ftncfm_ros roscpp roslib actionlib sensor_msgs)
find_package(Torch REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(mujoco REQUIRED)  # ftncfm_sim's imported MuJoCo target (not exported by catkin)

# Stage 2 (instruction parsing, templates, counterexamples, refinement) lands here. The parsing
# library is ROS-free and Torch-free so any tool or node can use it.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ftncfm_contrast ftncfm_counterexamples ftncfm_contrast_job ftncfm_contrast_ros
  CATKIN_DEPENDS ftncfm_core ftncfm_sim ftncfm_influence ftncfm_msgs ftncfm_ros roscpp roslib
    actionlib sensor_msgs)

add_library(ftncfm_contrast
  src/tokenizer.cpp src/lexicon.cpp src/data_dir.cpp src/instruction_parse.cpp src/noun_phrase.cpp
  src/phrase_chunker.cpp src/instruction_parser.cpp src/parse_json.cpp src/scene_match.cpp
  src/language_counterexample.cpp src/refinement.cpp)
target_include_directories(ftncfm_contrast PUBLIC include PRIVATE src)
# Only ftncfm_core: catkin_LIBRARIES would bring the simulator's ROS libraries along.
target_include_directories(ftncfm_contrast SYSTEM PUBLIC ${ftncfm_core_INCLUDE_DIRS})
target_link_libraries(ftncfm_contrast PUBLIC nlohmann_json::nlohmann_json ${ftncfm_core_LIBRARIES})
# The source-tree lexicon, for tests and workspace tools; installed nodes use the share folder.
set_source_files_properties(src/data_dir.cpp PROPERTIES
  COMPILE_DEFINITIONS "FTNCFM_CONTRAST_DATA_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/data\"")

# The simulator side of stage 2 (scene rebuild from the cache, templates), ROS-free: the
# simulator library itself, not ftncfm_sim_LIBRARIES (its recorder and node libraries need ROS).
add_library(ftncfm_counterexamples src/scene_rebuild.cpp
  src/scene_resolution.cpp src/counterexample_template.cpp src/templates/scene_geometry.cpp
  src/templates/substitution_template.cpp src/templates/scale_template.cpp
  src/templates/position_template.cpp src/templates/color_template.cpp
  src/templates/twin_template.cpp src/expert_oracle.cpp src/counterexample_validation.cpp
  src/counterexample_generator.cpp)
target_include_directories(ftncfm_counterexamples PRIVATE src)
target_link_libraries(ftncfm_counterexamples PUBLIC ftncfm_contrast ftncfm_sim mujoco::mujoco)
# The Figure 3 picture of docs/counterexamples.md: each template next to the original, per family.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(ftncfm_counterexample_figure src/tools/counterexample_figure.cpp)
target_include_directories(ftncfm_counterexample_figure SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ftncfm_counterexample_figure ftncfm_counterexamples ${OpenCV_LIBS})

# Stage 2 as a job (ROS-free; gradients through ftncfm_influence's engine, LibTorch inside) and
# its command; the node (contrast_node) on top.
add_library(ftncfm_contrast_job src/contrast_job.cpp src/contrast_params.cpp src/contrast_journal.cpp)
target_include_directories(ftncfm_contrast_job SYSTEM PUBLIC ${ftncfm_influence_INCLUDE_DIRS})
target_link_libraries(ftncfm_contrast_job PUBLIC ftncfm_counterexamples ${ftncfm_influence_LIBRARIES}
  ${TORCH_LIBRARIES})
add_executable(ftncfm_contrast_cli src/tools/contrast_main.cpp)
set_target_properties(ftncfm_contrast_cli PROPERTIES OUTPUT_NAME ftncfm_contrast)
target_link_libraries(ftncfm_contrast_cli ftncfm_contrast_job)

add_library(ftncfm_contrast_ros src/contrast_node.cpp)
target_include_directories(ftncfm_contrast_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(ftncfm_contrast_ros PUBLIC ftncfm_contrast_job ${catkin_LIBRARIES})
add_dependencies(ftncfm_contrast_ros ${catkin_EXPORTED_TARGETS})
add_executable(contrast_node src/nodes/contrast_node_main.cpp)
target_link_libraries(contrast_node ftncfm_contrast_ros)

install(TARGETS ftncfm_contrast ftncfm_counterexamples ftncfm_contrast_job ftncfm_contrast_ros
  ftncfm_contrast_cli contrast_node ftncfm_counterexample_figure
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY data config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  set(contrast_test_data "FTNCFM_CONTRAST_TEST_DATA_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/test/data\"")
  foreach(t test_instruction_parser test_lexicon test_language_counterexample test_scene_match
      test_refinement)
    catkin_add_gtest(${t} test/${t}.cpp)
    target_link_libraries(${t} ftncfm_contrast gtest_main)
    target_compile_definitions(${t} PRIVATE ${contrast_test_data})
  endforeach()
  # Stage 2 as a job on a recorded, ingested fixture (test/contrast_fixture.h) with a tiny guide.
  catkin_add_gtest(test_contrast_job test/test_contrast_job.cpp)
  target_include_directories(test_contrast_job SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_contrast_job ftncfm_contrast_job ftncfm_recorder ftncfm_ingest gtest_main)
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_contrast_node test/contrast_node.test test/test_contrast_node.cpp)
  target_include_directories(test_contrast_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_contrast_node ftncfm_contrast_job ftncfm_recorder ftncfm_ingest
    ${catkin_LIBRARIES})
  add_dependencies(test_contrast_node contrast_node)
  # contrast_node killed mid-goal and launched again (its own master): the journal resumes.
  catkin_add_gtest(test_contrast_node_kill test/test_contrast_node_kill.cpp)
  target_include_directories(test_contrast_node_kill SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_contrast_node_kill ftncfm_contrast_job ftncfm_recorder ftncfm_ingest
    ${catkin_LIBRARIES})
  target_compile_definitions(test_contrast_node_kill PRIVATE
    CONTRAST_NODE_BIN="$<TARGET_FILE:contrast_node>"
    CONTRAST_YAML="${PROJECT_SOURCE_DIR}/config/contrast.yaml")
  add_dependencies(test_contrast_node_kill contrast_node)
  # Records episodes with the project's recorder and ingests them: the rebuild reads only the cache.
  # Templates, the expert oracle, validation and the generator on mid-episode expert states.
  catkin_add_gtest(test_counterexample_templates test/test_counterexample_templates.cpp)
  catkin_add_gtest(test_counterexample_validation test/test_counterexample_validation.cpp)
  foreach(t test_counterexample_templates test_counterexample_validation)
    target_link_libraries(${t} ftncfm_counterexamples gtest_main)
    target_compile_definitions(${t} PRIVATE ${contrast_test_data})
  endforeach()
  catkin_add_gtest(test_scene_rebuild test/test_scene_rebuild.cpp)
  target_link_libraries(test_scene_rebuild ftncfm_counterexamples ftncfm_recorder ftncfm_ingest
    gtest_main)
endif()
