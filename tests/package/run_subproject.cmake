# Configures tests/package/subproject (delmesh through add_subdirectory)
# twice, without a build type and with Debug. Invoked by ctest with
# -DSOURCE_DIR=... -DCONSUMER_DIR=... -DWORK_DIR=... -DGENERATOR=...
foreach(build_type "" Debug)
  set(dir "${WORK_DIR}/build-${build_type}")
  file(REMOVE_RECURSE "${dir}")
  execute_process(COMMAND "${CMAKE_COMMAND}" -S "${CONSUMER_DIR}" -B "${dir}" -G "${GENERATOR}"
                          "-DDELMESH_SOURCE_DIR=${SOURCE_DIR}" "-DCMAKE_BUILD_TYPE=${build_type}"
                  RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "configuring the consumer (build type '${build_type}') failed: ${rc}")
  endif()
endforeach()
