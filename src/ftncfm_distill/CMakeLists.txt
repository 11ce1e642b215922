cmake_minimum_required(VERSION 3.16)
project(ftncfm_distill)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS ftncfm_core ftncfm_msgs)

# The NCFM distillation library and node arrive with the distillation issue; the package exists now so
# the workspace layout and dependency graph (distill depends on core and msgs only) are fixed.
catkin_package(CATKIN_DEPENDS ftncfm_core ftncfm_msgs)
