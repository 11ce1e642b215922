cmake_minimum_required(VERSION 3.16)
project(ftncfm_core)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED)
find_package(Torch REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

# Only the Torch-free library is exported through catkin_LIBRARIES, so packages that do not train
# (ftncfm_ros, the recorder) never link LibTorch. Packages that need the models link the target
# `ftncfm_models` by name (one CMake tree under catkin_make) and call find_package(Torch) themselves.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ftncfm_core)

# The shared image resize (OpenCV), used by ingest and by evaluation; linked by target name.
add_library(ftncfm_image src/image_resize.cpp)
target_include_directories(ftncfm_image PUBLIC include)
target_include_directories(ftncfm_image SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ftncfm_image PUBLIC ftncfm_core PRIVATE ${OpenCV_LIBS})

# ROS-free and Torch-free: the schema and interfaces every package includes.
add_library(ftncfm_core src/sample.cpp src/dataset_cache.cpp)
target_include_directories(ftncfm_core PUBLIC include)

# Models and training (LibTorch), separate so ftncfm_core stays Torch-free. Only policy_net.cpp,
# policy_model.cpp and training.cpp include torch; users of tensors also need find_package(Torch).
add_library(ftncfm_models
  src/model_config.cpp src/vocabulary.cpp src/normalizer.cpp src/checkpoint_file.cpp
  src/policy_net.cpp src/policy_model.cpp src/training.cpp src/torch_policy.cpp src/toy_dataset.cpp
  src/malloc_tuning.cpp src/training_options.cpp)
target_include_directories(ftncfm_models PUBLIC include PRIVATE src)
target_link_libraries(ftncfm_models PUBLIC ftncfm_core ${TORCH_LIBRARIES})

add_executable(ftncfm_train tools/ftncfm_train.cpp)
target_link_libraries(ftncfm_train ftncfm_models)
add_executable(train_bench tools/train_bench.cpp)
target_link_libraries(train_bench ftncfm_models)

install(TARGETS ftncfm_models
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS ftncfm_train train_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS ftncfm_core ftncfm_image
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_sample test/test_sample.cpp)
  target_link_libraries(test_sample ftncfm_core gtest_main)
  catkin_add_gtest(test_dataset_cache test/test_dataset_cache.cpp)
  target_link_libraries(test_dataset_cache ftncfm_core gtest_main)
  catkin_add_gtest(test_model_parts test/test_model_parts.cpp)
  target_link_libraries(test_model_parts ftncfm_models gtest_main)
  catkin_add_gtest(test_policy_model test/test_policy_model.cpp)
  target_link_libraries(test_policy_model ftncfm_models gtest_main)
  catkin_add_gtest(test_training test/test_training.cpp)
  target_link_libraries(test_training ftncfm_models gtest_main)
  catkin_add_gtest(test_training_options test/test_training_options.cpp)
  target_link_libraries(test_training_options ftncfm_models gtest_main)
endif()
