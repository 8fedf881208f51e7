# tests for intrinsic
delmesh_add_test(intrinsic_tests intrinsic_delaunay_test.cpp proper_test.cpp
                 intrinsic_corpus_test.cpp flip_loop_test.cpp)
