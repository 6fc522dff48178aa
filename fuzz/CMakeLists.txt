# libFuzzer targets (doc/fuzzing.md), built with PCL_FAN_MESH_BUILD_FUZZERS by clang; the
# library and the io layer are compiled with the same sanitizers (CMakeLists.txt).
#   fuzz_load_pcd, fuzz_load_ply, fuzz_load_obj, fuzz_load_xyz   loadCloud, one format each
#   fuzz_check_cloud_file                                         checkCloudFile, every format
#   fuzz_fan_mesh_reconstruction                                  FanMeshReconstruction
# Their seed corpora are corpus/<target>/; scripts/run_fuzzers.sh builds and runs them.
add_library(pcl_fan_mesh_fuzz_support STATIC temporary_input.cpp)
target_include_directories(pcl_fan_mesh_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(pcl_fan_mesh_fuzz_support PRIVATE -Wall -Wextra)

# Adds the fuzz target ${name} from ${source}, linking the targets listed after it.
function(pcl_fan_mesh_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pcl_fan_mesh_fuzz_support ${ARGN})
  target_compile_options(${name} PRIVATE -Wall -Wextra -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY PCL_FAN_MESH_FUZZ_TARGETS ${name})
endfunction()

foreach(format pcd ply obj xyz)
  pcl_fan_mesh_fuzzer(fuzz_load_${format} load_cloud.cpp pcl_fan_mesh_io)
  target_compile_definitions(fuzz_load_${format} PRIVATE FAN_MESH_FUZZ_EXTENSION="${format}")
endforeach()
pcl_fan_mesh_fuzzer(fuzz_check_cloud_file check_cloud_file.cpp pcl_fan_mesh_io)
pcl_fan_mesh_fuzzer(fuzz_fan_mesh_reconstruction fan_mesh_reconstruction.cpp pcl_fan_mesh)

# `cmake --build B --target fuzzers` builds them all and nothing else.
get_property(targets GLOBAL PROPERTY PCL_FAN_MESH_FUZZ_TARGETS)
add_custom_target(fuzzers DEPENDS ${targets})
