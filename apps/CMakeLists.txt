# The layers above the library (doc/architecture.md), each a static library of one concern that links
# only what it uses; their headers are included as "layer/file.h" from this folder:
#   io          loading and saving clouds and meshes (header checks, atomic files, the writers)
#   eval        the virtual scanner, distances, ray casting, the metrics and the peers (GP3)
#   eval_cgal   what needs CGAL: the advancing front peer and the intersecting triangle pairs;
#               built only where CMake finds CGAL (Debian's header-only libcgal-dev), which its
#               users learn from the definition PCL_FAN_MESH_WITH_CGAL. CGAL stays private to
#               it: neither the library nor another layer includes or links CGAL.
#   support     the tools' options, main guard, progress and rendering (the only one with VTK
#               rendering and X11)
#   out_of_core the out-of-core mesher of pcl_fan_mesh_tiles
find_package(PCL 1.13 REQUIRED COMPONENTS io features filters visualization)

function(pcl_fan_mesh_layer name)
  cmake_parse_arguments(LAYER "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(pcl_fan_mesh_${name} STATIC ${sources})
  target_include_directories(pcl_fan_mesh_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(pcl_fan_mesh_${name} PUBLIC pcl_fan_mesh ${LAYER_PUBLIC} PRIVATE ${LAYER_PRIVATE})
  target_compile_options(pcl_fan_mesh_${name} PRIVATE -Wall -Wextra)
  set_target_properties(pcl_fan_mesh_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

pcl_fan_mesh_layer(io PUBLIC pcl_io)
pcl_fan_mesh_layer(eval PUBLIC pcl_features)
find_package(CGAL QUIET)
if(CGAL_FOUND)
  pcl_fan_mesh_layer(eval_cgal PUBLIC pcl_fan_mesh_eval PRIVATE CGAL::CGAL)
  target_compile_definitions(pcl_fan_mesh_eval_cgal PUBLIC PCL_FAN_MESH_WITH_CGAL)
  message(STATUS "CGAL ${CGAL_VERSION} found: the compare tool runs the advancing front peer")
else()
  message(STATUS "CGAL not found: the compare tool runs without the advancing front peer")
endif()
pcl_fan_mesh_layer(out_of_core PUBLIC pcl_fan_mesh_io)

find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel RenderingCore RenderingOpenGL2
             RenderingFreeType InteractionStyle IOImage)
find_package(X11 REQUIRED)
pcl_fan_mesh_layer(support PUBLIC pcl_fan_mesh_io
  PRIVATE pcl_visualization VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingOpenGL2
          VTK::RenderingFreeType VTK::InteractionStyle VTK::IOImage X11::X11)
# Registers VTK's OpenGL and FreeType implementations of the render window and text (object factories).
vtk_module_autoinit(TARGETS pcl_fan_mesh_support
  MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle)

if(NOT PCL_FAN_MESH_BUILD_APPS)
  return()
endif()

# Adds a program per "name:layers[:sources]" entry: name.cpp of the calling folder, and the further
# sources of its own listed after a second colon, linking the layers named (both lists
# space-separated); PCL_FAN_MESH_PROGRAMS is set to their targets. pcl_fan_mesh's target is
# pcl_fan_mesh_tool (the library owns the name), its program pcl_fan_mesh.
function(pcl_fan_mesh_programs)
  set(targets "")
  foreach(entry ${ARGN})
    string(REPLACE ":" ";" parts "${entry}")
    list(GET parts 0 name)
    list(GET parts 1 layers)
    string(REPLACE " " ";" layers "${layers}")
    set(sources "")
    list(LENGTH parts fields)
    if(fields GREATER 2)
      list(GET parts 2 sources)
      string(REPLACE " " ";" sources "${sources}")
    endif()
    set(target ${name})
    if(name STREQUAL "pcl_fan_mesh")
      set(target pcl_fan_mesh_tool)
    endif()
    add_executable(${target} ${name}.cpp ${sources})
    set_target_properties(${target} PROPERTIES OUTPUT_NAME ${name})
    foreach(layer ${layers})
      target_link_libraries(${target} PRIVATE pcl_fan_mesh_${layer})
    endforeach()
    target_compile_options(${target} PRIVATE -Wall -Wextra)
    list(APPEND targets ${target})
  endforeach()
  set(PCL_FAN_MESH_PROGRAMS ${targets} PARENT_SCOPE)
endfunction()

# Each tool, the layers it uses; the pcl_* tools are installed.
set(compare_layers "eval support")
if(TARGET pcl_fan_mesh_eval_cgal)
  string(APPEND compare_layers " eval_cgal")
endif()
pcl_fan_mesh_programs(
  "pcl_fan_mesh:support:pcl_fan_mesh_options.cpp"
  "pcl_fan_mesh_scan:eval support"
  "pcl_fan_mesh_tiles:out_of_core support"
  "pcl_fan_mesh_compare:${compare_layers}:pcl_fan_mesh_compare_table.cpp")
# -remove_outliers: PCL's StatisticalOutlierRemoval.
target_link_libraries(pcl_fan_mesh_tool PRIVATE pcl_filters)
# Installed tools find the installed library beside them, wherever the prefix is.
set_target_properties(${PCL_FAN_MESH_PROGRAMS} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS ${PCL_FAN_MESH_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_subdirectory(bench)
