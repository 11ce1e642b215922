cmake_minimum_required(VERSION 3.16)
project(ftncfm_distill)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS ftncfm_core ftncfm_ingest ftncfm_models ftncfm_msgs
  ftncfm_ros ftncfm_influence roscpp actionlib)
find_package(Torch REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Torch for packages that use this one: its include dirs and plain library names (TORCH_LIBRARIES
# holds generator expressions, which catkin's pkg-config export cannot carry).
set(torch_export_INCLUDE_DIRS ${TORCH_INCLUDE_DIRS})
set(torch_export_LIBRARIES torch c10)

# ftncfm_distill: the NCFM library, LibTorch only (no ROS, no ftncfm types).
# ftncfm_coreset: the pipeline around it: the guide-encoder feature network (ftncfm_models), real
# task data from a data set cache and stage-1 weights, the selection baselines, the coreset export
# (the bag through ftncfm_ingest's sample-bag writer, and the manifest) and the job the
# command-line tool runs. Interfaces stay ROS-free.
# ftncfm_distill_ros: distill_node (the Distill action around the coreset job).
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ftncfm_distill ftncfm_coreset ftncfm_distill_ros
  CATKIN_DEPENDS ftncfm_core ftncfm_ingest ftncfm_models ftncfm_msgs ftncfm_ros ftncfm_influence
    roscpp actionlib
  DEPENDS torch_export)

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
target_include_directories(ftncfm_distill SYSTEM PRIVATE ${ftncfm_core_INCLUDE_DIRS})
target_link_libraries(ftncfm_distill PUBLIC ${TORCH_LIBRARIES}
  PRIVATE ${ftncfm_core_LIBRARIES} nlohmann_json::nlohmann_json)

# Only guide_features.cpp includes <torch/torch.h> (via policy_net.h); the rest use ATen or nothing.
add_library(ftncfm_coreset
  src/guide_features.cpp
  src/sample_weights.cpp
  src/real_data.cpp
  src/selection.cpp
  src/coreset_export.cpp
  src/task_distillation.cpp
  src/coreset_job.cpp
  src/coreset_options.cpp)
target_include_directories(ftncfm_coreset PUBLIC include)
target_include_directories(ftncfm_coreset SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(ftncfm_coreset PUBLIC ftncfm_distill ${catkin_LIBRARIES}
  PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(ftncfm_coreset ${catkin_EXPORTED_TARGETS})

add_library(ftncfm_distill_ros src/distill_node.cpp src/distill_task_coordinator.cpp
  src/distill_worker.cpp)
target_link_libraries(ftncfm_distill_ros PUBLIC ftncfm_coreset ${catkin_LIBRARIES})
add_dependencies(ftncfm_distill_ros ${catkin_EXPORTED_TARGETS})
add_executable(distill_node src/nodes/distill_node_main.cpp)
target_link_libraries(distill_node ftncfm_distill_ros)
add_executable(distill_worker src/nodes/distill_worker_main.cpp)
target_link_libraries(distill_worker ftncfm_distill_ros)

# ftncfm_montage: the coreset montage of the docs (synthetic samples beside their nearest and
# initial real samples, per task family), Torch-free: ftncfm_core's caches and OpenCV only.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(ftncfm_montage src/coreset_montage.cpp)
target_include_directories(ftncfm_montage PUBLIC include)
target_include_directories(ftncfm_montage SYSTEM PRIVATE ${catkin_INCLUDE_DIRS}
  ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ftncfm_montage PUBLIC ${ftncfm_core_LIBRARIES}
  PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
add_executable(ftncfm_coreset_montage src/tools/coreset_montage_main.cpp)
target_include_directories(ftncfm_coreset_montage SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(ftncfm_coreset_montage ftncfm_montage)

add_executable(ftncfm_distill_cli src/tools/distill_main.cpp)
set_target_properties(ftncfm_distill_cli PROPERTIES OUTPUT_NAME ftncfm_distill)
target_link_libraries(ftncfm_distill_cli ftncfm_coreset)

# The Python reference of the same loss and loop (Debian's python3-torch), run by the bench and
# the parity test.
set(NCFM_REFERENCE_PY ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/ncfm_reference.py)

add_executable(distill_bench src/tools/distill_bench.cpp)
target_link_libraries(distill_bench ftncfm_distill ${catkin_LIBRARIES} nlohmann_json::nlohmann_json)
target_compile_definitions(distill_bench PRIVATE NCFM_REFERENCE_PY="${NCFM_REFERENCE_PY}")

install(TARGETS ftncfm_distill ftncfm_coreset ftncfm_distill_ros ftncfm_montage
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS distill_bench distill_node distill_worker RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS ftncfm_coreset_montage ftncfm_distill_cli RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(PROGRAMS src/tools/ncfm_reference.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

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

  # The pipeline around the library, on ftncfm_models' tiny fixture (its test_support headers come
  # with catkin_INCLUDE_DIRS in the devel space); the bag round trip reads with ftncfm_ingest.
  catkin_add_gtest(test_coreset_parts test/test_coreset_parts.cpp)
  target_link_libraries(test_coreset_parts ftncfm_coreset nlohmann_json::nlohmann_json gtest_main)
  catkin_add_gtest(test_guide_features test/test_guide_features.cpp)
  target_link_libraries(test_guide_features ftncfm_coreset gtest_main)
  catkin_add_gtest(test_coreset_export test/test_coreset_export.cpp)
  target_link_libraries(test_coreset_export ftncfm_coreset nlohmann_json::nlohmann_json gtest_main)
  catkin_add_gtest(test_task_distillation test/test_task_distillation.cpp)
  target_link_libraries(test_task_distillation ftncfm_coreset nlohmann_json::nlohmann_json
                        gtest_main)
  catkin_add_gtest(test_distill_cli test/test_distill_cli.cpp)
  target_link_libraries(test_distill_cli ftncfm_coreset nlohmann_json::nlohmann_json gtest_main)
  # The other packages' commands: their targets under catkin_make (one CMake tree), their
  # programs in those packages' devel spaces under catkin build (a tree per package).
  set(other_commands ftncfm_ingest_cli ftncfm_train)
  if(TARGET ftncfm_ingest_cli AND TARGET ftncfm_train)
    set(ingest_cli "$<TARGET_FILE:ftncfm_ingest_cli>")
    set(train_cli "$<TARGET_FILE:ftncfm_train>")
  else()
    set(ingest_cli "${ftncfm_ingest_DIR}/../../../lib/ftncfm_ingest/ftncfm_ingest")
    set(train_cli "${ftncfm_models_DIR}/../../../lib/ftncfm_models/ftncfm_train")
    set(other_commands)
  endif()
  target_compile_definitions(test_distill_cli PRIVATE
                             DISTILL_CLI="$<TARGET_FILE:ftncfm_distill_cli>"
                             INGEST_CLI="${ingest_cli}" TRAIN_CLI="${train_cli}")
  add_dependencies(test_distill_cli ftncfm_distill_cli ${other_commands})

  # The montage on two tiny caches written by the test; its command for the exit statuses.
  catkin_add_gtest(test_coreset_montage test/test_coreset_montage.cpp)
  target_include_directories(test_coreset_montage SYSTEM PRIVATE ${catkin_INCLUDE_DIRS}
                             ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_coreset_montage ftncfm_montage ${OpenCV_LIBS}
                        nlohmann_json::nlohmann_json gtest_main)
  target_compile_definitions(test_coreset_montage PRIVATE
                             MONTAGE_CLI="$<TARGET_FILE:ftncfm_coreset_montage>")
  add_dependencies(test_coreset_montage ftncfm_coreset_montage)

  find_package(rostest REQUIRED)
  add_rostest_gtest(test_distill_node test/distill_node.test test/test_distill_node.cpp)
  target_link_libraries(test_distill_node ftncfm_distill_ros nlohmann_json::nlohmann_json)
  add_dependencies(test_distill_node distill_node)
  add_rostest_gtest(test_distill_workers test/distill_workers.test test/test_distill_workers.cpp)
  target_link_libraries(test_distill_workers ftncfm_distill_ros nlohmann_json::nlohmann_json)
  add_dependencies(test_distill_workers distill_node distill_worker)
  add_rostest(test/distill_worker_faults.test DEPENDENCIES test_distill_workers)
  # The ROS master restarted mid-task: the test runs its own master, distill_node and a worker.
  catkin_add_gtest(test_distill_master_restart test/test_distill_master_restart.cpp)
  target_link_libraries(test_distill_master_restart ftncfm_distill_ros)
  target_compile_definitions(test_distill_master_restart PRIVATE
    DISTILL_PACKAGE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" DISTILL_NODE_BIN="$<TARGET_FILE:distill_node>"
    DISTILL_WORKER_BIN="$<TARGET_FILE:distill_worker>")
  add_dependencies(test_distill_master_restart distill_node distill_worker)
endif()
