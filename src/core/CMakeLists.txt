target_sources(delmesh PRIVATE halfedge_mesh.cpp from_triangles.cpp huge_pages.cpp page_toucher.cpp validate.cpp)
