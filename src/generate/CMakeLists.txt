# Owned by the generator work: list every .cpp under src/generate here.
set(DELMESH_GENERATE_SOURCES
  generate.cpp builder.cpp torus_knot.cpp noisy_sphere.cpp thin_slab.cpp cylinder.cpp
  planar_random.cpp tetrahedron.cpp hemisphere.cpp bumpy_torus.cpp textured.cpp)
target_sources(delmesh PRIVATE ${DELMESH_GENERATE_SOURCES})
# Same bits on every platform: no fused multiply-add in the generators. GCC
# contracts by default on targets with FMA and Clang within expressions; GCC 12's
# SLP vectorizer still emits fmaddsub under -ffp-contract=off, so the
# vectorizers are off too (these loops gain little from them).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${DELMESH_GENERATE_SOURCES} TARGET_DIRECTORY delmesh PROPERTIES
    COMPILE_OPTIONS "-ffp-contract=off;-fno-tree-vectorize;-fno-tree-slp-vectorize")
elseif(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set_source_files_properties(${DELMESH_GENERATE_SOURCES} TARGET_DIRECTORY delmesh PROPERTIES
    COMPILE_OPTIONS -ffp-contract=off)
endif()
