target_sources(delmesh PRIVATE repair.cpp weld.cpp triangulate.cpp topology.cpp zero_area.cpp)
