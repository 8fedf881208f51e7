target_sources(delmesh PRIVATE laplacian.cpp voronoi.cpp)
