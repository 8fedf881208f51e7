# Owned by the I/O work: list every .cpp under src/io here.
target_sources(delmesh PRIVATE mesh_io.cpp)
