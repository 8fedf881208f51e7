# tests for delaunay
delmesh_add_test(delaunay_tests
  make_delaunay_test.cpp
  check_test.cpp
  parallel_swaps_test.cpp
  planar_oracle_test.cpp
  properties_test.cpp
  preserve_geometry_test.cpp
  fixed_edges_test.cpp
  folds_test.cpp
  provenance_test.cpp
  scale_test.cpp
  scan_test.cpp
  lens_rule_test.cpp
  refine_points_test.cpp
  swap_queue_test.cpp
  swap_displacement_test.cpp
  termination_test.cpp
  threads_test.cpp
  soak_test.cpp
  tolerance_test.cpp)
target_include_directories(delaunay_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
# scan_test.cpp and swap_queue_test.cpp check internal parts (src/delaunay/).
target_include_directories(delaunay_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(delaunay_tests PRIVATE TBB::tbb)
