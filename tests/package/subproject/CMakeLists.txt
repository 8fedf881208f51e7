# A consumer that vendors delmesh with add_subdirectory: it must get the
# library alone (no command-line program, tests or benchmarks) and keep its
# own build type, set or not. Configured by run_subproject.cmake; configure
# only, so that the test stays quick.
cmake_minimum_required(VERSION 3.25)
project(delmesh_subproject_consumer LANGUAGES CXX)

set(build_type_before "${CMAKE_BUILD_TYPE}")
add_subdirectory("${DELMESH_SOURCE_DIR}" delmesh)

if(NOT TARGET delmesh::delmesh)
  message(FATAL_ERROR "no delmesh::delmesh target")
endif()
foreach(target delmesh_app delmesh_test_support delmesh_bench)
  if(TARGET ${target})
    message(FATAL_ERROR "add_subdirectory(delmesh) made the target ${target}")
  endif()
endforeach()
if(NOT "${CMAKE_BUILD_TYPE}" STREQUAL "${build_type_before}"
   OR NOT "$CACHE{CMAKE_BUILD_TYPE}" STREQUAL "${build_type_before}")
  message(FATAL_ERROR "the build type changed from '${build_type_before}' to "
                      "'${CMAKE_BUILD_TYPE}' (cache: '$CACHE{CMAKE_BUILD_TYPE}')")
endif()
