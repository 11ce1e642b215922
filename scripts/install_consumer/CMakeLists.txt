# A package outside the workspace that uses ftncfm only through its install space, the way a user's
# own package would: find_package(catkin COMPONENTS ...) and the exported libraries and headers.
cmake_minimum_required(VERSION 3.16)
project(ftncfm_install_consumer)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS ftncfm_core ftncfm_ros ftncfm_ingest ftncfm_models
  ftncfm_influence ftncfm_sim ftncfm_contrast ftncfm_distill)
# ftncfm_sim's MuJoCo is an imported target (ftncfm_sim's CMakeLists says why).
find_package(mujoco REQUIRED)

add_executable(install_consumer main.cpp)
target_include_directories(install_consumer SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(install_consumer ${catkin_LIBRARIES} mujoco::mujoco)
