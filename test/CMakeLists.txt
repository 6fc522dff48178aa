find_package(GTest REQUIRED)
include(GoogleTest)

# Data shared beside the checkout (absent in a user's clone: data tests skip with a message).
set(FAN_MESH_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding horse.ply; tests that need it skip when it is absent")

# Every test/test_<name>.cpp is one GoogleTest program.
file(GLOB FAN_MESH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${FAN_MESH_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pcl_fan_mesh_tools GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FAN_MESH_SHARED_DATA_DIR="${FAN_MESH_SHARED_DATA_DIR}"
    FAN_MESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FAN_MESH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# A downstream project finds the installed module with find_package(pcl_fan_mesh) and runs.
add_test(NAME DownstreamFindPackage
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream
    -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run_downstream.cmake)
set_tests_properties(DownstreamFindPackage PROPERTIES TIMEOUT 900)

# The command-line tool on bad input (exit 1, one line, no output file) and on a good one.
if(PCL_FAN_MESH_BUILD_APPS)
  add_test(NAME CommandLineBadInputAndRoundTrip
    COMMAND ${CMAKE_COMMAND}
      -DTOOL=$<TARGET_FILE:pcl_fan_mesh_cli>
      -DSCAN=$<TARGET_FILE:pcl_fan_mesh_scan>
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_cli_cases.cmake)
endif()
