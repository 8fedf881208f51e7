# tests for operators
delmesh_add_test(operators_tests laplacian_test.cpp voronoi_test.cpp)
