cmake_minimum_required(VERSION 3.16)
project(ftncfm_contrast)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS ftncfm_core ftncfm_sim)
find_package(nlohmann_json 3 REQUIRED)
find_package(mujoco REQUIRED)  # ftncfm_sim's imported MuJoCo target (not exported by catkin)

# Stage 2 (instruction parsing, templates, counterexamples, refinement) lands here. The parsing
# library is ROS-free and Torch-free so any tool or node can use it.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ftncfm_contrast ftncfm_counterexamples
  CATKIN_DEPENDS ftncfm_core ftncfm_sim)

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
add_library(ftncfm_counterexamples src/scene_rebuild.cpp)
target_link_libraries(ftncfm_counterexamples PUBLIC ftncfm_contrast ftncfm_sim mujoco::mujoco)

install(TARGETS ftncfm_contrast ftncfm_counterexamples
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY data DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  set(contrast_test_data "FTNCFM_CONTRAST_TEST_DATA_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/test/data\"")
  foreach(t test_instruction_parser test_lexicon test_language_counterexample test_scene_match
      test_refinement)
    catkin_add_gtest(${t} test/${t}.cpp)
    target_link_libraries(${t} ftncfm_contrast gtest_main)
    target_compile_definitions(${t} PRIVATE ${contrast_test_data})
  endforeach()
  # Records episodes with the project's recorder and ingests them: the rebuild reads only the cache.
  catkin_add_gtest(test_scene_rebuild test/test_scene_rebuild.cpp)
  target_link_libraries(test_scene_rebuild ftncfm_counterexamples ftncfm_recorder ftncfm_ingest
    gtest_main)
endif()
