# tests for geometry
delmesh_add_test(geometry_tests predicates_test.cpp mesh_geometry_test.cpp power_scale_test.cpp)
# power_scale_test tests the internal src/geometry/power_scale.h.
target_include_directories(geometry_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
