# tests for attributes (and the textured generators they run on)
delmesh_add_test(attributes_tests carry_test.cpp textured_test.cpp)
