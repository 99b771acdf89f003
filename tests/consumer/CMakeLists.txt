# A project outside libibl's build that finds the installed package, as a user's would.
cmake_minimum_required(VERSION 3.25)
project(ibl_consumer LANGUAGES CXX)
find_package(ibl 0.1 REQUIRED CONFIG)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ibl::ibl)
# The README's C++ example as printed, made a program by run.cmake.
add_executable(readme_example ${README_EXAMPLE})
target_link_libraries(readme_example PRIVATE ibl::ibl)
