target_sources(delmesh PRIVATE halfedge_mesh.cpp from_triangles.cpp validate.cpp)
