# tests for repair()
delmesh_add_test(repair_tests repair_test.cpp)
