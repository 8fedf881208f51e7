target_sources(delmesh PRIVATE make_delaunay.cpp conforming.cpp check.cpp scan.cpp)
