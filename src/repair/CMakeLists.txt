target_sources(delmesh PRIVATE repair.cpp)
