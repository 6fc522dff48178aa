# A project of a PCL user: finds the installed module and meshes a cloud.
cmake_minimum_required(VERSION 3.16)
project(fan_mesh_downstream LANGUAGES CXX)  # C is enabled by the package config where VTK needs it
set(CMAKE_CXX_STANDARD 17)
find_package(pcl_fan_mesh REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE pcl_fan_mesh::pcl_fan_mesh)
