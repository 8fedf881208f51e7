# The delmesh command-line program: one file per subcommand.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(delmesh_app
  main.cpp
  common.cpp
  make_report.cpp
  cmd_make.cpp
  cmd_check.cpp
  cmd_convert.cpp
  cmd_generate.cpp
  cmd_distance.cpp
  cmd_table.cpp
  cmd_idt.cpp
  cmd_laplacian.cpp
  cmd_voronoi.cpp
  cmd_repair.cpp
  repair_report.cpp)
set_target_properties(delmesh_app PROPERTIES OUTPUT_NAME delmesh)
target_compile_definitions(delmesh_app PRIVATE DELMESH_VERSION="${PROJECT_VERSION}")
target_link_libraries(delmesh_app PRIVATE delmesh delmesh_flags CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt TBB::tbb)
install(TARGETS delmesh_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
