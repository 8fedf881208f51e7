# delmesh_bench: Google Benchmark micro-benchmarks (read, build, make_delaunay,
# write) over the shared corpus and generated meshes. The whole-run script
# bench/run_benchmarks.sh builds this in Release and writes docs/benchmarks.md.
find_package(benchmark REQUIRED)

add_executable(delmesh_bench
  main.cpp
  cases.cpp
  floors.cpp
  benchmarks.cpp
  intrinsic_floor.cpp)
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

# delmesh_laplacian_study: negative cotan weights and the condition number of
# the heat-method system M + tL for input, make_delaunay and intrinsic
# Delaunay; scripts/laplacian.sh runs it and writes docs/laplacian.md.
# Needs Spectra (Debian libspectra-dev, header-only); left out without it.
find_path(DELMESH_SPECTRA_INCLUDE_DIR Spectra/SymEigsSolver.h)
if(DELMESH_SPECTRA_INCLUDE_DIR)
  add_executable(delmesh_laplacian_study laplacian_study.cpp)
  target_include_directories(delmesh_laplacian_study SYSTEM PRIVATE ${DELMESH_SPECTRA_INCLUDE_DIR})
  target_link_libraries(delmesh_laplacian_study PRIVATE delmesh delmesh_flags)
else()
  message(STATUS "delmesh_laplacian_study: Spectra not found; left out")
endif()

# delmesh_attributes_study: vertices added and run time with attributes
# (seams fixed, carried) against without; docs/benchmarks.md, "Attributes".
add_executable(delmesh_attributes_study attributes_study.cpp)
target_link_libraries(delmesh_attributes_study PRIVATE delmesh delmesh_flags)

# delmesh_soak: generated meshes by the thousand through make_delaunay and
# repair, every output verified, each case in a child process with a time
# limit; scripts/soak.sh runs it and docs/reliability.md has the numbers.
add_executable(delmesh_soak soak.cpp)
target_link_libraries(delmesh_soak PRIVATE delmesh delmesh_flags)

# delmesh_floor_study: one make_delaunay call, or one run of a floor
# (bench/floors.h), on one mesh: interleaved wall-clock medians, or a single
# run for instruction counts under callgrind (docs/benchmarks.md, "Floors").
add_executable(delmesh_floor_study floor_study.cpp floors.cpp)
target_link_libraries(delmesh_floor_study PRIVATE delmesh delmesh_flags)
