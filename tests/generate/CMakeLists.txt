# tests for generate
delmesh_add_test(generate_tests generate_test.cpp)
