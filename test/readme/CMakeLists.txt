# Builds the "use it from C++" block of README.md (written to main.cpp by run_readme_snippet.cmake)
# as a PCL user would: find_package of the installed module and of PCL's io.
cmake_minimum_required(VERSION 3.16)
project(fan_mesh_readme_snippet LANGUAGES CXX)  # C is enabled by the package config where VTK needs it
set(CMAKE_CXX_STANDARD 17)
find_package(pcl_fan_mesh REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS io)
add_executable(readme_snippet ${SNIPPET})
target_link_libraries(readme_snippet PRIVATE pcl_fan_mesh::pcl_fan_mesh pcl_io)
