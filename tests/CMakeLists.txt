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
add_subdirectory(attributes)
add_subdirectory(generate)
add_subdirectory(stats)
add_subdirectory(intrinsic)
add_subdirectory(operators)
add_subdirectory(arrays)
add_subdirectory(repair)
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

# The README's C++ examples, compiled as written with -Wall -Wextra -Wpedantic
# -Werror whatever DELMESH_WERROR says: a documented designated initializer
# such as {.feature_threshold = 0.9} warns under GCC's -Wextra as soon as an
# options struct has a member without a default (-Wmissing-field-initializers).
set(readme_examples ${CMAKE_CURRENT_BINARY_DIR}/readme_examples.cpp)
add_custom_command(OUTPUT ${readme_examples}
  COMMAND ${CMAKE_COMMAND} -DMARKDOWN=${PROJECT_SOURCE_DIR}/README.md -DOUTPUT=${readme_examples}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/readme/extract_examples.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/README.md ${CMAKE_CURRENT_SOURCE_DIR}/readme/extract_examples.cmake
  COMMENT "Extracting the C++ examples of README.md")
add_library(readme_examples OBJECT ${readme_examples})
target_link_libraries(readme_examples PRIVATE delmesh)
target_compile_options(readme_examples PRIVATE -Wall -Wextra -Wpedantic -Werror)
add_test(NAME readme.examples
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target readme_examples)
# The same with Clang where the build uses another compiler (syntax only).
find_program(DELMESH_CLANGXX NAMES clang++)
if(DELMESH_CLANGXX AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  get_target_property(eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  add_test(NAME readme.examples_clang
           COMMAND ${DELMESH_CLANGXX} -std=c++20 -Wall -Wextra -Wpedantic -Werror -fsyntax-only
                   -I${PROJECT_SOURCE_DIR}/include -I${eigen_include} ${readme_examples})
  set_tests_properties(readme.examples_clang PROPERTIES DEPENDS readme.examples)
endif()

# Public headers: each compiles on its own, and none uses a GCC-only
# construct (builtins, attributes, pragmas), since MSVC must read them too.
file(GLOB_RECURSE delmesh_public_headers ${PROJECT_SOURCE_DIR}/include/delmesh/*.h)
add_test(NAME headers.portable
         COMMAND sh -c "! grep -nE '__builtin|__attribute__|\\[\\[gnu::|#pragma GCC' \"$@\"" sh
                 ${delmesh_public_headers})
if(DELMESH_CLANGXX)
  get_target_property(eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  add_test(NAME headers.self_contained_clang
           COMMAND sh -c "for h in \"$@\"; do ${DELMESH_CLANGXX} -std=c++20 -Wall -Wextra -Wpedantic -Werror -Wno-pragma-once-outside-header -fsyntax-only -x c++ -I${PROJECT_SOURCE_DIR}/include -I${eigen_include} \"$h\" || exit 1; done" sh
                   ${delmesh_public_headers})
endif()

# The Python suite (tests/python) on the package in the build tree, against
# this build's CLI. pytest exits 5 when it collected nothing: skipped, not
# passed.
if(DELMESH_PYTHON)
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set(python_test_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  if(TARGET delmesh_app)
    list(APPEND python_test_env "DELMESH_CLI=$<TARGET_FILE:delmesh_app>")
  endif()
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${python_test_env}"
    SKIP_RETURN_CODE 5 TIMEOUT 900)
endif()

# The report page: unit tests of its JavaScript (node), and the page in
# headless Chromium (skips, exit 77, without chromium or playwright-core).
find_program(DELMESH_NODE_FOR_TESTS NAMES node nodejs)
if(DELMESH_NODE_FOR_TESTS)
  add_test(NAME web.unit COMMAND ${DELMESH_NODE_FOR_TESTS} --test test/
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
endif()
if(DELMESH_HAVE_REPORT_PAGE AND TARGET delmesh_app)
  add_test(NAME browser.report
           COMMAND ${DELMESH_NODE_FOR_TESTS} ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_test.mjs
                   $<TARGET_FILE:delmesh_app> ${PROJECT_SOURCE_DIR}/web
                   ${CMAKE_CURRENT_BINARY_DIR}/browser ${CMAKE_SOURCE_DIR}/../shared/meshes)
  set_tests_properties(browser.report PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
