# The benchmarks: programs that print figures (doc/performance.md, doc/search.md, doc/smoothing.md);
# built, not installed. Each links the layers it uses.
# nanoflann (Debian: libnanoflann-dev, header only) is one of the searches bench_search compares.
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp)

set(PCL_FAN_MESH_BENCHMARKS
  "bench_fresh_memory:eval support"
  "bench_scale:eval out_of_core support"
  "bench_search:eval support"
  "bench_smoothing:eval support"
  "bench_sorted_axis:eval support")
foreach(entry ${PCL_FAN_MESH_BENCHMARKS})
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 layers)
  string(REPLACE " " ";" layers "${layers}")
  add_executable(${name} ${name}.cpp)
  # Built beside the tools (build/apps/<name>), where the docs' commands run them.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
  foreach(layer ${layers})
    target_link_libraries(${name} PRIVATE pcl_fan_mesh_${layer})
  endforeach()
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endforeach()
target_link_libraries(bench_search PRIVATE pcl_octree)
if(NANOFLANN_INCLUDE_DIR)
  target_include_directories(bench_search SYSTEM PRIVATE ${NANOFLANN_INCLUDE_DIR})
  target_compile_definitions(bench_search PRIVATE FAN_MESH_HAVE_NANOFLANN)
endif()
