target_sources(delmesh PRIVATE predicates.cpp mesh_geometry.cpp)
