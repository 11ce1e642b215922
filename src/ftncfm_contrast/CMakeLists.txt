cmake_minimum_required(VERSION 3.16)
project(ftncfm_contrast)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED)

# Stage 2 (instruction parsing, templates, counterexamples, refinement) lands here.
catkin_package()
