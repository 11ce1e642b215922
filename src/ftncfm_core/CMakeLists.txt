cmake_minimum_required(VERSION 3.16)
project(ftncfm_core)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

# ROS-free and Torch-free: the schema, the data set cache, the policy interface, the image
# transform, the checksum and the bag layout every package shares. test_support/include holds
# header-only test fixtures; it is exported to other packages' tests in the devel space only, never
# installed.
catkin_package(
  INCLUDE_DIRS include test_support/include
  LIBRARIES ftncfm_core
  DEPENDS OpenCV)

add_library(ftncfm_core
  src/sample.cpp
  src/checksum.cpp
  src/dataset_cache.cpp
  src/image_resize.cpp
  src/malloc_tuning.cpp
  src/toy_dataset.cpp
  src/sampling_probabilities.cpp
  src/text_numbers.cpp
  src/shard_scheduler.cpp
  src/blob_cache.cpp
  src/subprocess.cpp
  src/job_files.cpp
  src/line_journal.cpp)
target_include_directories(ftncfm_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(ftncfm_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ftncfm_core PRIVATE ${OpenCV_LIBS})

install(TARGETS ftncfm_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  foreach(test_name test_sample test_dataset_cache test_checksum test_image_resize
      test_shard_scheduler test_subprocess test_line_journal test_blob_cache
      test_sampling_probabilities)
    catkin_add_gtest(${test_name} test/${test_name}.cpp)
    target_include_directories(${test_name} PRIVATE test_support/include)
    target_link_libraries(${test_name} ftncfm_core gtest_main)
  endforeach()
endif()
