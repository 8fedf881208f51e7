# CLI tests: run the built delmesh binary as a subprocess.
find_package(nlohmann_json REQUIRED)
delmesh_add_test(cli_tests
  cli_test_util.cpp
  cli_bad_input_test.cpp
  cli_corpus_test.cpp
  cli_make_test.cpp
  cli_check_convert_generate_test.cpp
  cli_table_test.cpp
  cli_intrinsic_test.cpp
  cli_laplacian_test.cpp
  cli_voronoi_test.cpp
  cli_surface_report_test.cpp
  cli_preserve_test.cpp
  cli_robustness_test.cpp
  cli_output_paths_test.cpp
  cli_tolerance_test.cpp
  cli_termination_test.cpp
  cli_attributes_test.cpp
  cli_provenance_test.cpp
  cli_threads_test.cpp
  cli_repair_test.cpp
  cli_report_test.cpp)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE DELMESH_EXE="$<TARGET_FILE:delmesh_app>")
add_dependencies(cli_tests delmesh_app)
