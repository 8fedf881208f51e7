# Owned by the CLI work: list every .cpp under app/ here.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(delmesh_app main.cpp)
set_target_properties(delmesh_app PROPERTIES OUTPUT_NAME delmesh)
target_link_libraries(delmesh_app PRIVATE delmesh delmesh_flags CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
install(TARGETS delmesh_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
