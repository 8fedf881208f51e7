# Owned by the generator work: list every .cpp under src/generate here.
target_sources(delmesh PRIVATE generate.cpp)
