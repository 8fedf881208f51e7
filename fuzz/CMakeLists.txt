# fuzz targets (configured when DELMESH_BUILD_FUZZ is ON; fuzz/run.sh does it).
#
# libFuzzer needs coverage instrumentation in the code under test, so with
# DELMESH_BUILD_FUZZ the whole delmesh library is compiled here with
# -fsanitize=fuzzer-no-link,address,undefined, and anything that links it gets
# the address and undefined-behaviour runtimes. Use a separate build folder
# for fuzzing: these flags are not meant for normal builds.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DELMESH_BUILD_FUZZ needs clang: configure with CC=clang CXX=clang++")
endif()

set(delmesh_fuzz_sanitizers -fno-omit-frame-pointer -fno-sanitize-recover=all)
target_compile_options(delmesh PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                       ${delmesh_fuzz_sanitizers})
target_link_options(delmesh INTERFACE -fsanitize=address,undefined)

add_executable(fuzz_read_mesh fuzz_read_mesh.cpp)
target_compile_options(fuzz_read_mesh PRIVATE -fsanitize=fuzzer,address,undefined
                       ${delmesh_fuzz_sanitizers})
target_link_options(fuzz_read_mesh PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_read_mesh PRIVATE delmesh delmesh_flags)

add_executable(fuzz_make_delaunay fuzz_make_delaunay.cpp)
target_compile_options(fuzz_make_delaunay PRIVATE -fsanitize=fuzzer,address,undefined
                       ${delmesh_fuzz_sanitizers})
target_link_options(fuzz_make_delaunay PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_make_delaunay PRIVATE delmesh delmesh_flags)

add_executable(fuzz_repair fuzz_repair.cpp)
target_compile_options(fuzz_repair PRIVATE -fsanitize=fuzzer,address,undefined
                       ${delmesh_fuzz_sanitizers})
target_link_options(fuzz_repair PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_repair PRIVATE delmesh delmesh_flags)

add_executable(fuzz_arrays fuzz_arrays.cpp)
target_compile_options(fuzz_arrays PRIVATE -fsanitize=fuzzer,address,undefined
                       ${delmesh_fuzz_sanitizers})
target_link_options(fuzz_arrays PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_arrays PRIVATE delmesh delmesh_flags)
