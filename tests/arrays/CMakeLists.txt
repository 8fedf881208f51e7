# tests for the array and Eigen entry points
delmesh_add_test(arrays_tests arrays_test.cpp eigen_test.cpp)
