# A downstream project: uses an installed delmesh through find_package.
cmake_minimum_required(VERSION 3.25)
project(delmesh_consumer LANGUAGES CXX)
find_package(delmesh 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE delmesh::delmesh)
