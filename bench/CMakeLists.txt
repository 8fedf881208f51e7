# delmesh_bench: Google Benchmark micro-benchmarks (read, build, make_delaunay,
# write) over the shared corpus and generated meshes. The whole-run script
# bench/run_benchmarks.sh builds this in Release and writes docs/benchmarks.md.
find_package(benchmark REQUIRED)

add_executable(delmesh_bench
  main.cpp
  cases.cpp
  benchmarks.cpp)
target_link_libraries(delmesh_bench PRIVATE delmesh delmesh_flags benchmark::benchmark)
# The corpus folder beside the repository; the environment variable
# DELMESH_SHARED overrides it at run time.
target_compile_definitions(delmesh_bench PRIVATE
  DELMESH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# The generator (src/generate) is written alongside this; until generate.cpp
# defines generate(), the generated-mesh cases are left out instead of failing
# to link. CMake re-checks whenever that file changes.
set(_delmesh_generate_cpp ${PROJECT_SOURCE_DIR}/src/generate/generate.cpp)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_delmesh_generate_cpp})
file(READ ${_delmesh_generate_cpp} _delmesh_generate_src)
if(_delmesh_generate_src MATCHES "generate\\([ \t\r\n]*Family")
  target_compile_definitions(delmesh_bench PRIVATE DELMESH_BENCH_HAS_GENERATE)
else()
  message(STATUS "delmesh_bench: src/generate has no generate() yet; generated cases left out")
endif()
