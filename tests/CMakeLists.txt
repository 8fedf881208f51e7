find_package(GTest REQUIRED)
include(GoogleTest)

# Shared fixtures and helpers for every test executable.
add_library(delmesh_test_support STATIC support/fixtures.cpp support/mesh_checks.cpp
            support/output_nodes.cpp)
target_include_directories(delmesh_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delmesh_test_support PUBLIC delmesh GTest::gtest delmesh_flags ${GMPXX_LIBRARY} ${GMP_LIBRARY})
target_include_directories(delmesh_test_support PUBLIC ${GMP_INCLUDE_DIR})
target_compile_definitions(delmesh_test_support PUBLIC
  DELMESH_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")

# delmesh_add_test(name sources...): one GoogleTest executable per folder.
function(delmesh_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE delmesh_test_support GTest::gtest_main delmesh_flags)
  target_compile_definitions(${name} PRIVATE DELMESH_ENABLE_ASSERTS)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(io)
add_subdirectory(delaunay)
add_subdirectory(generate)
add_subdirectory(stats)
add_subdirectory(intrinsic)
add_subdirectory(operators)
if(DELMESH_BUILD_APP)
  add_subdirectory(cli)
endif()

# find_package(delmesh) from an install prefix (not with sanitizers: the
# consumer would need the same flags).
if(NOT DELMESH_SANITIZE AND NOT DELMESH_BUILD_FUZZ)
  add_test(NAME package.find_package
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                   -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package/consumer
                   -DWORK_DIR=${CMAKE_BINARY_DIR}/package-test
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.cmake)
  set_tests_properties(package.find_package PROPERTIES TIMEOUT 600)
endif()

# add_subdirectory(delmesh) from a consumer: the library alone, the consumer's
# build type kept (configure only).
add_test(NAME package.add_subdirectory
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package/subproject
                 -DWORK_DIR=${CMAKE_BINARY_DIR}/subproject-test "-DGENERATOR=${CMAKE_GENERATOR}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_subproject.cmake)
set_tests_properties(package.add_subdirectory PROPERTIES TIMEOUT 300)
