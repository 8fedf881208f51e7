target_sources(delmesh PRIVATE seams.cpp carry.cpp)
