# Owned by the I/O work: list every .cpp under src/io here.
target_sources(delmesh PRIVATE
  atomic_file.cpp
  mesh_io.cpp
  obj.cpp
  off.cpp
  ply.cpp
  stl.cpp)
