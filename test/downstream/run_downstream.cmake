# Installs the built module into a scratch prefix, then configures, builds and runs a downstream
# project that uses find_package(pcl_fan_mesh).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${WORK_DIR}/install
                RESULT_VARIABLE result)
if(result)
  message(FATAL_ERROR "install failed")
endif()
foreach(file include/pcl/surface/fan_mesh.h include/pcl/surface/impl/fan_mesh.hpp
             include/pcl/surface/triangle_selection_record.h include/pcl/fan_mesh/exports.h)
  if(NOT EXISTS ${WORK_DIR}/install/${file})
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
file(GLOB_RECURSE config ${WORK_DIR}/install/*/pcl_fan_meshConfig.cmake)
if(NOT config)
  message(FATAL_ERROR "not installed: pcl_fan_meshConfig.cmake")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/test/downstream -B ${WORK_DIR}/build
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/install -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE result)
if(result)
  message(FATAL_ERROR "configuring the downstream project failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE result)
if(result)
  message(FATAL_ERROR "building the downstream project failed")
endif()
execute_process(COMMAND ${WORK_DIR}/build/downstream RESULT_VARIABLE result)
if(result)
  message(FATAL_ERROR "the downstream program failed")
endif()
message(STATUS "downstream project found, built and ran the installed module")
