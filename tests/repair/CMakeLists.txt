# tests for repair()
delmesh_add_test(repair_tests repair_test.cpp triangulate_test.cpp)
# triangulate_test calls the ear clipping of src/repair/soup.h directly.
target_include_directories(repair_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
