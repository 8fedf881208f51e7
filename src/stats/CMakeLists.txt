target_sources(delmesh PRIVATE angle_stats.cpp)
