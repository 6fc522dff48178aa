find_package(GTest REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonDataModel IOImage IOLegacy)  # reading the PNGs and VTK files the tools write
include(GoogleTest)

# Data shared beside the checkout (absent in a user's clone: data tests skip with a message).
set(FAN_MESH_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding horse.ply; tests that need it skip when it is absent")

# The tests of the tools run the installed programs, from this scratch prefix.
set(FAN_MESH_INSTALL_PREFIX ${CMAKE_CURRENT_BINARY_DIR}/installed)
add_test(NAME InstallIntoScratchPrefix
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${FAN_MESH_INSTALL_PREFIX})
set_tests_properties(InstallIntoScratchPrefix PROPERTIES FIXTURES_SETUP installed_tree)

# Every test/test_<name>.cpp is one GoogleTest program.
file(GLOB FAN_MESH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# test_cgal_<name>.cpp test the layer that needs CGAL: built where it is (apps/CMakeLists.txt).
foreach(source ${FAN_MESH_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  if(name MATCHES "^test_cgal_" AND NOT TARGET pcl_fan_mesh_eval_cgal)
    message(STATUS "${name} not built: CGAL was not found")
    continue()
  endif()
  add_executable(${name} ${source})
  # The library's tests link the evaluation layer alone; the tests of the file layer link io too,
  # those of the out-of-core writer (test_streamed_*) its layer.
  target_link_libraries(${name} PRIVATE pcl_fan_mesh_eval pcl_io GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)  # the library's private headers
  if(name MATCHES "^test_mesh_(io|metrics)")
    target_link_libraries(${name} PRIVATE pcl_fan_mesh_io)
  endif()
  if(name MATCHES "^test_cgal_")
    target_link_libraries(${name} PRIVATE pcl_fan_mesh_eval_cgal)
  endif()
  if(name MATCHES "^test_streamed_")
    target_link_libraries(${name} PRIVATE pcl_fan_mesh_out_of_core)
  endif()
  target_compile_definitions(${name} PRIVATE
    FAN_MESH_SHARED_DATA_DIR="${FAN_MESH_SHARED_DATA_DIR}"
    FAN_MESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FAN_MESH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(name STREQUAL "test_fan_mesh_tiles_tool")
    # Runs the tool from the build tree, and pcl_fan_mesh beside it.
    add_dependencies(${name} pcl_fan_mesh_tiles pcl_fan_mesh_tool)
    target_compile_definitions(${name} PRIVATE
      FAN_MESH_TILES_TOOL="$<TARGET_FILE:pcl_fan_mesh_tiles>"
      FAN_MESH_TOOL="$<TARGET_FILE:pcl_fan_mesh_tool>")
  endif()
  if(name STREQUAL "test_mesh_io")
    target_link_libraries(${name} PRIVATE VTK::IOLegacy VTK::CommonDataModel)
  endif()
  if(name STREQUAL "test_fan_mesh_search")
    # PCL's octree search is one of the exact searches compared.
    target_link_libraries(${name} PRIVATE pcl_octree)
  endif()
  if(name MATCHES "^test_installed_tools_")
    # Runs the installed tools (render: their PNGs; pcl_viewer: pcl_viewer on their meshes,
    # test/pcl_viewer/): after InstallIntoScratchPrefix.
    target_link_libraries(${name} PRIVATE VTK::IOImage VTK::CommonDataModel)
    target_compile_definitions(${name} PRIVATE FAN_MESH_INSTALLED_BIN_DIR="${FAN_MESH_INSTALL_PREFIX}/bin")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED installed_tree)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# A downstream project finds the installed module with find_package(pcl_fan_mesh) and runs.
add_test(NAME DownstreamFindPackage
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream
    -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run_downstream.cmake)
set_tests_properties(DownstreamFindPackage PROPERTIES TIMEOUT 900)

# Whether the compare tool was built with its CGAL peer (apps/CMakeLists.txt).
if(TARGET pcl_fan_mesh_eval_cgal)
  set(PCL_FAN_MESH_WITH_CGAL ON)
else()
  set(PCL_FAN_MESH_WITH_CGAL OFF)
endif()

# The compare tool's mesh-ness figures on the horse agree with eval_mesh.py within 1 % (skipped,
# exit 77, without the horse, eval_mesh.py or Debian's python3-open3d for /usr/bin/python3).
if(PCL_FAN_MESH_BUILD_APPS)
  if(EXISTS /usr/bin/python3)
    add_test(NAME CompareTopologyAgreesWithEvalMesh
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_topology/check_compare_topology.py
        $<TARGET_FILE:pcl_fan_mesh_compare> ${FAN_MESH_SHARED_DATA_DIR}/../tools/eval_mesh.py
        ${FAN_MESH_SHARED_DATA_DIR}/horse.ply ${CMAKE_CURRENT_BINARY_DIR}/compare_topology)
  else()
    add_test(NAME CompareTopologyAgreesWithEvalMesh
      COMMAND ${CMAKE_COMMAND} -E echo "skipped: no /usr/bin/python3")
    set_tests_properties(CompareTopologyAgreesWithEvalMesh PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:")
  endif()
  set_tests_properties(CompareTopologyAgreesWithEvalMesh PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# The installed command-line tools on bad input (exit 1, one line, no output file) and on good ones.
if(PCL_FAN_MESH_BUILD_APPS)
  add_test(NAME CommandLineBadInputAndRoundTrip
    COMMAND ${CMAKE_COMMAND}
      -DBIN_DIR=${FAN_MESH_INSTALL_PREFIX}/bin
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli
      -DWITH_CGAL=${PCL_FAN_MESH_WITH_CGAL}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_cli_cases.cmake)
  set_tests_properties(CommandLineBadInputAndRoundTrip PROPERTIES FIXTURES_REQUIRED installed_tree TIMEOUT 600)

  # The "use it from C++" block of README.md, built against the installed tree and run.
  add_test(NAME ReadmeSnippetBuildsAndRuns
    COMMAND ${CMAKE_COMMAND}
      -DREADME=${PROJECT_SOURCE_DIR}/README.md
      -DPREFIX=${FAN_MESH_INSTALL_PREFIX}
      -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/readme
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/readme
      -P ${CMAKE_CURRENT_SOURCE_DIR}/readme/run_readme_snippet.cmake)
  set_tests_properties(ReadmeSnippetBuildsAndRuns PROPERTIES FIXTURES_REQUIRED installed_tree TIMEOUT 900)
endif()
