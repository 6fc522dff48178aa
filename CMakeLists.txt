cmake_minimum_required(VERSION 3.16)
# C is required: VTK's MPI lookup (pulled in by PCL) fails to generate without it.
project(pcl_fan_mesh VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PCL_FAN_MESH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PCL_FAN_MESH_BUILD_APPS "Build the command-line tools and benchmarks" ON)
option(PCL_FAN_MESH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PCL_FAN_MESH_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)
option(PCL_FAN_MESH_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang only, doc/fuzzing.md)" OFF)

# Sanitizers (doc/sanitizers.md, scripts/run_sanitizers.sh): everything of the project is built with
# them; PCL, VTK, FLANN and the OpenMP runtime are the system's, not instrumented. A UBSan report
# aborts the program (-fno-sanitize-recover), so it fails its test instead of scrolling by.
if(PCL_FAN_MESH_SANITIZE AND PCL_FAN_MESH_SANITIZE_THREAD)
  message(FATAL_ERROR "PCL_FAN_MESH_SANITIZE and PCL_FAN_MESH_SANITIZE_THREAD exclude each other")
endif()
if(PCL_FAN_MESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
endif()
if(PCL_FAN_MESH_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# The fuzzers: the library and the layers they link are built with the fuzzer's coverage
# instrumentation and ASan+UBSan as well; the fuzz targets themselves add libFuzzer's main.
set(PCL_FAN_MESH_FUZZERS OFF)
if(PCL_FAN_MESH_BUILD_FUZZERS)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set(PCL_FAN_MESH_FUZZERS ON)
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
  else()
    message(STATUS "PCL_FAN_MESH_BUILD_FUZZERS needs clang (CMAKE_CXX_COMPILER=clang++), "
                   "not ${CMAKE_CXX_COMPILER_ID}: the fuzzers are not built")
  endif()
endif()

find_package(OpenMP)
find_package(PCL 1.13 REQUIRED COMPONENTS common search kdtree surface io features octree)

include(GNUInstallDirs)
include(GenerateExportHeader)

# One translation unit per concept; explicit instantiations live in src/.
file(GLOB PCL_FAN_MESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pcl_fan_mesh SHARED ${PCL_FAN_MESH_SOURCES})
add_library(pcl_fan_mesh::pcl_fan_mesh ALIAS pcl_fan_mesh)
generate_export_header(pcl_fan_mesh
  BASE_NAME PCL_FAN_MESH
  EXPORT_MACRO_NAME PCL_FAN_MESH_EXPORTS
  EXPORT_FILE_NAME ${CMAKE_CURRENT_BINARY_DIR}/include/pcl/fan_mesh/exports.h)
target_include_directories(pcl_fan_mesh PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(pcl_fan_mesh SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_compile_definitions(pcl_fan_mesh PUBLIC ${PCL_DEFINITIONS})
target_link_libraries(pcl_fan_mesh PUBLIC pcl_common pcl_search pcl_kdtree pcl_surface)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pcl_fan_mesh PUBLIC OpenMP::OpenMP_CXX)
endif()
target_compile_options(pcl_fan_mesh PRIVATE -Wall -Wextra)
set_target_properties(pcl_fan_mesh PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

install(TARGETS pcl_fan_mesh EXPORT pcl_fan_meshTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The headers a user's #include reaches: the public ones and what they include. The radix sort and
# the field readers serve the library's sources and the project's own tools only.
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN radix_sort.h EXCLUDE
  PATTERN cloud_positions.h EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/pcl/fan_mesh/exports.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pcl/fan_mesh)
set(PCL_FAN_MESH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_fan_mesh)
install(EXPORT pcl_fan_meshTargets NAMESPACE pcl_fan_mesh:: DESTINATION ${PCL_FAN_MESH_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/pcl_fan_meshConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_fan_meshConfig.cmake
  INSTALL_DESTINATION ${PCL_FAN_MESH_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pcl_fan_meshConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pcl_fan_meshConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_fan_meshConfigVersion.cmake
  DESTINATION ${PCL_FAN_MESH_CMAKE_DIR})

# The fuzzers need the io layer, which lives in apps/ (with PCL_FAN_MESH_BUILD_APPS off, only
# the layers are defined, and a build of the fuzz targets builds only what they link).
if(PCL_FAN_MESH_BUILD_APPS OR PCL_FAN_MESH_BUILD_TESTS OR PCL_FAN_MESH_FUZZERS)
  add_subdirectory(apps)
endif()
if(PCL_FAN_MESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(PCL_FAN_MESH_FUZZERS)
  add_subdirectory(fuzz)
endif()
