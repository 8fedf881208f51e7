target_sources(delmesh PRIVATE halfedge_mesh.cpp from_triangles.cpp huge_pages.cpp validate.cpp workers.cpp)
