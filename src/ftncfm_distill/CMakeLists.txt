cmake_minimum_required(VERSION 3.16)
project(ftncfm_distill)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED)
find_package(Torch REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The library depends on LibTorch only. Torch is not exported through catkin (its imported
# targets do not survive catkin's config files): a package that uses ftncfm_distill calls
# find_package(Torch) itself and links the target `ftncfm_distill` by name (one CMake tree under
# catkin_make), as with ftncfm_core's models.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ftncfm_distill)

# Only the .cpp files that need tensors include ATen/torch; torch::nn and torch::optim are
# confined to sampling_network.cpp and distiller.cpp.
add_library(ftncfm_distill
  src/distill_params.cpp
  src/task_budgets.cpp
  src/lr_schedule.cpp
  src/plateau_tracker.cpp
  src/seed_stream.cpp
  src/atomic_file.cpp
  src/distill_checkpoint.cpp
  src/cf_loss.cpp
  src/sampling_network.cpp
  src/real_task_data.cpp
  src/synthetic_set.cpp
  src/nearest_real.cpp
  src/row_adamw.cpp
  src/distiller.cpp)
target_include_directories(ftncfm_distill PUBLIC include)
target_link_libraries(ftncfm_distill PUBLIC ${TORCH_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json)

# The Python reference of the same loss and loop (Debian's python3-torch), run by the bench and
# the parity test.
set(NCFM_REFERENCE_PY ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/ncfm_reference.py)

add_executable(distill_bench src/tools/distill_bench.cpp)
target_link_libraries(distill_bench ftncfm_distill nlohmann_json::nlohmann_json)
target_compile_definitions(distill_bench PRIVATE NCFM_REFERENCE_PY="${NCFM_REFERENCE_PY}")

install(TARGETS ftncfm_distill
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS distill_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS src/tools/ncfm_reference.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Torch-free parts: budgets, schedules, plateau rule, seeds, files, parameters.
  catkin_add_gtest(test_distill_basics test/test_distill_basics.cpp)
  target_link_libraries(test_distill_basics ftncfm_distill gtest_main)
  catkin_add_gtest(test_cf_loss test/test_cf_loss.cpp)
  target_link_libraries(test_cf_loss ftncfm_distill gtest_main)
  catkin_add_gtest(test_sampling_network test/test_sampling_network.cpp)
  target_link_libraries(test_sampling_network ftncfm_distill gtest_main)
  catkin_add_gtest(test_row_adamw test/test_row_adamw.cpp)
  target_link_libraries(test_row_adamw ftncfm_distill gtest_main)
  catkin_add_gtest(test_distiller test/test_distiller.cpp)
  target_link_libraries(test_distiller ftncfm_distill gtest_main)
  catkin_add_gtest(test_python_reference test/test_python_reference.cpp)
  target_link_libraries(test_python_reference ftncfm_distill nlohmann_json::nlohmann_json
                        gtest_main)
  target_compile_definitions(test_python_reference PRIVATE
                             NCFM_REFERENCE_PY="${NCFM_REFERENCE_PY}")
endif()
