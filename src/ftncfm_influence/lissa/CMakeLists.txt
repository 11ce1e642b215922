# LiSSA influence library (Stage 1 base influence, Stage 2 gradient dot products): ROS-free.
# Included from the package's CMakeLists.txt (include(lissa/CMakeLists.txt)), after catkin_package.
set(FTNCFM_LISSA_DIR ${CMAKE_CURRENT_LIST_DIR})
find_package(Torch REQUIRED)

add_library(ftncfm_lissa
  ${FTNCFM_LISSA_DIR}/src/base_influence.cpp
  ${FTNCFM_LISSA_DIR}/src/elite_selection.cpp
  ${FTNCFM_LISSA_DIR}/src/hessian_vector.cpp
  ${FTNCFM_LISSA_DIR}/src/influence_scores.cpp
  ${FTNCFM_LISSA_DIR}/src/influence_validation.cpp
  ${FTNCFM_LISSA_DIR}/src/lissa.cpp
  ${FTNCFM_LISSA_DIR}/src/lissa_params.cpp
  ${FTNCFM_LISSA_DIR}/src/rank_statistics.cpp
  ${FTNCFM_LISSA_DIR}/src/reference_solvers.cpp
  ${FTNCFM_LISSA_DIR}/src/scoring_options.cpp
  ${FTNCFM_LISSA_DIR}/src/regression_problem.cpp
  ${FTNCFM_LISSA_DIR}/src/synthetic_problems.cpp)
target_include_directories(ftncfm_lissa PUBLIC
  $<BUILD_INTERFACE:${FTNCFM_LISSA_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(ftncfm_lissa PUBLIC cxx_std_17)
target_compile_options(ftncfm_lissa PRIVATE -Wall -Wextra -Werror)
# Torch's imported targets carry its include dirs as SYSTEM, so its headers do not trip -Werror.
target_link_libraries(ftncfm_lissa PUBLIC ${TORCH_LIBRARIES})

if(DEFINED CATKIN_PACKAGE_LIB_DESTINATION)
  install(TARGETS ftncfm_lissa
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
  install(DIRECTORY ${FTNCFM_LISSA_DIR}/include/${PROJECT_NAME}/
    DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
endif()

if(CATKIN_ENABLE_TESTING)
  foreach(test_name test_lissa test_influence_scores test_elite_selection)
    catkin_add_gtest(${test_name} ${FTNCFM_LISSA_DIR}/test/${test_name}.cpp)
    target_compile_options(${test_name} PRIVATE -Wall -Wextra -Werror)
    target_link_libraries(${test_name} ftncfm_lissa gtest_main)
  endforeach()
endif()
