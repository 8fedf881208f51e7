# tests for geometry
delmesh_add_test(geometry_tests predicates_test.cpp mesh_geometry_test.cpp)
