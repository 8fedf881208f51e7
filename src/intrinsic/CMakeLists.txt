target_sources(delmesh PRIVATE intrinsic_delaunay.cpp proper.cpp)
