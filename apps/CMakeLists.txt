# Support code shared by the tools, the benchmarks and the tests: a virtual range scanner for
# scan-like clouds of known surfaces, mesh quality metrics (the C++ twin of eval_mesh.py), mesh I/O,
# GP3 as the peer, off-screen rendering and the viewer.
find_package(PCL 1.13 REQUIRED COMPONENTS visualization)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel RenderingCore RenderingOpenGL2
             RenderingFreeType InteractionStyle IOImage)
find_package(X11 REQUIRED)
file(GLOB FAN_MESH_TOOLS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
add_library(pcl_fan_mesh_tools STATIC ${FAN_MESH_TOOLS_SOURCES})
target_include_directories(pcl_fan_mesh_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(pcl_fan_mesh_tools PUBLIC pcl_fan_mesh pcl_io pcl_features)
target_link_libraries(pcl_fan_mesh_tools PRIVATE pcl_visualization VTK::CommonCore VTK::CommonDataModel
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle VTK::IOImage X11::X11)
# Registers VTK's OpenGL and FreeType implementations of the render window and text (object factories).
vtk_module_autoinit(TARGETS pcl_fan_mesh_tools
  MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle)
set_target_properties(pcl_fan_mesh_tools PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(NOT PCL_FAN_MESH_BUILD_APPS)
  return()
endif()

# nanoflann (Debian: libnanoflann-dev, header only) is one of the searches bench_search compares.
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp)

# Every apps/<name>.cpp is one program; pcl_* programs are installed, bench_* are not.
file(GLOB FAN_MESH_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${FAN_MESH_APP_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pcl_fan_mesh_tools)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  if(name STREQUAL "bench_search")
    target_link_libraries(${name} PRIVATE pcl_octree)
    if(NANOFLANN_INCLUDE_DIR)
      target_include_directories(${name} SYSTEM PRIVATE ${NANOFLANN_INCLUDE_DIR})
      target_compile_definitions(${name} PRIVATE FAN_MESH_HAVE_NANOFLANN)
    endif()
  endif()
  if(name STREQUAL "pcl_fan_mesh_cli")
    set_target_properties(${name} PROPERTIES OUTPUT_NAME pcl_fan_mesh)  # the library owns the target name
  endif()
  if(name MATCHES "^pcl_")
    # Installed tools find the installed library beside them, wherever the prefix is.
    set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
