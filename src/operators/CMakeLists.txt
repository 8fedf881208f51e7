target_sources(delmesh PRIVATE laplacian.cpp)
