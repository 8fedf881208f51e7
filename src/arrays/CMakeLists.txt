target_sources(delmesh PRIVATE arrays.cpp)
