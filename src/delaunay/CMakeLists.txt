target_sources(delmesh PRIVATE make_delaunay.cpp conforming.cpp conformer_split.cpp pruning.cpp
  regions.cpp constraints.cpp conformer_storage.cpp lens_rule.cpp refine_points.cpp check.cpp
  parallel_pass.cpp provenance.cpp scan.cpp swap_displacement.cpp)
# CGAL's interval arithmetic needs -frounding-math; kept to this one file, as
# in src/stats.
set_source_files_properties(swap_displacement.cpp TARGET_DIRECTORY delmesh PROPERTIES
  COMPILE_OPTIONS "-frounding-math"
  COMPILE_DEFINITIONS "CGAL_USE_GMPXX=1")
