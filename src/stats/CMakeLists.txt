target_sources(delmesh PRIVATE angle_stats.cpp box_tree.cpp distance.cpp point_distance.cpp surface_quality.cpp)
# CGAL (header-only: AABB tree, self-intersections) is confined to distance.cpp
# and surface_quality.cpp: its flags (-frounding-math for its interval filters)
# must not reach the predicates and hot loops of the other files. Debian installs CGAL and Boost in /usr/include.
set_source_files_properties(distance.cpp surface_quality.cpp TARGET_DIRECTORY delmesh PROPERTIES
  COMPILE_OPTIONS "-frounding-math"
  COMPILE_DEFINITIONS "CGAL_USE_GMPXX=1")
