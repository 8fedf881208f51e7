# tests for stats
delmesh_add_test(stats_tests angle_stats_test.cpp box_tree_test.cpp distance_test.cpp point_distance_test.cpp
                 surface_quality_test.cpp)

# Not a test: times mesh_distance on a 10^5-face mesh (run by hand).
add_executable(distance_timing distance_timing.cpp)
target_link_libraries(distance_timing PRIVATE delmesh_test_support delmesh_flags)
# box_tree_test.cpp checks an internal part (src/stats).
target_include_directories(stats_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
