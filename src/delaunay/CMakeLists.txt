target_sources(delmesh PRIVATE make_delaunay.cpp check.cpp)
