cmake_minimum_required(VERSION 3.16)
project(ftncfm_bringup)

find_package(catkin REQUIRED)
catkin_package()

# Launches that wire nodes of several packages (single-node launches live with their nodes).
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  # Every launch file parses and names only existing packages and nodes.
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)

  # The workspace's layering: every package depends only on packages above it (no cycles).
  set(layers_result ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/layers-package_layers.xml)
  catkin_run_tests_target(layers package_layers layers-package_layers.xml
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/../../scripts/check_package_layers.py ${PROJECT_SOURCE_DIR}/.. ${layers_result}")

  # The training node's YAML defaults equal the recipe of record (docs/results/full_data.json).
  set(recipe_result ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/recipe-node_defaults.xml)
  catkin_run_tests_target(recipe node_defaults recipe-node_defaults.xml
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/../../scripts/check_recipe.py ${PROJECT_SOURCE_DIR}/../../docs/results/full_data.json ${PROJECT_SOURCE_DIR}/../ftncfm_models/config/train.yaml ${recipe_result}")
endif()
