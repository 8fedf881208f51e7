cmake_minimum_required(VERSION 3.25)
project(delmesh VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Delaunay meshes from manifold triangle meshes (Dyer, Zhang, Moeller 2007)")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# As a subproject (add_subdirectory) delmesh is the library alone, and the
# consumer's build type is left as it is (tests/package/subproject).
option(DELMESH_BUILD_APP "Build the delmesh command-line program" ${PROJECT_IS_TOP_LEVEL})
option(DELMESH_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(DELMESH_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(DELMESH_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(DELMESH_WERROR "Treat warnings as errors" OFF)
option(DELMESH_ENABLE_ASSERTS "Keep DELMESH_ASSERT in optimized builds" OFF)
option(DELMESH_PYTHON "Build the Python module (pybind11, numpy; docs/python.md)" OFF)
set(DELMESH_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(TBB REQUIRED)
find_package(CGAL REQUIRED)  # header-only; used by src/stats/ and src/delaunay/swap_displacement.cpp
find_path(GMP_INCLUDE_DIR gmpxx.h REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
find_path(FAST_FLOAT_INCLUDE_DIR fast_float/fast_float.h REQUIRED)

# Per-target warning and sanitizer flags (never global).
add_library(delmesh_flags INTERFACE)
target_compile_options(delmesh_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${DELMESH_WERROR}>:-Werror>)
if(DELMESH_SANITIZE)
  target_compile_options(delmesh_flags INTERFACE -fsanitize=${DELMESH_SANITIZE} -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(delmesh_flags INTERFACE -fsanitize=${DELMESH_SANITIZE})
endif()
if(DELMESH_ENABLE_ASSERTS)
  target_compile_definitions(delmesh_flags INTERFACE DELMESH_ENABLE_ASSERTS)
endif()

add_library(delmesh)
add_library(delmesh::delmesh ALIAS delmesh)
target_compile_features(delmesh PUBLIC cxx_std_20)
target_include_directories(delmesh PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(delmesh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${GMP_INCLUDE_DIR}
                           ${FAST_FLOAT_INCLUDE_DIR})
target_link_libraries(delmesh PUBLIC Eigen3::Eigen
                      PRIVATE $<BUILD_INTERFACE:delmesh_flags> fmt::fmt TBB::tbb ${GMPXX_LIBRARY} ${GMP_LIBRARY})
set_target_properties(delmesh PROPERTIES POSITION_INDEPENDENT_CODE ON)

# One CMakeLists per source folder adds its files (explicit lists).
add_subdirectory(src/core)
add_subdirectory(src/geometry)
add_subdirectory(src/stats)
add_subdirectory(src/io)
add_subdirectory(src/delaunay)
add_subdirectory(src/attributes)
add_subdirectory(src/generate)
add_subdirectory(src/intrinsic)
add_subdirectory(src/operators)
add_subdirectory(src/arrays)
add_subdirectory(src/repair)

if(DELMESH_BUILD_APP)
  add_subdirectory(app)
endif()

if(DELMESH_PYTHON)
  add_subdirectory(python)
endif()

if(DELMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(DELMESH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(DELMESH_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# --- install and export ---------------------------------------------------
install(TARGETS delmesh EXPORT delmeshTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT delmeshTargets NAMESPACE delmesh:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/delmesh)
configure_package_config_file(cmake/delmeshConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/delmeshConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/delmesh)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/delmeshConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/delmeshConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/delmeshConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/delmesh)
# The MIT licence, where Debian keeps it (share/doc/<package>/copyright).
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME copyright)

include(cmake/packaging.cmake)  # man page, cpack -G DEB (top level only)
