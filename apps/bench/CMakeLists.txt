# The benchmarks: programs that print figures (doc/performance.md, doc/search.md, doc/smoothing.md);
# built, not installed. Each links the layers it uses.
# nanoflann (Debian: libnanoflann-dev, header only) is one of the searches bench_search compares.
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp)

pcl_fan_mesh_programs(
  "bench_evaluation:eval support"
  "bench_fresh_memory:eval support"
  "bench_hostile:eval support"
  "bench_scale:eval out_of_core support:bench_scale_measurement.cpp"
  "bench_search:eval support"
  "bench_smoothing:eval support"
  "bench_sorted_axis:eval support")
# Built beside the tools (build/apps/<name>), where the docs' commands run them.
set_target_properties(${PCL_FAN_MESH_PROGRAMS} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
target_link_libraries(bench_search PRIVATE pcl_octree)
if(NANOFLANN_INCLUDE_DIR)
  target_include_directories(bench_search SYSTEM PRIVATE ${NANOFLANN_INCLUDE_DIR})
  target_compile_definitions(bench_search PRIVATE FAN_MESH_HAVE_NANOFLANN)
endif()
# bench_evaluation compares the eval layer's structures with vtkStaticCellLocator (in CommonDataModel).
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel)
target_link_libraries(bench_evaluation PRIVATE VTK::CommonCore VTK::CommonDataModel)
