delmesh_add_test(core_tests halfedge_mesh_test.cpp huge_pages_test.cpp
                 validate_test.cpp)
# huge_pages_test.cpp and check internal parts (src/core).
target_include_directories(core_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
