cmake_minimum_required(VERSION 3.16)
project(ftncfm_core)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ftncfm_core)

# ROS-free and Torch-free: the schema and interfaces every package includes.
add_library(ftncfm_core src/sample.cpp src/dataset_cache.cpp)
target_include_directories(ftncfm_core PUBLIC include)

install(TARGETS ftncfm_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_sample test/test_sample.cpp)
  target_link_libraries(test_sample ftncfm_core gtest_main)
  catkin_add_gtest(test_dataset_cache test/test_dataset_cache.cpp)
  target_link_libraries(test_dataset_cache ftncfm_core gtest_main)
endif()
