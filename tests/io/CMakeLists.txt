# tests for io
delmesh_add_test(io_tests
  atomic_file_test.cpp
  attributes_test.cpp
  atomic_file_targets_test.cpp
  corpus_test.cpp
  mesh_io_test.cpp
  polygons_test.cpp
  readers_test.cpp)
